#!/usr/bin/env python3
"""Where the placed sizes come from, per class: each placed object's box (objects.json
`fit.box` and `settle.scale`, docs/formats.md §5) against its true box (the gt folder) and
its anchor. Columns, medians over the class: the anchor's x·z over the true x·z; the passes'
shrink (placed x·z over the anchor's x·z) and the share of objects shrunk by more than 3 %;
the placed height over the true height; the placed volume over the true one, and the same
without the shrinks. Reads the work folders of scripts/paper_tables.sh.
   python3 scripts/size_steps.py PROFILE WORK... (e.g. heavy out/tables)"""
import glob
import json
import statistics
import sys

if len(sys.argv) < 3:
    sys.exit(__doc__)
profile, works = sys.argv[1], sys.argv[2:]
rows = {}
for work in works:
    for room in ("bedroom", "livingroom", "diningroom", "shelf"):
        for path in glob.glob(f"{work}/{room}/ours_{profile}/*/objects.json"):
            truth = {o["index"]: o for o in json.load(open(path.replace(f"/ours_{profile}/", "/gt/")))["objects"]}
            for o in json.load(open(path))["objects"]:
                if o.get("status") != "placed" or "fit" not in o or o["index"] not in truth:
                    continue
                t, a, b = truth[o["index"]]["box"]["size"], o["anchor"]["size"], o["fit"]["box"]["size"]
                s = o.get("settle", {}).get("scale", [1, 1, 1])
                row = (a[0] * a[2] / (t[0] * t[2]), b[0] * b[2] * s[0] * s[2] / (a[0] * a[2]), b[1] * s[1] / t[1])
                for key in ("all", o["category"]):
                    rows.setdefault(key, []).append(row)
med = statistics.median
print(f"{'class':20s} {'n':>4s} {'anchor xz':>9s} {'shrink':>6s} {'>3%':>5s} {'height':>6s} {'volume':>6s} {'unshrunk':>8s}")
for cls, v in sorted(rows.items(), key=lambda kv: -len(kv[1])):
    if len(v) < 10:
        continue
    print(f"{cls:20s} {len(v):4d} {med([r[0] for r in v]):9.2f} {med([r[1] for r in v]):6.2f} "
          f"{sum(r[1] < 0.97 for r in v) / len(v):5.2f} {med([r[2] for r in v]):6.2f} "
          f"{med([r[0] * r[1] * r[2] for r in v]):6.2f} {med([r[0] * r[2] for r in v]):8.2f}")
