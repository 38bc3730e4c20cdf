#!/usr/bin/env python3
"""Does a second look with the wrist camera before the grasp help? The demo's table (box, can,
block, their faces printed as in `apprentice demo`); the scene camera is calibrated, the wrist
camera calibrated (intrinsics and hand-eye), the objects taught where the demo scene puts them;
then for each of N placements of the box (random position in the arm's table area at least
11 cm from the can, the block and the target, random heading; seeded) `apprentice place` moves
the box to the demo's target (-0.40, 0.10, 30 deg), once as the scene camera saw it and once
refined by the wrist camera (--wrist-refine), each on a simulator of its own that refuses ground
truth until the placement is over.

    scripts/wrist_refine_eval.py --apprentice build/bin/apprentice [--placements 10] [--seed 1]

Prints per placement and in sum (median, largest) the perceived pick pose's error against where
the box stood (position mm, heading deg) for the scene camera and for the wrist camera, and the
end placement error of both runs. Uses only `camera calibrate`, `teach objects` and `place`.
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

TARGET = (-0.40, 0.10, 30.0)


def obj(name, shape, size, pose, color, mass, texture=None, top=None):
    sx, sy, sz = size
    x, y, th = pose
    o = {"name": name, "shape": shape, "size_m": {"x": sx, "y": sy, "z": sz}, "mass_kg": mass,
         "pose": {"position_m": {"x": x, "y": y, "z": sz / 2}, "qw": math.cos(th / 2), "qz": math.sin(th / 2)},
         "color": color}
    if texture:
        o["texture"] = texture
    if top:
        o["texture_top"] = top
    return o


def demo_scene(box_pose):
    """host/robot/demo.cc demoScene() with the box at box_pose (x, y, theta_rad)."""
    return {"name": "demo", "table": {"size_m": {"x": 1.6, "y": 1.2, "z": 0.05}, "center_m": {"x": -0.2}},
            "objects": [obj("box", "SHAPE_BOX", (0.05, 0.07, 0.10), box_pose, "#c03020", 0.25, "opencv:graf3.png",
                            "opencv:graf1.png"),
                        obj("can", "SHAPE_CYLINDER", (0.06, 0.06, 0.12), (-0.35, -0.30, 0.0), "#2050c0", 0.30,
                            "opencv:messi5.jpg"),
                        obj("block", "SHAPE_BOX", (0.06, 0.06, 0.06), (-0.60, 0.05, 0.0), "#30a040", 0.20,
                            "opencv:baboon.jpg")]}


def run(cmd, may_fail=False):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0 and not (may_fail and r.stdout.strip()):
        sys.exit(" ".join(cmd) + ": " + r.stderr.strip())
    return r.stdout


def placements(n, seed):
    rng = random.Random(seed)
    others = [(-0.35, -0.30), (-0.60, 0.05), TARGET[:2]]
    out = []
    while len(out) < n:
        x, y = rng.uniform(-0.62, -0.34), rng.uniform(-0.28, 0.12)
        if all(math.hypot(x - a, y - b) >= 0.11 for a, b in others):
            out.append((x, y, rng.uniform(-math.pi / 2, math.pi / 2)))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--apprentice", default="build/bin/apprentice")
    p.add_argument("--placements", type=int, default=10)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--json", action="store_true", help="print the per-placement figures as JSON too")
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as d:
        cal, wrist, models, base = (os.path.join(d, f) for f in ("cal.json", "wrist.json", "models", "demo.json"))
        json.dump(demo_scene((-0.50, -0.20, 0.2)), open(base, "w"))
        run([a.apprentice, "camera", "calibrate", "--speedup", "0", "--out", cal])
        print(run([a.apprentice, "camera", "calibrate", "--camera", "wrist", "--speedup", "0", "--out", wrist]).strip())
        run([a.apprentice, "teach", "objects", "--speedup", "0", "--scene", base, "--calibration", cal, "--out", models])
        rows = []
        for k, pose in enumerate(placements(a.placements, a.seed)):
            path = os.path.join(d, f"placement{k}.json")
            json.dump(demo_scene(pose), open(path, "w"))
            place = [a.apprentice, "place", "--object", "box", "--x", str(TARGET[0]), "--y", str(TARGET[1]),
                     "--theta-deg", str(TARGET[2]), "--scene", path, "--speedup", "0", "--calibration", cal,
                     "--models", models, "--json"]
            plain = json.loads(run(place, may_fail=True))
            refined = json.loads(run(place + ["--wrist-refine", "--wrist-calibration", wrist], may_fail=True))
            row = {"x": pose[0], "y": pose[1], "theta_deg": math.degrees(pose[2]),
                   "scene_mm": refined["scene_perceived_error_m"] * 1000,
                   "scene_deg": refined["scene_perceived_heading_error_deg"],
                   "wrist_mm": (refined.get("wrist_perceived_error_m") or math.nan) * 1000,
                   "wrist_deg": refined.get("wrist_perceived_heading_error_deg", math.nan),
                   "wrist_used": refined["wrist_used"],
                   "plain_place_mm": plain["position_error_m"] * 1000, "plain_place_deg": plain["orientation_error_deg"],
                   "plain_success": plain["success"], "plain_picks": plain["attempts"],
                   "wrist_place_mm": refined["position_error_m"] * 1000,
                   "wrist_place_deg": refined["orientation_error_deg"], "wrist_success": refined["success"],
                   "wrist_picks": refined["attempts"], "plain_sim_s": plain["sim_time_s"],
                   "wrist_sim_s": refined["sim_time_s"]}
            rows.append(row)
            print(f"{k}: box at ({pose[0]:.3f}, {pose[1]:.3f}, {math.degrees(pose[2]):6.1f} deg)  seen: scene "
                  f"{row['scene_mm']:.2f} mm {row['scene_deg']:.2f} deg, wrist {row['wrist_mm']:.2f} mm "
                  f"{row['wrist_deg']:.2f} deg (used {row['wrist_used']})  placed: scene only {row['plain_place_mm']:.2f} "
                  f"mm {row['plain_place_deg']:.2f} deg ({row['plain_picks']} picks), wrist {row['wrist_place_mm']:.2f} "
                  f"mm {row['wrist_place_deg']:.2f} deg ({row['wrist_picks']} picks)", flush=True)

        def summary(key):
            v = [r[key] for r in rows if not math.isnan(r[key])]
            return f"median {statistics.median(v):.2f}, largest {max(v):.2f} (of {len(v)})" if v else "none"

        for key, what in (("scene_mm", "scene camera, position mm"), ("scene_deg", "scene camera, heading deg"),
                          ("wrist_mm", "wrist camera, position mm"), ("wrist_deg", "wrist camera, heading deg"),
                          ("plain_place_mm", "placed, scene camera only, mm"), ("plain_place_deg", "  deg"),
                          ("wrist_place_mm", "placed, wrist refined, mm"), ("wrist_place_deg", "  deg"),
                          ("plain_sim_s", "robot time, scene camera only, s"), ("wrist_sim_s", "robot time, wrist refined, s")):
            print(f"{what}: {summary(key)}")
        print(f"successes: scene camera only {sum(r['plain_success'] for r in rows)} of {len(rows)}, wrist refined "
              f"{sum(r['wrist_success'] for r in rows)} of {len(rows)}; wrist pose used in "
              f"{sum(r['wrist_used'] > 0 for r in rows)} of {len(rows)}")
        if a.json:
            print(json.dumps(rows))


if __name__ == "__main__":
    main()
