#!/usr/bin/env python3
"""How well the scene camera finds the task scene's objects (box, block, tape) with a given
choice of printed top faces: the camera is calibrated, the three objects are taught standing
at configuration 1 of the imitation experiment, then each of N random placements (three
objects at random positions of the arm's table area, at least 11 cm apart, random headings)
is perceived and compared with where the scene put the objects.

    scripts/task_object_perception.py --apprentice build/bin/apprentice [--placements 20]
        [--seed 7] [--top box=graf1.png,block=graf3.png,tape=messi5.jpg] [--sides ...]

The defaults are the faces host/task_robot/scene_mapping.cc prints (printedTopOf). Prints,
per object, how often it was not found, how often it was found more than 5 mm or 3 degrees
off, and the error's median and largest value. Uses only `camera calibrate`, `teach objects`
and `perceive` of the command line (each on a simulator of its own).
"""
import argparse
import json
import math
import os
import random
import statistics
import subprocess
import sys
import tempfile

SIZES = {"box": (0.05, 0.07, 0.10), "block": (0.04, 0.06, 0.05), "tape": (0.06, 0.06, 0.05)}
COLOURS = {"box": "#c03020", "block": "#30a040", "tape": "#2050c0"}
CONFIG1 = {"box": (-0.56, -0.20, 0.0), "block": (-0.56, -0.05, 0.0), "tape": (-0.56, 0.10, 0.0)}
CLEAR_JOINTS = [math.pi, -1.571, 1.571, -1.571, -1.571, 0.0]  # the arm out of the camera's view


def faces(text):
    out = {}
    for item in filter(None, text.split(",")):
        name, _, image = item.partition("=")
        if name not in SIZES:
            sys.exit(f"unknown object '{name}' in '{text}' (box, block, tape)")
        out[name] = image
    return out


def scene(poses, top, sides):
    objects = []
    for name, (x, y, th) in poses.items():
        sx, sy, sz = SIZES[name]
        o = {"name": name, "shape": "SHAPE_BOX", "size_m": {"x": sx, "y": sy, "z": sz}, "mass_kg": 0.1,
             "pose": {"position_m": {"x": x, "y": y, "z": sz / 2},
                      "qw": math.cos(math.radians(th) / 2), "qz": math.sin(math.radians(th) / 2)},
             "color": COLOURS[name]}
        if top.get(name):
            o["texture_top"] = "opencv:" + top[name]
        if sides.get(name):
            o["texture"] = "opencv:" + sides[name]
        objects.append(o)
    return {"name": "task_objects", "table": {"size_m": {"x": 1.6, "y": 1.2, "z": 0.05}, "center_m": {"x": -0.2}},
            "objects": objects, "initial_joints_rad": CLEAR_JOINTS}


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: {r.stderr.strip()}")
    return r.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--apprentice", default="build/bin/apprentice")
    ap.add_argument("--placements", type=int, default=20)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--top", default="box=graf1.png,block=graf3.png,tape=messi5.jpg")
    ap.add_argument("--sides", default="", help="images on the four sides (default: plain colour)")
    a = ap.parse_args()
    if a.placements < 1:
        sys.exit("--placements must be at least 1")
    top, sides = faces(a.top), faces(a.sides)
    rng = random.Random(a.seed)
    with tempfile.TemporaryDirectory() as d:
        cal = os.path.join(d, "cal.json")
        run([a.apprentice, "camera", "calibrate", "--speedup", "0", "--out", cal])
        first = os.path.join(d, "config1.json")
        json.dump(scene(CONFIG1, top, sides), open(first, "w"))
        models = os.path.join(d, "models")
        run([a.apprentice, "teach", "objects", "--speedup", "0", "--calibration", cal, "--scene", first,
             "--out", models])
        errors = {n: [] for n in SIZES}
        missing = {n: 0 for n in SIZES}
        for k in range(a.placements):
            spots = []
            while len(spots) < 3:
                x, y = rng.uniform(-0.65, -0.30), rng.uniform(-0.30, 0.20)
                if all(math.hypot(x - u, y - v) > 0.11 for u, v in spots):
                    spots.append((x, y))
            rng.shuffle(spots)
            poses = {n: (p[0], p[1], rng.uniform(-180, 180)) for n, p in zip(SIZES, spots)}
            path = os.path.join(d, f"placement{k}.json")
            json.dump(scene(poses, top, sides), open(path, "w"))
            seen = json.loads(run([a.apprentice, "perceive", "--speedup", "0", "--calibration", cal, "--scene", path,
                                   "--models", models, "--json"]))["objects"]
            for name, (x, y, th) in poses.items():
                found = [o for o in seen if o["name"] == name]
                if not found:
                    missing[name] += 1
                    continue
                o = found[0]
                d_mm = math.hypot(o["x"] - x, o["y"] - y) * 1000
                e_deg = abs((o["theta_deg"] - th + 180) % 360 - 180)
                errors[name].append((d_mm, e_deg))
    print(f"{a.placements} placements, seed {a.seed}, top {a.top}, sides {a.sides or 'plain'}")
    for name in SIZES:
        v = errors[name]
        far = sum(1 for d_mm, e in v if d_mm > 5 or e > 3)
        if not v:
            print(f"{name}: never found")
            continue
        print(f"{name}: found {len(v)} of {a.placements}, {far} more than 5 mm or 3 deg off; "
              f"median {statistics.median(d for d, _ in v):.2f} mm, {statistics.median(e for _, e in v):.2f} deg; "
              f"largest {max(d for d, _ in v):.2f} mm, {max(e for _, e in v):.2f} deg")


if __name__ == "__main__":
    main()
