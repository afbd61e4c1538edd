#!/usr/bin/env python3
"""Plots a flight recorder export (`ramp recorder FILE --csv`): wheel commands
and measured speeds, the drive state, the inputs' ages and the stage times
over the recorded seconds. Called by `ramp recorder --plot`; usable alone:
    recorder_plot.py CYCLES.csv OUT.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def column(rows, name):
    return [float(r[name]) for r in rows]


def main(csv_path, png_path):
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{csv_path}: no cycles to plot")
    t0 = float(rows[0]["wall_time_s"])
    t = [float(r["wall_time_s"]) - t0 for r in rows]
    fig, ax = plt.subplots(4, 1, figsize=(10, 9), sharex=True)
    for name, style in (("cmd_left_mps", "-"), ("cmd_right_mps", "-"),
                        ("wheel_left_mps", ":"), ("wheel_right_mps", ":"), ("v_mps", "--")):
        ax[0].plot(t, column(rows, name), style, label=name)
    ax[0].set_ylabel("m/s")
    ax[0].legend(loc="upper right", fontsize="small", ncol=3)
    states = sorted({r["drive_state"] for r in rows})
    index = {s: i for i, s in enumerate(states)}
    ax[1].step(t, [index[r["drive_state"]] for r in rows], where="post")
    ax[1].set_yticks(range(len(states)))
    ax[1].set_yticklabels(states, fontsize="small")
    ax[1].set_ylabel("drive state")
    for name in ("pose_age_s", "scan_age_s", "map_age_s"):
        ax[2].plot(t, column(rows, name), label=name)
    ax[2].set_ylabel("input age [s]")
    ax[2].legend(loc="upper right", fontsize="small")
    for name in ("plan_ms", "can_write_ms", "cycle_ms"):
        ax[3].plot(t, column(rows, name), label=name)
    ax[3].set_ylabel("stage time [ms]")
    ax[3].set_xlabel(f"s since {t0:.3f} (wall clock)")
    ax[3].legend(loc="upper right", fontsize="small")
    fig.suptitle(f"flight recorder: {len(rows)} cycles")
    fig.tight_layout()
    fig.savefig(png_path, dpi=100)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
