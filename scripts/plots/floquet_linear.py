"""The linear prediction of a disturbance motion from the wingbeat map against the motion itself
(Liang & Sun 2013, fig. 8: linear and nonlinear responses to a small disturbance):
  python3 scripts/plots/floquet_linear.py STABILITY_DIR DISTURBANCE_DIR [--wingbeats K] [--out DIR]
  (scripts/plot_floquet wraps it)
STABILITY_DIR: a `flapsim stability` (or trim) out folder whose summary.json has
floquet.monodromy Φ, the 8 × 8 map of (u, v, w, p, q, r, roll, pitch) over one wingbeat about the
trimmed orbit. DISTURBANCE_DIR: a disturbance run from the same trim (disturbance.csv: the
deviations from the orbit at the same phase). The prediction is δ(kT) = Φ^k δ(0), δ(0) the run's
own deviation at t = 0 (the end of the ramp); it holds at whole wingbeats only (Φ maps the state
from one wingbeat's start to the next). Prints a table per wingbeat and writes
floquet_linear.png (default into DISTURBANCE_DIR/plots).
"""
import argparse
import json
import os

import matplotlib.pyplot as plt
import numpy as np

import flapsim_csv

STATES = ["u", "v", "w", "p", "q", "r", "roll", "pitch"]
UNITS = ["U", "U", "U", "U/c", "U/c", "U/c", "rad", "rad"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("stability")
    ap.add_argument("disturbance")
    ap.add_argument("--wingbeats", type=int, default=0, help="wingbeats to predict (default: all the run has)")
    ap.add_argument("--out")
    a = ap.parse_args()
    with open(os.path.join(a.stability, "summary.json")) as f:
        fl = json.load(f)["floquet"]
    if fl["states"] != STATES:
        raise SystemExit(f"{a.stability}: floquet.states is {fl['states']}, expected {STATES}")
    M = np.array(fl["monodromy"], dtype=float)
    with open(os.path.join(a.disturbance, "summary.json")) as f:
        T = float(json.load(f)["reference"]["T"])
    h, _ = flapsim_csv.read(os.path.join(a.disturbance, "disturbance.csv"))
    t = np.asarray(h["t"])
    dev = np.stack([np.asarray(h[k]) for k in STATES], axis=1)

    def at(tk):
        i = int(np.argmin(np.abs(t - tk)))
        if abs(t[i] - tk) > 1e-6 * T:
            return None
        return dev[i]

    d0 = at(0.0)
    if d0 is None:
        raise SystemExit(f"{a.disturbance}: disturbance.csv has no row at t = 0")
    K = a.wingbeats or int(np.floor(t[-1] / T + 1e-9))
    ks, lin, nl = [0], [d0], [d0]
    x = d0.copy()
    for k in range(1, K + 1):
        x = M @ x
        y = at(k * T)
        if y is None:
            break
        ks.append(k)
        lin.append(x.copy())
        nl.append(y)
    lin, nl = np.array(lin), np.array(nl)
    print("t/T  " + "  ".join(f"{s:>21s}" for s in STATES))
    print("     " + "  ".join(f"{'CFD/run':>10s} {'linear':>10s}" for _ in STATES))
    for k, yl, yn in zip(ks, lin, nl):
        print(f"{k:3d}  " + "  ".join(f"{b:10.3e} {c:10.3e}" for b, c in zip(yn, yl)))
    scale = np.maximum(np.abs(nl).max(axis=0), 1e-30)
    err = np.abs(lin - nl) / scale
    print("largest |linear - run| per state over the first k wingbeats, relative to the run's largest |δ|:")
    for k in range(1, len(ks)):
        print(f"  k <= {ks[k]}: " + ", ".join(f"{s} {e:.3f}" for s, e in zip(STATES, err[1:k + 1].max(axis=0))))

    fig, axs = plt.subplots(2, 4, figsize=(14, 6), sharex=True)
    for j, ax in enumerate(axs.flat):
        ax.plot(t / T, dev[:, j], lw=1.2, label="run (every step)")
        ax.plot(ks, lin[:, j], "o--", ms=4, lw=0.8, label="linear: Φ^k δ(0)")
        ax.set_ylabel(f"δ{STATES[j]} [{UNITS[j]}]")
        ax.grid(alpha=0.3)
    for ax in axs[-1]:
        ax.set_xlabel("t/T")
    axs.flat[0].legend(fontsize=8)
    out = a.out or os.path.join(a.disturbance, "plots")
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "floquet_linear.png")
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    print(path)


if __name__ == "__main__":
    main()
