#!/usr/bin/env python3
"""The demo's drawing scripts on a tiny HIL recording in the format ramp-sim hil
--frames writes (app/sim/hil_frames.hpp, trace.csv from experiment.cc): three
frames, a 12 x 10 map, a plan, rollouts (one infeasible), two rocks.
figures.py trial must write a PNG and animate.py a GIF (checked by their magic
bytes). Exit 77 (skipped) when Debian's matplotlib / Pillow are absent."""
import os
import subprocess
import sys
import tempfile

try:
    import matplotlib  # noqa: F401
    import numpy as np
    import PIL  # noqa: F401
except ImportError as e:
    print("skipped: %s (apt-get install python3-matplotlib python3-pil)" % e)
    sys.exit(77)

SIM = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "app", "sim")


def write_run(d):
    os.makedirs(os.path.join(d, "frames"))
    with open(os.path.join(d, "trace.csv"), "w") as f:
        f.write("t_s,x_m,y_m,speed_mps,known\n")
        for i in range(11):
            f.write("%.2f,%.3f,0.1,%.2f,1\n" % (0.1 * i, 0.3 * i, 3.0))
        f.write("# obstacles: kind,x_m,y_m,radius_m\n# rock,4.0,1.5,0.4\n# rock,6.0,-1.0,0.6\n")
        f.write("# outcome: collision\n")
    with open(os.path.join(d, "frames", "frames.csv"), "w") as f:
        f.write("frame,t_s,x_m,y_m,yaw_rad,map_file,origin_x_m,origin_y_m,resolution_m\n")
        f.write("0,0,0,0.1,0,,0,0,0\n")  # no map yet, as at the start of a trial
        for k in (1, 2):
            cells = np.full((10, 12), 255, dtype=np.uint8)
            cells[:, : 4 * k] = 0
            cells[7, 3 * k] = 100
            np.save(os.path.join(d, "frames", "map_%04d.npy" % k), cells)
            f.write("%d,%.1f,%.1f,0.1,0.05,map_%04d.npy,-1.0,-1.0,0.5\n" % (k, 0.5 * k, 1.5 * k, k))
    with open(os.path.join(d, "frames", "plans.csv"), "w") as f:
        f.write("frame,x_m,y_m\n")
        for k in (1, 2):
            for j in range(5):
                f.write("%d,%.2f,%.2f\n" % (k, 1.5 * k + j, 0.1 * j))
    with open(os.path.join(d, "frames", "rollouts.csv"), "w") as f:
        f.write("frame,rollout,x_m,y_m,cost\n")
        for k in (1, 2):
            for r, cost in ((0, 12.5), (7, -1.0)):
                for j in range(4):
                    y = 0.3 * (r - 3) * j / 3
                    f.write("%d,%d,%.2f,%.2f,%.1f\n" % (k, r, 1.5 * k + j, y, cost))


def check_magic(path, magic):
    with open(path, "rb") as f:
        head = f.read(len(magic))
    if head != magic:
        sys.exit("FAIL: %s starts with %r, not %r" % (path, head, magic))
    print("ok: %s (%d bytes)" % (path, os.path.getsize(path)))


def main():
    with tempfile.TemporaryDirectory() as d:
        write_run(d)
        subprocess.run([sys.executable, os.path.join(SIM, "figures.py"), "trial", d], check=True)
        subprocess.run([sys.executable, os.path.join(SIM, "animate.py"), d], check=True)
        check_magic(os.path.join(d, "trial.png"), b"\x89PNG\r\n\x1a\n")
        check_magic(os.path.join(d, "run.gif"), b"GIF89a")


if __name__ == "__main__":
    main()
