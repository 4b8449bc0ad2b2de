#!/usr/bin/env python3
"""The tethered hover's lateral loads against the pseudo-time tolerance (docs/coupling.md, at the
dronefly's 1 U head-on run: what seeds the drift of a symmetric disturbance run).

With both wings mirror images, symmetry makes CY, Cl and Cn zero; what a run gives is the
discrete iteration's asymmetry. Flies one hover-g1 wingbeat from rest at each load tolerance
(the shipped 0.01, 0.001, 1e-4) and prints, per run, the iterations per step, the wingbeat's
vertical force and the RMS of CY, Cl, Cn over steps 11-100 (past the impulsive start).

    bench/studies/lateral_loads.py [--flapsim build/flapsim] [--out out/lateral-study] [--threads 2]

About 30 min on two threads (the 1e-4 run ~20 of them). Runs already in --out are reused.
"""
import argparse, csv, json, math, os

from hover_tolerance import OFF, ROOT, run   # the same hover-g1 runs, reused when already in --out

SETTINGS = [
    ("0.01", []),   # the case as shipped
    ("0.001", ["solver.load_tolerance=0.001", "solver.max_iterations=200"]),
    ("1e-4", OFF + ["solver.load_tolerance=0.0001", "solver.max_iterations=400", "solver.min_iterations=10"]),
]
FIRST = 11   # steps 1-10: the impulsive start


def column(row, name):   # history columns carry their units: "CY [0.5 rho U^2 S]"
    return float(next(v for k, v in row.items() if k.split(" ")[0] == name))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--flapsim", default=os.path.join(ROOT, "build/flapsim"))
    ap.add_argument("--out", default="out/lateral-study")
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    print("| load_tolerance | iterations per step | vertical force / W | RMS CY | RMS Cl | RMS Cn |")
    print("|---|---|---|---|---|---|")
    for name, sets in SETTINGS:
        d = os.path.join(a.out, name)
        run(a.flapsim, d, a.threads, sets + ["flight.wingbeats=1"])
        r = json.load(open(os.path.join(d, "summary.json")))["results"]
        rows = [x for x in csv.DictReader(open(os.path.join(d, "history.csv"))) if int(x["step"]) >= FIRST]
        rms = [math.sqrt(sum(column(x, c) ** 2 for x in rows) / len(rows)) for c in ("CY", "Cl", "Cn")]
        print(f"| {name} | {r['pseudo_iterations_per_step']:.2f} | {r['wingbeats'][0]['vertical_force_over_weight']:.5f} | "
              f"{rms[0]:.2e} | {rms[1]:.2e} | {rms[2]:.2e} |")


if __name__ == "__main__":
    main()
