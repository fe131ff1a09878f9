"""Walk a robot forward in MuJoCo and save an MP4 of it.

    python examples/walk_video.py [OUT.mp4] [--robot wolfgang] [--seconds 3]

Needs the ``video`` extra (``pip install 'qwalk[video]'``). Without OUT, the video goes to a
temporary folder; its path is printed either way.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import qwalk

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("out", nargs="?", help="the MP4 to write (default: a temporary folder)")
parser.add_argument("--robot", default="wolfgang", help="a built-in name or a URDF/MJCF path")
parser.add_argument("--seconds", type=float, default=3.0, help="simulated time [s]")
args = parser.parse_args()
out = Path(args.out or Path(tempfile.mkdtemp(prefix="qwalk-")) / f"{args.robot}.mp4")

# A robot carries its MuJoCo model and a hand-tuned parameter set, its default_params.
robot = qwalk.load_robot(args.robot)
# Walk forward at 0.2 m/s (vx, vy [m/s], wz [rad/s]), open loop, recording a frame every few ticks.
report = qwalk.run_walk(robot, robot.default_params, (0.2, 0.0, 0.0), args.seconds, video=out)

print(report.summary())
print(f"wrote {out} ({out.stat().st_size} bytes)")
