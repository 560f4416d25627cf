#!/usr/bin/env python3
"""Figures of `s4c delay-sweep`, from its metrics.json: one figure per experiment,
delay_sweep_<experiment>.png. Top: the stability map (controller x delay, passivity controller
off and on; green stable, red a supervisor fault, orange the arms apart without one) and the
channel's lowest energy against the delay. Bottom: the transparency metrics against the delay.
Lines: the passivity controller off dashed, on solid; x marks a point with an unstable run.

usage: plot_delay_sweep.py metrics.json out_dir
"""
import json
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

# Per kind: (key in a run, axis label, log scale) of the bottom row.
METRICS = {
    "free_motion": [("tracking_nrmse_mean", "tracking NRMSE, mean J1-J4 [%]", True),
                    ("leader_impedance_mean", "leader impedance, mean J1-J4 [N m/rad]", True),
                    ("min_energy", "two-port energy, lowest [J]", False)],
    "hard_contact": [("force_tracking_nrmse_j24", "force tracking NRMSE, mean J2, J4 [%]", True),
                     ("z11_j24", "Z11, mean J2, J4 [N m/rad]", True),
                     ("min_energy", "two-port energy, lowest [J]", False)],
    "door": [("tracking_contact_mean", "tracking NRMSE in contact, mean J1-J4 [%]", True),
             ("force_tracking_contact_mean", "force tracking NRMSE in contact [%]", True),
             ("time_to_open", "time to open [s]", False)],
}


def num(v):
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else math.nan


def mean(values):
    v = [x for x in values if math.isfinite(x)]
    return sum(v) / len(v) if v else math.nan


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    j = json.load(open(sys.argv[1]))
    out = sys.argv[2]
    o = j["options"]
    controllers = o["controllers"]
    pcs = o["passivity"]
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for e in j["experiments"]:
        name, kind = e["name"], e["kind"]
        delays = o["door_delays_ms"] if kind == "door" else o["delays_ms"]
        runs = [r for r in j["runs"] if r["experiment"] == name]

        def at(c, pc, d):
            return [r for r in runs if r["controller"] == c and r["passivity"] == pc and r["delay_ms"] == d]

        fig, axes = plt.subplots(2, 3, figsize=(14, 7.5))
        # Stability maps: 0 stable, 1 apart, 2 fault, nan not run.
        cmap = ListedColormap(["#4caf50", "#ff9800", "#e53935"])
        for k, pc in enumerate(["off", "on"]):
            a = axes[0][k]
            if pc not in pcs:
                a.axis("off")
                continue
            grid = []
            for c in controllers:
                row = []
                for d in delays:
                    rs = at(c, pc, d)
                    if not rs:
                        row.append(math.nan)
                    elif any(r["faults"] > 0 for r in rs):
                        row.append(2)
                    elif any(not r["stable"] for r in rs):
                        row.append(1)
                    else:
                        row.append(0)
                grid.append(row)
            a.imshow(grid, cmap=cmap, vmin=0, vmax=2, aspect="auto")
            a.set_xticks(range(len(delays)))
            a.set_xticklabels([f"{d:g}" for d in delays])
            a.set_yticks(range(len(controllers)))
            a.set_yticklabels(controllers)
            a.set_xlabel("one-way delay [ms] (0: one 2 ms cycle)")
            a.set_title(f"passivity controller {pc}: green stable, red fault, orange apart", fontsize=9)
        a = axes[0][2]
        for i, c in enumerate(controllers):
            for pc in pcs:
                y = [mean([num(r["channel"]["min_energy"]) for r in at(c, pc, d)]) for d in delays]
                a.plot(delays, y, "-" if pc == "on" else "--", color=colors[i % len(colors)], marker=".",
                       label=f"{c} PC {pc}")
        a.axhline(0, color="k", lw=0.8)
        a.set_yscale("symlog", linthresh=0.01)
        a.set_xlabel("one-way delay [ms]")
        a.set_ylabel("channel energy, lowest [J]")
        a.set_title("observed channel energy (< 0: the channel generated energy)", fontsize=9)
        a.legend(fontsize=6, ncol=2)
        a.grid(alpha=0.3)
        for k, (key, label, log) in enumerate(METRICS[kind]):
            a = axes[1][k]
            for i, c in enumerate(controllers):
                for pc in pcs:
                    y = [mean([num(r.get(key)) for r in at(c, pc, d)]) for d in delays]
                    a.plot(delays, y, "-" if pc == "on" else "--", color=colors[i % len(colors)], marker=".",
                           label=f"{c} PC {pc}")
                    bad = [(d, v) for d, v in zip(delays, y)
                           if math.isfinite(v) and any(not r["stable"] for r in at(c, pc, d))]
                    if bad:
                        a.plot([p[0] for p in bad], [p[1] for p in bad], "x", color=colors[i % len(colors)], ms=8)
            if log:
                a.set_yscale("log")
            a.set_xlabel("one-way delay [ms]")
            a.set_ylabel(label)
            a.grid(alpha=0.3)
        axes[1][0].legend(fontsize=6, ncol=2)
        fig.suptitle(f"{name} ({kind}, Cf = {e['force_gain']:g}): passivity controller off dashed, on solid; "
                     "x: an unstable run", fontsize=10)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"delay_sweep_{name}.png"), dpi=100)
        plt.close(fig)


if __name__ == "__main__":
    main()
