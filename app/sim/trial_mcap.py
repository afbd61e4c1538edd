#!/usr/bin/env python3
"""Pictures of one HIL trial drawn from its MCAP recording (ramp-sim hil
--record): the robot's own recording (ramp.mcap, rotated ramp_1.mcap, ...;
ramp run --record) and the bench's ground truth (ground_truth.mcap), read
with mcap_read.py and drawn with matplotlib (Debian python3-matplotlib):
  trial.png     top view: the elevation the robot mapped (every
                /ramp/terrain_grid, foxglove_msgs/Grid, newest cell wins),
                the rocks (/sim/obstacles), the true path coloured by speed
                (/sim/ground_truth), plans (/ramp/plan) every few seconds and
                the last one, where it ended
  timeline.png  speeds (commanded, true, odometry) and stage times
                (/ramp/status stages) against trial time
Usage: trial_mcap.py DIR   (DIR holds ramp.mcap and ground_truth.mcap)"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figures  # noqa: E402  (sets the Agg backend)
import mcap_read  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

PLAN_EVERY_S = 4.0
STAGES = ("decode", "map", "plan", "e2e")


def recording_files(d, stem):
    """DIR/stem.mcap, then its rotations stem_1.mcap, stem_2.mcap, ..."""
    out, i = [], 0
    while True:
        f = os.path.join(d, "%s.mcap" % stem if i == 0 else "%s_%d.mcap" % (stem, i))
        if not os.path.exists(f):
            return out
        out.append(f)
        i += 1


def read_trial(d):
    """Per topic, [(log_time_s, message)] of both recordings."""
    by_topic = {}
    files = recording_files(d, "ramp") + recording_files(d, "ground_truth")
    if not files:
        raise SystemExit("trial_mcap.py: no ramp.mcap or ground_truth.mcap in %s "
                         "(ramp-sim hil --record writes them)" % d)
    for topic, t, m in mcap_read.messages(files):
        by_topic.setdefault(topic, []).append((t, m))
    for samples in by_topic.values():
        samples.sort(key=lambda s: s[0])
    return by_topic


def grid_layer(grid, name):
    """One float32 field of a foxglove_msgs/Grid as a (rows, columns) array."""
    field = next(f for f in grid["fields"] if f["name"] == name)
    cols, stride = grid["column_count"], grid["cell_stride"]
    rows = len(grid["data"]) // grid["row_stride"]
    raw = np.asarray(grid["data"], dtype=np.uint8).reshape(rows, grid["row_stride"])
    cells = raw[:, :cols * stride].reshape(rows, cols, stride)[:, :, field["offset"]:field["offset"] + 4]
    return np.ascontiguousarray(cells).view("<f4").reshape(rows, cols)


def elevation_mosaic(grids):
    """Every Grid's elevation on one world raster (newest known cell wins) and its extent."""
    if not grids:
        return None
    res = grids[0]["cell_size"]["x"]
    index = []
    for g in grids:
        p = g["pose"]["position"]
        index.append((int(round(p["x"] / res)), int(round(p["y"] / res))))
    rows = len(grids[0]["data"]) // grids[0]["row_stride"]
    cols = grids[0]["column_count"]
    x0, y0 = min(i[0] for i in index), min(i[1] for i in index)
    x1, y1 = max(i[0] for i in index) + cols, max(i[1] for i in index) + rows
    world = np.full((y1 - y0, x1 - x0), np.nan, dtype=np.float32)
    for g, (ix, iy) in zip(grids, index):
        e = grid_layer(g, "elevation_m")
        sub = world[iy - y0:iy - y0 + e.shape[0], ix - x0:ix - x0 + e.shape[1]]
        known = np.isfinite(e)
        sub[known] = e[known]
    return world, (x0 * res, x1 * res, y0 * res, y1 * res)


def crop_to_known(ax, world, extent, margin_m=3.0):
    """Axis limits around the cells the robot mapped."""
    rows, cols = np.nonzero(np.isfinite(world))
    if rows.size == 0:
        return
    res = (extent[1] - extent[0]) / world.shape[1]
    ax.set_xlim(extent[0] + res * cols.min() - margin_m, extent[0] + res * (cols.max() + 1) + margin_m)
    ax.set_ylim(extent[2] + res * rows.min() - margin_m, extent[2] + res * (rows.max() + 1) + margin_m)


