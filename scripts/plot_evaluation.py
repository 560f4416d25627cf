#!/usr/bin/env python3
"""Bar charts of the transparency metrics (like the paper's transparency figure): one PNG per
experiment and metric, one panel per joint, each with its own y scale (J1 would otherwise dwarf
J2-J4), controllers side by side with their std as error bars. The metrics cannot be negative,
so the error bars stop at zero. J2 and J4 are the paper's headline joints; `*` marks a
difference from 4c-DC with p < 0.05 (Welch's t-test).

usage: plot_evaluation.py metrics.json out_dir
"""
import json
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HEADLINE = (2, 4)


def number(v):
    return math.nan if v is None else float(v)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    data = json.load(open(sys.argv[1]))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for name, exp in data["experiments"].items():
        info = exp.get("metric_info", {})
        controllers = exp.get("settings", {}).get("controllers") or list(next(iter(exp["summary"].values())))
        for key, per_controller in exp["summary"].items():
            if "estimation" in key:
                continue
            joints = max(len(per_controller[c]["mean"]) for c in per_controller)
            fig, axes = plt.subplots(1, joints, figsize=(2.6 * joints + 1, 3.2), squeeze=False)
            for j, ax in enumerate(axes[0]):
                shown = [c for c in controllers if c in per_controller]
                mean = [number(per_controller[c]["mean"][j]) for c in shown]
                std = [number(per_controller[c]["std"][j]) for c in shown]
                std = [0.0 if math.isnan(s) else s for s in std]
                # Clipped at zero: the lower bar never goes below the axis.
                lower = [min(s, m) if not math.isnan(m) else 0.0 for s, m in zip(std, mean)]
                xs = range(len(shown))
                ax.bar(xs, mean, 0.7, yerr=[lower, std], capsize=2,
                       color=[colors[i % len(colors)] for i in xs])
                top = max([m + s for m, s in zip(mean, std) if not math.isnan(m)] or [1.0])
                for i, c in enumerate(shown):
                    p = per_controller[c].get("p_vs_4c_dc", [None] * joints)[j]
                    if c != "4c-DC" and p is not None and p < 0.05 and not math.isnan(mean[i]):
                        ax.text(i, mean[i] + std[i] + 0.02 * top, "*", ha="center", fontsize=10)
                ax.set_ylim(0, 1.12 * top)
                ax.set_xticks(list(xs))
                ax.set_xticklabels(shown, rotation=60, ha="right", fontsize=7)
                headline = " (headline)" if j + 1 in HEADLINE else ""
                ax.set_title(f"J{j + 1}{headline}", fontsize=9, fontweight="bold" if headline else "normal")
                ax.grid(axis="y", alpha=0.3)
                if j == 0:
                    ax.set_ylabel(info.get(key, {}).get("unit", ""))
            title = info.get(key, {}).get("title", key)
            fig.suptitle(f"{name}: {title}", fontsize=9)
            fig.tight_layout()
            fig.savefig(os.path.join(sys.argv[2], f"{name}_{key}.png"), dpi=110)
            plt.close(fig)


if __name__ == "__main__":
    main()
