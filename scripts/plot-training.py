#!/usr/bin/python3
"""Accuracy against training time from `scr train` metrics logs (docs/images/training-curves.png).

    scripts/plot-training.py [--steps] OUT.png LABEL=MODEL_DIR [LABEL=MODEL_DIR ...]

Reads each model folder's metrics.jsonl (its validation lines: elapsed_s, step, within_share,
median_coord_error_m) and draws two panels against minutes of training (with --steps: against training
steps, for runs timed on machines of different speed): the share of validation frames within 5 cm / 5 deg
and the median scene-coordinate error. Needs Debian's python3-matplotlib (a docs tool,
not part of the build).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402


def validation_rows(model_dir):
    path = os.path.join(model_dir, "metrics.jsonl")
    rows = []
    with open(path) as f:
        for line in f:
            j = json.loads(line)
            if "val" in j:
                rows.append({"minutes": j["elapsed_s"] / 60.0, "step": j["step"], "frames": j["val"]["frames"],
                             "within_pct": 100.0 * j["val"]["within_share"],
                             "median_coord_error_cm": 100.0 * j["val"]["median_coord_error_m"]})
    if not rows:
        sys.exit(f"plot-training.py: {path}: no validation lines")
    return rows


def main():
    args = sys.argv[1:]
    by_steps = bool(args) and args[0] == "--steps"
    if by_steps:
        args = args[1:]
    if len(args) < 2 or any("=" not in a for a in args[1:]):
        sys.exit(__doc__)
    fig, (ax_share, ax_err) = plt.subplots(1, 2, figsize=(11, 4.2))
    frames = set()
    for arg in args[1:]:
        label, model_dir = arg.split("=", 1)
        rows = validation_rows(model_dir)
        t = [r["step" if by_steps else "minutes"] for r in rows]
        frames.update(r["frames"] for r in rows)
        ax_share.plot(t, [r["within_pct"] for r in rows], marker="o", ms=3, label=label)
        ax_err.plot(t, [r["median_coord_error_cm"] for r in rows], marker="o", ms=3, label=label)
    n = "/".join(str(f) for f in sorted(frames))
    xlabel = "training steps" if by_steps else "training time (min)"
    ax_share.set(xlabel=xlabel, ylabel="% within 5 cm / 5 deg",
                 title=f"validation: {n} test frames, network + RANSAC/PnP")
    ax_err.set(xlabel=xlabel, ylabel="median coordinate error (cm)", yscale="log",
               title="median scene-coordinate error")
    ax_err.set_yticks([2, 3, 5, 10, 20, 50])
    ax_err.yaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax_err.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    for ax in (ax_share, ax_err):
        ax.grid(True, alpha=0.3)
        if not by_steps:
            ax.axvline(15, color="grey", ls=":", lw=1)  # the cpu preset's budget
    ax_err.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args[0], dpi=100)
    print(f"wrote {args[0]}")


if __name__ == "__main__":
    main()
