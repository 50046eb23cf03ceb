#!/usr/bin/env python3
"""Draws the evaluation plots from the CSVs pointing-eval writes into a report folder.

usage: python3 training/eval/plots.py REPORT_DIR [--take SUBJECT/TAKE] [--seconds S]

Writes REPORT_DIR/direction_error.png (paper Fig. 15), confusion.png (Table 3) and
likelihood_trace.png (Fig. 16). Needs Debian's python3-matplotlib only.
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PHASES = ["non_gesture", "move_to", "point_to"]
COLOURS = {"non_gesture": "tab:gray", "move_to": "tab:orange", "point_to": "tab:blue"}
ESTIMATORS = ["hmm", "hmm_posterior", "head_hand", "shoulder_hand", "elbow_hand", "projection"]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def plot_direction(rows, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for ax, scale in zip(axes, ["large", "small"]):
        for est in ESTIMATORS:
            pts = sorted((float(r["angle_deg"]), float(r["error_deg"])) for r in rows
                         if r["scale"] == scale and r["estimator"] == est and r["axis"] == "azimuth")
            if pts:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", ms=3, label=est)
        ax.set_title(f"{scale} gestures")
        ax.set_xlabel("true direction, azimuth in the arm frame (deg; 0 outward, 90 forward)")
        ax.set_xlim(-5, 185)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("mean direction error (deg)")
    axes[0].legend(fontsize=8)
    fig.suptitle("Direction error per direction (cf. paper Fig. 15)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_confusion(rows, out):
    m = [[math.nan] * 3 for _ in range(3)]
    for r in rows:
        if r["fraction"] != "":
            m[PHASES.index(r["truth"])][PHASES.index(r["decided"])] = float(r["fraction"])
    fig, ax = plt.subplots(figsize=(4.8, 4.2))
    ax.imshow([[0 if math.isnan(v) else v for v in row] for row in m], cmap="Blues", vmin=0, vmax=1)
    for i in range(3):
        for j in range(3):
            text = "null" if math.isnan(m[i][j]) else f"{100 * m[i][j]:.1f} %"
            ax.text(j, i, text, ha="center", va="center",
                    color="white" if not math.isnan(m[i][j]) and m[i][j] > 0.5 else "black")
    ax.set_xticks(range(3), PHASES)
    ax.set_yticks(range(3), PHASES)
    ax.set_xlabel("decided")
    ax.set_ylabel("truth")
    ax.set_title("Phase confusion (rows sum to 1)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_trace(rows, out, take, seconds):
    if take is None:
        cascade = [r for r in rows if r["session"] == "cascade"]
        first = (cascade or rows)[0]
        take = first["subject"] + "/" + first["take"]
    subject, name = take.split("/", 1)
    sel = [r for r in rows if r["subject"] == subject and r["take"] == name]
    if not sel:
        sys.exit(f"plots.py: take {take} not in trace.csv")
    t0 = float(sel[0]["time_s"])
    sel = [r for r in sel if float(r["time_s"]) - t0 <= seconds]
    t = [float(r["time_s"]) - t0 for r in sel]
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(11, 5), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 1]})
    for k, phase in enumerate(PHASES):
        # p(O | lambda_C) normalised over the three classes, as the paper's Fig. 16 plots it.
        probs = []
        for r in sel:
            lls = [r[f"ll_{p}"] for p in PHASES]
            if "" in lls:
                probs.append(math.nan)
                continue
            v = [float(x) for x in lls]
            top = max(v)
            z = sum(math.exp(x - top) for x in v)
            probs.append(math.exp(v[k] - top) / z)
        ax.plot(t, probs, color=COLOURS[phase], label=phase, lw=1.2)
    ax.set_ylabel("normalised p(O | class)")
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title(f"Likelihood trace of {take} (cf. paper Fig. 16)")
    for row, key in ((0, "truth"), (1, "phase")):
        for i, r in enumerate(sel):
            t1 = t[i + 1] if i + 1 < len(t) else t[i]
            bx.broken_barh([(t[i], max(t1 - t[i], 1e-3))], (row, 0.8), color=COLOURS[r[key]])
    bx.set_yticks([0.4, 1.4], ["truth", "decided"])
    bx.set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("report_dir")
    ap.add_argument("--take", help="SUBJECT/TAKE for the trace (default: the first cascade take)")
    ap.add_argument("--seconds", type=float, default=60.0, help="length of the trace (s)")
    args = ap.parse_args()
    d = args.report_dir
    try:
        plot_direction(read_csv(os.path.join(d, "per_direction.csv")),
                       os.path.join(d, "direction_error.png"))
        plot_confusion(read_csv(os.path.join(d, "confusion.csv")), os.path.join(d, "confusion.png"))
        trace = read_csv(os.path.join(d, "trace.csv"))
        if trace:
            plot_trace(trace, os.path.join(d, "likelihood_trace.png"), args.take, args.seconds)
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"plots.py: {e}")


if __name__ == "__main__":
    main()
