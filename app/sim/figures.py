#!/usr/bin/env python3
"""Figures of a ramp-sim experiment directory (trials.csv, traces/), drawn with
matplotlib (Debian python3-matplotlib):
  success_vs_speed.png  success rate vs average speed of successful trials (paper Fig. 9)
  collisions.png        rock collision rate, raytracing (p1, p2) vs inflation (p3, ramp*) (Fig. 8)
  trial_<pipeline>.png  one representative trial per pipeline, top-down (Fig. 7)
  factor_<name>.png     a family's experiment: success rate per bin of one sampled
                        dimension, per pipeline (factors.csv, Wilson 95%)
  failures.png          where each failed trial ended, coloured by outcome
Infeasible trials (trials.csv's feasible = 0) are left out of the rates.
Usage: figures.py DIR
       figures.py trial DIR   one trial's DIR/trace.csv (ramp-sim hil) -> DIR/trial.png"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

RAYTRACING = {"p1", "p2"}  # Table I: pipelines 1 and 2 map by raytracing


def wilson(k, n, z=1.96):
    if n == 0:
        return 0.0, 1.0
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)


def load(d):
    with open(os.path.join(d, "trials.csv")) as f:
        rows = list(csv.DictReader(f))
    order = []
    for r in rows:
        if r["pipeline"] not in order:
            order.append(r["pipeline"])
    return rows, order


def feasible(rows):
    """The trials in the rates: all but those judged infeasible (no column: all)."""
    return [r for r in rows if r.get("feasible", "") != "0"]


def success_vs_speed(d, rows, order):
    fig, ax = plt.subplots(figsize=(5, 4))
    for p in order:
        rs = [r for r in rows if r["pipeline"] == p]
        if not rs:
            continue
        ok = [float(r["avg_speed_mps"]) for r in rs if r["outcome"] == "goal"]
        rate = len(ok) / len(rs)
        lo, hi = wilson(len(ok), len(rs))
        speed = sum(ok) / len(ok) if ok else 0.0
        ax.errorbar(speed, 100 * rate, yerr=[[100 * (rate - lo)], [100 * (hi - rate)]], fmt="o", capsize=3,
                    label=p)
    # A legend, not labels at the points: pipelines close in speed and success overlapped.
    ax.legend(loc="best", fontsize="small")
    ax.set_xlabel("average speed of successful trials [m/s]")
    ax.set_ylabel("success rate [%] (Wilson 95%)")
    ax.set_ylim(-5, 105)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "success_vs_speed.png"), dpi=120)


def collisions(d, rows, order):
    fig, ax = plt.subplots(figsize=(5, 4))
    names, rates, errs, colours = [], [], [[], []], []
    for p in order:
        rs = [r for r in rows if r["pipeline"] == p]
        if not rs:
            continue
        k = sum(1 for r in rs if r["outcome"] == "collision" and r["hit"] == "rock")
        rate = k / len(rs)
        lo, hi = wilson(k, len(rs))
        names.append(p)
        rates.append(100 * rate)
        errs[0].append(100 * (rate - lo))
        errs[1].append(100 * (hi - rate))
        colours.append("tab:red" if p.split("-")[0] in RAYTRACING else "tab:green")
    ax.bar(names, rates, yerr=errs, color=colours, capsize=3)
    ax.set_ylabel("rock collision rate [%] (Wilson 95%)")
    ax.set_title("red: raytracing map, green: ground point inflation")
    ax.set_ylim(0, 105)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "collisions.png"), dpi=120)


def read_trace(path):
    pts, obstacles, outcome = [], [], ""
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line.startswith("# outcome:"):
                outcome = line.split(":", 1)[1].strip()
            elif line.startswith("# rock") or line.startswith("# structure"):
                kind, x, y, r = line[2:].split(",")
                obstacles.append((kind, float(x), float(y), float(r)))
            elif line and line[0].isdigit():
                t, x, y, v, known = line.split(",")[:5]
                pts.append((float(x), float(y), float(v), known == "1", float(t)))
    return pts, obstacles, outcome


def draw_obstacles(ax, obstacles, fill=True):
    for kind, x, y, rad in obstacles:
        ax.add_patch(plt.Circle((x, y), rad, color="grey" if kind == "rock" else "black", fill=fill,
                                lw=1.5, zorder=2))


def draw_trial(trace_path, label, png_path):
    """Top-down picture of one trial: obstacles, the path coloured by speed, the end."""
    pts, obstacles, outcome = read_trace(trace_path)
    fig, ax = plt.subplots(figsize=(8, 4))
    draw_obstacles(ax, obstacles)
    sc = ax.scatter([q[0] for q in pts], [q[1] for q in pts], c=[q[2] for q in pts], cmap="viridis",
                    s=[10 if q[3] else 4 for q in pts])
    if pts:
        ax.plot(pts[-1][0], pts[-1][1], "rx", markersize=12, mew=3)
    fig.colorbar(sc, ax=ax, label="speed [m/s] (large dots: robot in known free space)")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m] (up the hill)")
    ax.set_ylabel("y [m]")
    ax.set_title("%s: %s" % (label, outcome))
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)
    plt.close(fig)


def trial_picture(d, rows, order):
    for p in order:
        rs = [r for r in rows if r["pipeline"] == p]
        if not rs:
            continue
        # Representative: the most common outcome, lowest seed with it.
        counts = {}
        for r in rs:
            counts[r["outcome"]] = counts.get(r["outcome"], 0) + 1
        common = max(counts, key=counts.get)
        r = min((r for r in rs if r["outcome"] == common), key=lambda r: int(r["seed"]))
        path = os.path.join(d, "traces", "%s_%s.csv" % (p, r["seed"]))
        if not os.path.exists(path):
            continue
        draw_trial(path, "%s seed %s" % (p, r["seed"]), os.path.join(d, "trial_%s.png" % p))


def factor_figures(d, order):
    """One figure per sampled dimension: success per bin, pipelines side by side."""
    path = os.path.join(d, "factors.csv")
    if not os.path.exists(path):
        return
    with open(path) as f:
        rows = list(csv.DictReader(f))
    factors = []
    for r in rows:
        if r["factor"] not in factors:
            factors.append(r["factor"])
    width = 0.8 / max(1, len(order))
    for name in factors:
        rs = [r for r in rows if r["factor"] == name]
        bins = []
        for r in rs:
            if r["bin"] not in bins:
                bins.append(r["bin"])
        fig, ax = plt.subplots(figsize=(max(5, 1.2 * len(bins) + 2), 4))
        for i, p in enumerate(order):
            xs, ys, lo, hi = [], [], [], []
            for b, label in enumerate(bins):
                r = next((r for r in rs if r["bin"] == label and r["pipeline"] == p), None)
                if r is None or int(r["trials"]) == 0:
                    continue
                rate = 100.0 * int(r["goal"]) / int(r["trials"])
                xs.append(b + (i - (len(order) - 1) / 2) * width)
                ys.append(rate)
                lo.append(rate - float(r["success_lo_pct"]))
                hi.append(float(r["success_hi_pct"]) - rate)
            ax.errorbar(xs, ys, yerr=[lo, hi], fmt="o", capsize=3, label=p)
        ax.set_xticks(range(len(bins)))
        ax.set_xticklabels(bins, rotation=20 if len(bins) > 4 else 0, fontsize="small")
        ax.set_xlabel(name)
        ax.set_ylabel("success rate [%] (Wilson 95%)")
        ax.set_ylim(-5, 105)
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize="small")
        ax.set_title("feasible trials per bin (factors.md gives the counts)", fontsize="small")
        fig.tight_layout()
        safe = "".join(c if c.isalnum() or c in "._-" else "_" for c in name)
        fig.savefig(os.path.join(d, "factor_%s.png" % safe), dpi=110)
        plt.close(fig)


def failures(d, rows):
    """Where each failed trial ended (trials.csv end_x_m, end_y_m), by outcome."""
    failed = [r for r in rows if r["outcome"] != "goal" and r.get("end_x_m")]
    if not failed:
        return
    fig, ax = plt.subplots(figsize=(8, 4))
    outcomes = sorted({r["outcome"] for r in failed})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, o in enumerate(outcomes):
        for infeasible in (False, True):
            rs = [r for r in failed if r["outcome"] == o and (r.get("feasible") == "0") == infeasible]
            if not rs:
                continue
            c = colours[i % len(colours)]
            ax.scatter([float(r["end_x_m"]) for r in rs], [float(r["end_y_m"]) for r in rs], s=18,
                       marker="o", facecolors="none" if infeasible else c, edgecolors=c,
                       label="%s%s (%d)" % (o, " (infeasible)" if infeasible else "", len(rs)))
    ax.set_xlabel("x [m] (up the hill)")
    ax.set_ylabel("y [m]")
    ax.set_title("where the failed trials ended (hollow: judged infeasible)")
    ax.legend(loc="best", fontsize="small")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "failures.png"), dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "trial":
        d = sys.argv[2]
        draw_trial(os.path.join(d, "trace.csv"), "HIL trial", os.path.join(d, "trial.png"))
        return
    d = sys.argv[1]
    rows, order = load(d)
    success_vs_speed(d, feasible(rows), order)
    collisions(d, feasible(rows), order)
    trial_picture(d, feasible(rows), order)
    factor_figures(d, order)
    failures(d, rows)


if __name__ == "__main__":
    main()