def draw_top_view(by_topic, png):
    fig, ax = plt.subplots(figsize=(10, 5))
    mosaic = elevation_mosaic([m for _, m in by_topic.get("/ramp/terrain_grid", [])])
    if mosaic is not None:
        im = ax.imshow(mosaic[0], origin="lower", extent=mosaic[1], cmap="terrain", zorder=0)
        fig.colorbar(im, ax=ax, label="mapped elevation [m] (/ramp/terrain_grid)", shrink=0.8)
        crop_to_known(ax, *mosaic)
    for _, cloud in by_topic.get("/sim/obstacles", [])[-1:]:
        pts = np.frombuffer(bytes(cloud["data"]), dtype="<f4").reshape(-1, 5)
        for x, y, _, r, structure in pts:
            ax.add_patch(plt.Circle((x, y), r, color="black" if structure else "dimgrey",
                                    fill=False, lw=1.5, zorder=3))
    truth = by_topic.get("/sim/ground_truth", [])
    if truth:
        xs = [m["pose"]["pose"]["position"]["x"] for _, m in truth]
        ys = [m["pose"]["pose"]["position"]["y"] for _, m in truth]
        v = [m["twist"]["twist"]["linear"]["x"] for _, m in truth]
        sc = ax.scatter(xs, ys, c=v, cmap="viridis", s=4, zorder=4)
        fig.colorbar(sc, ax=ax, label="true speed [m/s] (/sim/ground_truth)", shrink=0.8)
        ax.plot(xs[-1], ys[-1], "rx", markersize=12, mew=3, zorder=6)
    for _, goal in by_topic.get("/goal_pose", []):
        p = goal["pose"]["position"]
        ax.plot(p["x"], p["y"], "*", color="gold", markeredgecolor="black", markersize=16, zorder=6)
    next_s = -1e18
    plans = by_topic.get("/ramp/plan", [])
    for i, (t, path) in enumerate(plans):
        last = i == len(plans) - 1
        if t < next_s and not last:
            continue
        next_s = t + PLAN_EVERY_S
        px = [p["pose"]["position"]["x"] for p in path["poses"]]
        py = [p["pose"]["position"]["y"] for p in path["poses"]]
        ax.plot(px, py, color="magenta", lw=2.0 if last else 0.8, alpha=1.0 if last else 0.6,
                zorder=5, label="plan (/ramp/plan)" if last else None)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m] (odom)")
    ax.set_ylabel("y [m]")
    ax.set_title("the trial drawn from its MCAP recording (x: where it ended, star: the goal)")
    if plans:
        ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def draw_timeline(by_topic, png):
    truth = by_topic.get("/sim/ground_truth", [])
    starts = [s[0][0] for s in by_topic.values() if s]
    t0 = truth[0][0] if truth else min(starts)
    fig, (speeds, stages) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)

    def line(ax, topic, value, label, **kw):
        samples = by_topic.get(topic, [])
        if samples:
            ax.plot([t - t0 for t, _ in samples], [value(m) for _, m in samples], label=label, **kw)

    line(speeds, "/ramp/cmd", lambda m: 0.5 * (m["left_mps"] + m["right_mps"]),
         "commanded (/ramp/cmd)")
    line(speeds, "/sim/ground_truth", lambda m: m["twist"]["twist"]["linear"]["x"],
         "true (/sim/ground_truth)")
    line(speeds, "/odom", lambda m: m["twist"]["twist"]["linear"]["x"], "odometry (/odom)", lw=0.8)
    speeds.set_ylabel("speed [m/s]")
    speeds.legend(loc="upper left")
    for name in STAGES:
        line(stages, "/ramp/status",
             lambda m, n=name: next((s["last_ms"] for s in m["stages"] if s["name"] == n), np.nan),
             name, marker=".")
    stages.set_ylabel("stage time, last [ms] (/ramp/status)")
    stages.set_xlabel("time since the first ground-truth pose [s] (the recording's clock)")
    stages.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    d = sys.argv[1]
    by_topic = read_trial(d)
    draw_top_view(by_topic, os.path.join(d, "trial.png"))
    draw_timeline(by_topic, os.path.join(d, "timeline.png"))
    print(" ".join("%s %d" % (t, len(s)) for t, s in sorted(by_topic.items())))


if __name__ == "__main__":
    main()
