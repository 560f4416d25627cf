#!/usr/bin/env python3
"""Measured versus predicted joint torque of one validation trajectory, one panel per joint.

usage: plot_identification.py validation.csv out.png [title]
The CSV (an s4c log) has columns t[s], tau.J1..Jn (measured), predicted.J1..Jn (Y_b pi_b with the OLS estimate).
"""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        # s4c log CSV: headers `<channel>.<column>[<unit>]`; keyed here without the unit.
        rows = [{k.split("[")[0]: v for k, v in r.items()} for r in csv.DictReader(f)]
    if not rows:
        sys.exit(f"{sys.argv[1]}: no data")
    n = sum(1 for k in rows[0] if k.startswith("tau."))
    t = [float(r["t"]) for r in rows]
    fig, axes = plt.subplots(n, 1, figsize=(8, 1.9 * n), sharex=True)
    for j in range(n):
        ax = axes[j] if n > 1 else axes
        ax.plot(t, [float(r[f"tau.J{j + 1}"]) for r in rows], color="0.2", lw=1.2, label="measured")
        ax.plot(t, [float(r[f"predicted.J{j + 1}"]) for r in rows], color="tab:orange", lw=1.0, ls="--",
                label="predicted $Y_b \\hat\\pi_b$")
        ax.set_ylabel(f"J{j + 1} [N m]")
        ax.grid(alpha=0.3)
    (axes[0] if n > 1 else axes).legend(loc="upper right", fontsize=8)
    (axes[-1] if n > 1 else axes).set_xlabel("t [s] (after trimming)")
    if len(sys.argv) > 3:
        fig.suptitle(sys.argv[3])
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
