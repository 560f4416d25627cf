#!/usr/bin/env python3
"""Bar charts of the transparency metrics, controllers side by side with error bars (like the
paper's transparency figure): one PNG per experiment and metric, joints J1-J4 as groups.

usage: plot_evaluation.py metrics.json out_dir
"""
import json
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TITLES = {
    "tracking_nrmse": ("free-motion position tracking NRMSE", "%"),
    "leader_impedance": ("leader impedance", "N m / rad"),
    "force_tracking_nrmse": ("hard-contact force tracking NRMSE", "%"),
    "z11": ("maximum transmittable impedance Z11", "N m / rad"),
}


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    data = json.load(open(sys.argv[1]))
    for name, exp in data["experiments"].items():
        for key, per_controller in exp["summary"].items():
            if key not in TITLES:
                continue
            controllers = list(per_controller)
            fig, ax = plt.subplots(figsize=(8, 3.4))
            width = 0.8 / len(controllers)
            for i, c in enumerate(controllers):
                mean = [m if m is not None else math.nan for m in per_controller[c]["mean"]]
                std = per_controller[c]["std"]
                xs = [j + (i - (len(controllers) - 1) / 2) * width for j in range(len(mean))]
                ax.bar(xs, mean, width, yerr=std, capsize=2, label=c)
            ax.set_xticks(range(4))
            ax.set_xticklabels(["J1", "J2", "J3", "J4"])
            title, unit = TITLES[key]
            ax.set_title(f"{name}: {title}")
            ax.set_ylabel(unit)
            ax.grid(axis="y", alpha=0.3)
            ax.legend(fontsize=7, ncol=3)
            if key in ("leader_impedance", "z11"):
                ax.set_yscale("log")
            fig.tight_layout()
            fig.savefig(os.path.join(sys.argv[2], f"{name}_{key}.png"), dpi=110)
            plt.close(fig)


if __name__ == "__main__":
    main()
