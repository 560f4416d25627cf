#!/usr/bin/env python3
"""Plot of a controller-parameter sweep: Z11 at J2 (with Cp / (1 - Cf) for a Cf sweep, Cp the
configured position gain from the CSV's cp_over_one_minus_cf_2 column) and the smallest absorbed
energy (passivity), unstable points marked.

usage: plot_sweep.py sweep_<parameter>.csv out.png
"""
import csv
import math
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    # s4c log CSV: headers `<channel>.<column>[<unit>]`; keyed here without the unit.
    rows = [{k.split("[")[0]: v for k, v in r.items()} for r in csv.DictReader(open(sys.argv[1]))]
    param = list(rows[0])[0]
    x = [float(r[param]) for r in rows]
    stable = [r["stable"] == "1" for r in rows]
    z11 = [float(r["z11.J2"]) if r["z11.J2"] else math.nan for r in rows]
    energy = [float(r["min_energy"]) for r in rows]
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.4))
    a.plot(x, z11, "o-", label="Z11 at J2 (sim)")
    for xi, zi, s in zip(x, z11, stable):
        if not s:
            a.plot(xi, zi, "rx", ms=10)
    if param == "cf" and "cp_over_one_minus_cf.J2" in rows[0]:
        pairs = [(xi, float(r["cp_over_one_minus_cf.J2"] or "nan")) for xi, r in zip(x, rows)]
        pairs = [(xi, e) for xi, e in pairs if math.isfinite(e)]
        a.plot([p[0] for p in pairs], [p[1] for p in pairs], "k--", lw=1, label="Cp / (1 - Cf)")
    a.set_xlabel(param)
    a.set_ylabel("N m / rad")
    a.set_yscale("log")
    a.legend(fontsize=8)
    a.grid(alpha=0.3)
    b.plot(x, energy, "o-")
    b.axhline(0, color="k", lw=0.8)
    b.set_xlabel(param)
    b.set_ylabel("min absorbed energy [J]")
    b.set_title("passive while >= 0", fontsize=9)
    b.grid(alpha=0.3)
    fig.suptitle("sweep (red x: unstable)", fontsize=10)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
