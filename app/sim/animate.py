#!/usr/bin/env python3
"""Animation of one HIL trial (ramp-sim hil --frames): per frame, top-down, the
scenario's rocks (from trace.csv), the map as the robot saw it (rt/ramp/map),
a sample of its rollouts (rt/ramp/rollouts: grey, red where infeasible), its
plan (rt/ramp/plan), the robot's path so far and its pose. Drawn with
matplotlib.animation's Pillow writer (Debian python3-matplotlib, python3-pil).
Usage: animate.py DIR   (DIR holds trace.csv and frames/) -> DIR/run.gif"""
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figures  # noqa: E402  (sets the Agg backend)
import matplotlib.animation as animation  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

FPS = 4  # frames are 0.5 s of simulated time apart: twice real time
# Cells: 255 unknown (transparent), 0 free, 100 occupied (the OccupancyGrid's -1 / 0 / 100).
MAP_COLOURS = ListedColormap([(0.75, 0.9, 0.75, 0.8), (0.8, 0.1, 0.1, 0.9)])


def read_frames(d):
    with open(os.path.join(d, "frames", "frames.csv")) as f:
        frames = list(csv.DictReader(f))
    plans = {}
    with open(os.path.join(d, "frames", "plans.csv")) as f:
        for r in csv.DictReader(f):
            plans.setdefault(int(r["frame"]), []).append((float(r["x_m"]), float(r["y_m"])))
    rollouts = {}  # frame -> rollout -> ([x], [y], cost)
    path = os.path.join(d, "frames", "rollouts.csv")
    if os.path.exists(path):  # recordings from before rollouts were recorded have none
        with open(path) as f:
            for r in csv.DictReader(f):
                one = rollouts.setdefault(int(r["frame"]), {}).setdefault(
                    int(r["rollout"]), ([], [], float(r["cost"])))
                one[0].append(float(r["x_m"]))
                one[1].append(float(r["y_m"]))
    return frames, plans, rollouts


def map_layer(d, fr):
    """The frame's cells as a masked array and its extent, or None without a map."""
    if not fr["map_file"]:
        return None
    cells = np.load(os.path.join(d, "frames", fr["map_file"]))
    shown = np.ma.masked_where(cells == 255, (cells >= 50).astype(float))
    res = float(fr["resolution_m"])
    x0, y0 = float(fr["origin_x_m"]), float(fr["origin_y_m"])
    rows, cols = cells.shape
    return shown, (x0, x0 + cols * res, y0, y0 + rows * res)


def bounds(pts, frames, obstacles):
    xs = [p[0] for p in pts] + [float(f["x_m"]) for f in frames]
    ys = [p[1] for p in pts] + [float(f["y_m"]) for f in frames]
    near = [(x, y) for _, x, y, _ in obstacles if min(xs) - 15 < x < max(xs) + 15]
    xs += [x for x, _ in near]
    ys += [y for _, y in near]
    return min(xs) - 5, max(xs) + 10, min(ys) - 8, max(ys) + 8


def animate(d):
    pts, obstacles, outcome = figures.read_trace(os.path.join(d, "trace.csv"))
    frames, plans, rollouts = read_frames(d)
    if not frames:
        raise SystemExit("animate: %s/frames/frames.csv has no frames" % d)
    x0, x1, y0, y1 = bounds(pts, frames, obstacles)
    fig, ax = plt.subplots(figsize=(8, 4.5))

    def draw(i):
        fr = frames[i]
        t = float(fr["t_s"])
        ax.clear()
        layer = map_layer(d, fr)
        if layer is not None:
            ax.imshow(layer[0], origin="lower", extent=layer[1], cmap=MAP_COLOURS, vmin=0, vmax=1,
                      interpolation="nearest", zorder=1)
        figures.draw_obstacles(ax, obstacles, fill=False)  # the map shows through
        done = [p for p in pts if p[4] <= t]
        if done:
            ax.plot([p[0] for p in done], [p[1] for p in done], "k-", lw=1.5, zorder=3, label="path")
        for xs, ys, cost in rollouts.get(int(fr["frame"]), {}).values():
            ax.plot(xs, ys, "-", lw=0.6, zorder=4, alpha=0.6,
                    color=(0.85, 0.3, 0.3) if cost < 0 else (0.35, 0.35, 0.35))
        plan = plans.get(int(fr["frame"]), [])
        if plan:
            ax.plot([p[0] for p in plan], [p[1] for p in plan], "b-", lw=2, zorder=6, label="plan")
        x, y, yaw = float(fr["x_m"]), float(fr["y_m"]), float(fr["yaw_rad"])
        ax.plot(x, y, "o", color="orange", markersize=8, zorder=5)
        ax.arrow(x, y, 1.5 * np.cos(yaw), 1.5 * np.sin(yaw), width=0.12, color="orange", zorder=5)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal")
        ax.set_xlabel("x [m] (up the hill)")
        ax.set_ylabel("y [m]")
        last = i == len(frames) - 1
        ax.set_title("t = %.1f s%s   map: green free, red occupied; rollouts grey (red: "
                     "infeasible); blue plan; grey circles rocks"
                     % (t, ("   " + outcome) if last and outcome else ""), fontsize=9)

    anim = animation.FuncAnimation(fig, draw, frames=len(frames), interval=1000 // FPS)
    out = os.path.join(d, "run.gif")
    anim.save(out, writer=animation.PillowWriter(fps=FPS), dpi=80)
    plt.close(fig)
    return out


if __name__ == "__main__":
    print(animate(sys.argv[1]))
