#!/usr/bin/env python3
"""How tightly `voxscene synth` furnishes its rooms, from the ground-truth anchors.

    python3 scripts/synth_tightness.py OUT_DIR [OUT_DIR ...]

OUT_DIR is a `synth` output folder (its anchors/gt.json is read; boxes are the ATISS
boxes: half extents, yaw in quarter turns). One JSON object per folder on stdout:

  floor_area_median          m^2
  nightstand_by_bed_2cm      share of nightstands whose box is within 2 cm of a bed's
  nightstand_bed_gap_median  m, each nightstand's box gap to the nearest bed
  wall_gap_median            m, box footprint -> nearest wall, wall-standing classes
  wall_within_2cm            share of those within 2 cm of a wall
  nn_gap_median              m, each floor object's 3D box gap to its nearest neighbour
  cases_side_by_side_2cm     share of cases (wardrobes, cabinets, shelves) within 2 cm
                             of another case
  chairs_under_table         share of chairs whose footprint overlaps a table's or
                             desk's footprint (the seat's front under the top)
"""
import json
import math
import statistics
import sys

BEDS = {"double_bed", "single_bed", "kids_bed"}
CASES = {"wardrobe", "cabinet", "bookshelf", "shelf", "children_cabinet", "wine_cabinet"}
WALL = BEDS | CASES | {"desk", "tv_stand", "multi_seat_sofa", "loveseat_sofa", "dressing_table", "console_table"}
CHAIRS = {"chair", "dining_chair", "dressing_chair"}
TABLES = {"dining_table", "desk", "table", "dressing_table"}


def aabb(o):
    """World AABB of a box turned by a quarter (or near-quarter) yaw: (lo, hi) 3-tuples."""
    c, s = abs(math.cos(o["angle"])), abs(math.sin(o["angle"]))
    hx = o["size"][0] * c + o["size"][2] * s
    hz = o["size"][0] * s + o["size"][2] * c
    p, hy = o["position"], o["size"][1]
    return (p[0] - hx, p[1] - hy, p[2] - hz), (p[0] + hx, p[1] + hy, p[2] + hz)


def box_gap(a, b, axes=(0, 1, 2)):
    """Euclidean distance between two AABBs over `axes` (0 when they overlap)."""
    d2 = 0.0
    for i in axes:
        d = max(a[0][i] - b[1][i], b[0][i] - a[1][i], 0.0)
        d2 += d * d
    return math.sqrt(d2)


def overlap_xz(a, b):
    return all(min(a[1][i], b[1][i]) - max(a[0][i], b[0][i]) > 1e-4 for i in (0, 2))


def point_segment(p, a, b):
    dx, dz = b[0] - a[0], b[1] - a[1]
    t = max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dz) / (dx * dx + dz * dz)))
    return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dz)


def wall_gap(box, floor):
    lo, hi = box
    corners = [(lo[0], lo[2]), (hi[0], lo[2]), (hi[0], hi[2]), (lo[0], hi[2])]
    return min(point_segment(c, floor[i], floor[(i + 1) % len(floor)]) for c in corners for i in range(len(floor)))


def area(poly):
    return abs(sum(poly[i][0] * poly[(i + 1) % len(poly)][1] - poly[(i + 1) % len(poly)][0] * poly[i][1]
                   for i in range(len(poly)))) / 2


def median(xs):
    return round(statistics.median(xs), 4) if xs else None


def share(flags):
    return round(sum(flags) / len(flags), 4) if flags else None


def measure(folder):
    with open(f"{folder}/anchors/gt.json") as f:
        scenes = json.load(f)["scenes"]
    areas, ns_gap, wall, nn, cases, chairs = [], [], [], [], [], []
    for s in scenes:
        areas.append(area(s["floor"]))
        objs = [(o["category"], aabb(o)) for o in s["objects"]]
        floor_objs = [(c, b) for c, b in objs if "lamp" not in c]
        for i, (c, b) in enumerate(floor_objs):
            others = [ob for j, ob in enumerate(floor_objs) if j != i]
            if others:
                nn.append(min(box_gap(b, ob[1]) for ob in others))
            if c == "nightstand":
                beds = [ob[1] for ob in others if ob[0] in BEDS]
                if beds:
                    ns_gap.append(min(box_gap(b, bb) for bb in beds))
            if c in WALL:
                wall.append(wall_gap(b, s["floor"]))
            if c in CASES:
                cases.append(any(ob[0] in CASES and box_gap(b, ob[1]) <= 0.02 for ob in others))
            if c in CHAIRS:
                tables = [ob[1] for ob in others if ob[0] in TABLES]
                if tables:
                    chairs.append(any(overlap_xz(b, t) for t in tables))
    return {
        "folder": folder,
        "scenes": len(scenes),
        "objects_per_scene": round(sum(len(s["objects"]) for s in scenes) / max(1, len(scenes)), 3),
        "floor_area_median": median(areas),
        "nightstand_by_bed_2cm": share([g <= 0.02 for g in ns_gap]),
        "nightstand_bed_gap_median": median(ns_gap),
        "wall_gap_median": median(wall),
        "wall_within_2cm": share([g <= 0.02 for g in wall]),
        "nn_gap_median": median(nn),
        "cases_side_by_side_2cm": share(cases),
        "chairs_under_table": share(chairs),
    }


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    for folder in argv[1:]:
        print(json.dumps(measure(folder)))


if __name__ == "__main__":
    main(sys.argv)
