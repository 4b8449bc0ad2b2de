#!/usr/bin/env python3
"""The pseudo-time tolerance study of the tethered hover (issue 11 item 3; docs/numerics.md
"The tolerance for unsteady runs, chosen by its effect").

Flies hover-g1 three wingbeats from rest at a fixed 20 pseudo-iterations per step, then wingbeat 4
from that checkpoint at each setting, and prints, per setting (the tolerance, and the CFL at the chosen one), the iterations per step and the
wingbeat-4 means' differences from the tight reference (load_tolerance 1e-4, cap 400), in % of the
weight (forces), of weight x c (pitch moment) and of the power.

    bench/studies/hover_tolerance.py [--flapsim build/flapsim] [--out out/tolerance-study] [--threads 1]

About 2 h of one core (the reference alone ~0.5 h). Runs already in --out are reused.
"""
import argparse, csv, json, os, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CASE = os.path.join(ROOT, "cases/hawkmoth/hover-g1.toml")
OFF = ["solver.tolerance=1e-12"]   # the RMS rule never met: the setting alone ends the step
BETA = "flow.beta=33.333333333333336"   # the unsteady rule's β at CFL 10 and T/100: (10 U)²/3
SETTINGS = [
    ("ref", OFF + ["solver.max_iterations=400", "solver.min_iterations=10", "solver.load_tolerance=1e-4"]),
    ("fixed 10", ["solver.load_tolerance=0", "solver.max_iterations=10"]),
    ("fixed 20", ["solver.load_tolerance=0", "solver.max_iterations=20"]),
    ("fixed 40", ["solver.load_tolerance=0", "solver.max_iterations=40"]),
    ("load 0.03", OFF + ["solver.max_iterations=200", "solver.load_tolerance=0.03"]),
    ("load 0.01", OFF + ["solver.max_iterations=200", "solver.load_tolerance=0.01"]),
    ("load 0.003", OFF + ["solver.max_iterations=200", "solver.load_tolerance=0.003"]),
    ("load 0.001", OFF + ["solver.max_iterations=200", "solver.load_tolerance=0.001"]),
    # the pseudo-time step at the shipped rule, β held at the CFL-10 rule's value (which would
    # otherwise grow with the CFL): docs/numerics.md "A larger pseudo-time step"
    ("load 0.01 cfl 20", OFF + ["solver.max_iterations=200", "solver.load_tolerance=0.01", "solver.cfl=20", BETA]),
    ("load 0.01 cfl 40", OFF + ["solver.max_iterations=200", "solver.load_tolerance=0.01", "solver.cfl=40", BETA]),
]


def run(flapsim, out, threads, sets, restart=None):
    if os.path.exists(os.path.join(out, "summary.json")):
        return
    cmd = [flapsim, "run", CASE, "--threads", str(threads), "--out", out]
    if restart:
        cmd += ["--restart", restart]
    for s in sets:
        cmd += ["--set", s]
    print(" ".join(cmd), file=sys.stderr)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def wingbeat4(out):
    s = json.load(open(os.path.join(out, "summary.json")))
    w = [w for w in s["results"]["wingbeats"] if w["wingbeat"] == 4][0]
    rows = [r for r in csv.DictReader(open(os.path.join(out, "history.csv"))) if int(r["step"]) > 300]
    its = [int(float(r["pseudo_iterations"])) for r in rows]
    return dict(V=w["vertical_force_over_weight"], H=w["horizontal_force_over_weight"],
                M=w["pitch_moment_over_weight_c"], P=w["power_w_per_kg"], its=sum(its) / len(its), max=max(its))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--flapsim", default=os.path.join(ROOT, "build/flapsim"))
    ap.add_argument("--out", default="out/tolerance-study")
    ap.add_argument("--threads", type=int, default=1)
    a = ap.parse_args()
    base = os.path.join(a.out, "base")
    run(a.flapsim, base, a.threads, ["solver.load_tolerance=0", "solver.max_iterations=20", "flight.wingbeats=3"])
    res = {}
    for name, sets in SETTINGS:
        d = os.path.join(a.out, name.replace(" ", "-"))
        run(a.flapsim, d, a.threads, sets + ["flight.wingbeats=4"], restart=base)
        res[name] = wingbeat4(d)
    ref = res["ref"]
    print("| setting | iterations per step, mean (max) | vertical | horizontal | pitch | power |")
    print("|---|---|---|---|---|---|")
    for name, _ in SETTINGS:
        r = res[name]
        print(f"| {name} | {r['its']:.1f} ({r['max']}) | {100 * (r['V'] - ref['V']):+.2f} | {100 * (r['H'] - ref['H']):+.2f} | "
              f"{100 * (r['M'] - ref['M']):+.2f} | {100 * (r['P'] / ref['P'] - 1):+.2f} |")
    print(f"reference vertical force {ref['V']:.4f} W", file=sys.stderr)


if __name__ == "__main__":
    main()
