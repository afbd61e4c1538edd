#!/usr/bin/env python3
"""Animation of one HIL trial: per frame (0.5 s of trial time), top-down, the
scenario's rocks, the map as the robot saw it (rt/ramp/map), a sample of its
rollouts (rt/ramp/rollouts: grey, red where infeasible), its plan
(rt/ramp/plan), the robot's path so far and its pose. Read from the trial's
MCAP recording when DIR holds one (ramp-sim hil --record: ramp.mcap and
ground_truth.mcap, the truth's path and /sim/obstacles), else from trace.csv
and frames/ (ramp-sim hil --frames). Drawn with matplotlib.animation's Pillow
writer (Debian python3-matplotlib, python3-pil).
Usage: animate.py DIR -> DIR/run.gif"""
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
FRAME_PERIOD_S = 0.5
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


def frames_from_mcap(d):
    """What read_frames and read_trace give, from the trial's MCAP: each frame the newest
    map, plan and rollouts at its time and the true pose."""
    import trial_mcap
    by_topic = trial_mcap.read_trial(d)
    truth = by_topic.get("/sim/ground_truth", [])
    if not truth:
        raise SystemExit("animate: %s has no /sim/ground_truth (ramp-sim hil --record)" % d)
    t0 = truth[0][0]
    pts = [(m["pose"]["pose"]["position"]["x"], m["pose"]["pose"]["position"]["y"],
            m["twist"]["twist"]["linear"]["x"], True, t - t0) for t, m in truth]
    obstacles = []
    for _, cloud in by_topic.get("/sim/obstacles", [])[-1:]:
        for x, y, _, r, structure in np.frombuffer(bytes(cloud["data"]), "<f4").reshape(-1, 5):
            obstacles.append(("structure" if structure else "rock", x, y, r))
    status = by_topic.get("/ramp/status", [])
    outcome = status[-1][1]["state"] if status else ""
    newest = {topic: 0 for topic in ("/ramp/map", "/ramp/plan", "/ramp/rollouts")}
    frames, plans, rollouts, k = [], {}, {}, 0

    def latest(topic, t):
        samples = by_topic.get(topic, [])
        while newest[topic] + 1 < len(samples) and samples[newest[topic] + 1][0] <= t:
            newest[topic] += 1
        return samples[newest[topic]][1] if samples and samples[newest[topic]][0] <= t else None

    for t, m in truth:
        if t - t0 < FRAME_PERIOD_S * len(frames):
            continue
        q = m["pose"]["pose"]["orientation"]
        fr = {"frame": str(k), "t_s": str(t - t0), "x_m": str(m["pose"]["pose"]["position"]["x"]),
              "y_m": str(m["pose"]["pose"]["position"]["y"]),
              "yaw_rad": str(np.arctan2(2 * (q["w"] * q["z"] + q["x"] * q["y"]),
                                        1 - 2 * (q["y"] ** 2 + q["z"] ** 2))), "map_file": ""}
        grid = latest("/ramp/map", t)
        if grid is not None:
            info = grid["info"]
            fr["cells"] = np.asarray(grid["data"]).astype(np.uint8).reshape(info["height"],
                                                                            info["width"])
            fr.update(origin_x_m=str(info["origin"]["position"]["x"]), resolution_m=str(
                info["resolution"]), origin_y_m=str(info["origin"]["position"]["y"]))
        path = latest("/ramp/plan", t)
        if path is not None:
            plans[k] = [(p["pose"]["position"]["x"], p["pose"]["position"]["y"])
                        for p in path["poses"]]
        cloud = latest("/ramp/rollouts", t)
        if cloud is not None:
            points = np.frombuffer(bytes(cloud["data"]), "<f4").reshape(-1, 5)
            for x, y, _, cost, index in zip(*points.T[:4], points[:, 4].view("<u4")):
                one = rollouts.setdefault(k, {}).setdefault(int(index), ([], [], float(cost)))
                one[0].append(x)
                one[1].append(y)
        frames.append(fr)
        k += 1
    return (frames, plans, rollouts), (pts, obstacles, outcome)


def map_layer(d, fr):
    """The frame's cells as a masked array and its extent, or None without a map."""
    if "cells" in fr:
        cells = fr["cells"]
    elif fr["map_file"]:
        cells = np.load(os.path.join(d, "frames", fr["map_file"]))
    else:
        return None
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
    if os.path.exists(os.path.join(d, "ramp.mcap")):
        (frames, plans, rollouts), (pts, obstacles, outcome) = frames_from_mcap(d)
    else:
        pts, obstacles, outcome = figures.read_trace(os.path.join(d, "trace.csv"))
        frames, plans, rollouts = read_frames(d)
    if not frames:
        raise SystemExit("animate: %s has no frames" % d)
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
