#!/usr/bin/env python3
"""Gives ground-truth result folders (`voxscene gt-result` without --anchors) their true
CAD models, so that `voxscene evaluate` measures the ground truth itself (its I_p and OR
are the collisions of the true meshes at their true poses).

    python3 scripts/gt_true_assets.py GT_DIR FUTURE_DIR

Every object with a gt_model_id gets asset {model_id, path: FUTURE_DIR/<id>/raw_model.obj}
and the matrix raw -> room frame: the box's yaw about +Y and its centre, the model's raw
bounding-box centre at the box centre (as synth places it: the box is the raw bounds).
objects.json is rewritten in place (through a temporary file).
"""
import json
import math
import os
import sys


def raw_centre(obj_path, cache={}):
    if obj_path not in cache:
        lo, hi = [math.inf] * 3, [-math.inf] * 3
        with open(obj_path) as f:
            for line in f:
                if line.startswith("v "):
                    v = [float(x) for x in line.split()[1:4]]
                    lo = [min(a, b) for a, b in zip(lo, v)]
                    hi = [max(a, b) for a, b in zip(hi, v)]
        cache[obj_path] = [(a + b) / 2 for a, b in zip(lo, hi)]
    return cache[obj_path]


def matrix(box, centre):
    # Rotation about +Y by the yaw: x' = c x + s z, z' = -s x + c z (docs/formats.md §1).
    c, s = math.cos(box["angle"]), math.sin(box["angle"])
    rot = [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    rc = [sum(rot[r][k] * centre[k] for k in range(3)) for r in range(3)]
    t = [box["position"][r] - rc[r] for r in range(3)]
    return [rot[0] + [t[0]], rot[1] + [t[1]], rot[2] + [t[2]], [0, 0, 0, 1]]


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    gt_dir, future = argv[1], os.path.abspath(argv[2])
    folders = sorted(d for d in os.listdir(gt_dir) if os.path.isfile(os.path.join(gt_dir, d, "objects.json")))
    n = 0
    for d in folders:
        path = os.path.join(gt_dir, d, "objects.json")
        with open(path) as f:
            scene = json.load(f)
        for o in scene["objects"]:
            mid = o.get("gt_model_id")
            if not mid or o.get("status") != "placed":
                continue
            obj = os.path.join(future, mid, "raw_model.obj")
            if not os.path.isfile(obj):
                sys.exit(f"{path}: objects[{o.get('index')}].gt_model_id: no {obj}")
            o["asset"] = {"model_id": mid, "path": obj}
            o["matrix"] = matrix(o["box"], raw_centre(obj))
            n += 1
        with open(path + ".tmp", "w") as f:
            json.dump(scene, f)
        os.replace(path + ".tmp", path)
    print(f"{n} objects of {len(folders)} result folders given their true models")


if __name__ == "__main__":
    main(sys.argv)
