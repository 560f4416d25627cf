#!/usr/bin/env python3
"""Figures of the door study (like the paper's door figure): per controller, joint positions and
external torques of leader and follower over time with the contact period shaded, plus the
door and handle angles; and one plot of the door angle of every controller.

usage: plot_door.py results_dir     (reads metrics.json and trials/<controller>.csv there)

A trial CSV is read row by row, keeping only the columns plotted: a 30-minute run's CSV is 1.6 GB
of text. Past MAX_POINTS rows the curves show every k-th sample (the title says so); the contact
shading is computed from every row.
"""
import csv
import json
import os
import sys
from array import array

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_spans import spans


MAX_POINTS = 20000


def read(path, names, threshold):
    """The columns `names` of an s4c log CSV (by name without the unit: `q_l.J1[rad]` -> "q_l.J1"),
    every step-th row; and from every row the times and the contact flags (any part; forearm or
    upper arm). Returns (columns, t, any_contact, body, step, rows)."""
    with open(path) as f:
        rows = sum(1 for _ in f) - 1
    step = max(1, -(-rows // MAX_POINTS)) if rows > MAX_POINTS else 1
    num = lambda v: float(v) if v else float("nan")  # noqa: E731
    with open(path) as f:
        reader = csv.reader(f)
        head = [h.split("[")[0] for h in next(reader)]
        at = {h: i for i, h in enumerate(head)}
        cols = {h: array("d") for h in names}
        t, any_contact, body = array("d"), bytearray(), bytearray()
        it, iu, ifa, ie, ib = (at[h] for h in ("t", "contact.upper_arm", "contact.forearm", "contact.end_effector",
                                               "contact.base"))
        for k, r in enumerate(reader):
            a, b, c, e = num(r[iu]), num(r[ifa]), num(r[ie]), num(r[ib])
            t.append(num(r[it]))
            body.append(a + b > threshold)
            any_contact.append(a + b + c + e > threshold)
            if k % step == 0:
                for h in names:
                    cols[h].append(num(r[at[h]]))
    return cols, t, any_contact, body, step, rows


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    meta = json.load(open(os.path.join(out, "metrics.json")))
    threshold = meta["contact_threshold"]
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red"]
    fig_all, ax_all = plt.subplots(figsize=(8, 3.2))
    for name, m in meta["controllers"].items():
        names = ["t", "door_angle", "handle_angle"] + [f"{c}.J{j + 1}" for c in
                                                       ("q_l", "q_f", "tau_h_hat", "tau_e_hat", "tau_e_true")
                                                       for j in range(4)]
        d, t_all, any_contact, body, step, rows = read(os.path.join(out, m["trial_csv"]), names, threshold)
        t = d["t"]
        fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
        for ax in axes:
            for a, b in spans(t_all, any_contact):
                ax.axvspan(a, b, color="0.85", lw=0)
            for a, b in spans(t_all, body):
                ax.axvspan(a, b, color="tab:purple", alpha=0.15, lw=0)
        for j in range(4):
            axes[0].plot(t, d[f"q_l.J{j + 1}"], color=colors[j], lw=1.2, label=f"J{j + 1} leader")
            axes[0].plot(t, d[f"q_f.J{j + 1}"], color=colors[j], lw=1.0, ls="--", label=f"J{j + 1} follower")
            axes[1].plot(t, d[f"tau_h_hat.J{j + 1}"], color=colors[j], lw=1.2, label=f"J{j + 1} tau_h_hat")
            axes[1].plot(t, d[f"tau_e_hat.J{j + 1}"], color=colors[j], lw=1.0, ls="--", label=f"J{j + 1} tau_e_hat")
            axes[1].plot(t, d[f"tau_e_true.J{j + 1}"], color=colors[j], lw=0.6, ls=":")
        axes[0].set_ylabel("joint position [rad]")
        axes[0].legend(fontsize=6, ncol=4, loc="upper left")
        axes[1].set_ylabel("external torque [N m]")
        axes[1].legend(fontsize=6, ncol=4, loc="upper left")
        axes[1].set_title("solid: leader tau_h_hat, dashed: follower tau_e_hat, dotted: exact contact torque", fontsize=8)
        axes[2].plot(t, d["door_angle"], color="k", label="door")
        axes[2].plot(t, d["handle_angle"], color="tab:gray", label="handle")
        axes[2].axhline(meta["open_angle"], color="k", lw=0.5, ls=":")
        axes[2].set_ylabel("angle [rad]")
        axes[2].set_xlabel("t [s]")
        axes[2].legend(fontsize=7, loc="upper left")
        every = f"; curves: every {step}th of {rows} samples" if step > 1 else ""
        fig.suptitle(f"door opening, {name} (grey: contact; purple: forearm or upper arm{every})")
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"door_{name}.png"), dpi=100)
        plt.close(fig)
        ax_all.plot(t, d["door_angle"], label=name)
    ax_all.axhline(meta["open_angle"], color="k", lw=0.5, ls=":")
    ax_all.set_xlabel("t [s]")
    ax_all.set_ylabel("door angle [rad]")
    ax_all.grid(alpha=0.3)
    ax_all.legend(fontsize=7, ncol=3)
    fig_all.tight_layout()
    fig_all.savefig(os.path.join(out, "door_angle.png"), dpi=110)


if __name__ == "__main__":
    main()
