#!/usr/bin/python3
"""Compares two Google Benchmark JSON files (scripts/bench output) benchmark by benchmark.

    scripts/bench_compare.py BASELINE.json NEW.json [--threshold 0.15] [--fail]

For each benchmark in both files it takes the median aggregate (or the single run) and
compares the figure that matters: the `ns_per_point` counter when the benchmark has one,
else the real time. Counters whose name holds "iterations" (pseudo-iterations per physical
step, docs/conventions.md "Lessons") are compared too: more of them is a regression even when each
iteration got faster. Prints new/baseline ratios; with --fail exits 1 when any figure grew
by more than the threshold. The machines are noisy: a ratio between two runs on a shared host
can move by 20-40 %; compare runs made back to back on a quiet machine, or instruction counts
(valgrind --tool=callgrind), before calling a change a regression."""
import argparse
import json
import sys

UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def medians(path):
    with open(path) as f:
        data = json.load(f)
    out = {}
    for b in data.get("benchmarks", []):
        name = b.get("run_name", b["name"])
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        if name in out and b.get("run_type") != "aggregate":
            continue   # several plain repetitions: keep the first unless a median exists
        out[name] = b
    return out


def figures(b):
    f = {}
    if "ns_per_point" in b:
        f["ns_per_point"] = b["ns_per_point"]
    else:
        f["time_ns"] = b["real_time"] * UNIT_NS.get(b.get("time_unit", "ns"), 1.0)
    for k, v in b.items():
        if "iterations" in k and k != "iterations" and isinstance(v, (int, float)):
            f[k] = v
    return f


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("baseline")
    ap.add_argument("new")
    ap.add_argument("--threshold", type=float, default=0.15, help="relative growth that counts as a regression")
    ap.add_argument("--fail", action="store_true", help="exit 1 on any regression")
    a = ap.parse_args()
    base, new = medians(a.baseline), medians(a.new)
    common = [n for n in new if n in base]
    if not common:
        print("no benchmark in both files")
        return 1 if a.fail else 0
    worse = 0
    print(f"{'benchmark':60s} {'figure':22s} {'baseline':>12s} {'new':>12s} {'ratio':>7s}")
    for n in common:
        fb, fn = figures(base[n]), figures(new[n])
        for k in fn:
            if k not in fb or fb[k] == 0:
                continue
            r = fn[k] / fb[k]
            flag = "  REGRESSION" if r > 1 + a.threshold else ("  faster" if r < 1 - a.threshold else "")
            worse += flag == "  REGRESSION"
            print(f"{n[:60]:60s} {k[:22]:22s} {fb[k]:12.4g} {fn[k]:12.4g} {r:7.3f}{flag}")
    only = sorted(set(base) ^ set(new))
    if only:
        print("in one file only: " + ", ".join(only))
    print(f"{worse} figure(s) grew by more than {100 * a.threshold:.0f}%")
    return 1 if (a.fail and worse) else 0


if __name__ == "__main__":
    sys.exit(main())
