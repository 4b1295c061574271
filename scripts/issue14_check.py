#!/usr/bin/env python3
"""The targets of issue 14, checked on the metrics that scripts/paper_tables.sh leaves
in WORK (default out/tables): one line a target, room type and profile, PASS or FAIL;
then the per-class volume target with each class pooled over the room types.
   python3 scripts/issue14_check.py [WORK]"""
import json, os, statistics, sys

work = sys.argv[1] if len(sys.argv) > 1 else "out/tables"
rooms = [r for r in ("bedroom", "livingroom", "diningroom", "shelf") if os.path.isdir(f"{work}/{r}")]


def load(room, name):
    f = f"{work}/{room}/{name}.metrics.json"
    return json.load(open(f))["summary"] if os.path.exists(f) else None


def gt_level(room):
    """The ground truth's own I_p / OR: the planner's boxes at exact anchors, size
    retrieval (synthetic: every model at its catalog size, so the true models)."""
    s = load(room, "base_exact")
    return (s["I_p"], s["OR"]) if s else (None, None)


fails = 0
def check(ok, what):
    global fails
    fails += 0 if ok else 1
    print(("PASS " if ok else "FAIL ") + what)


for room in rooms:
    gi, go = gt_level(room)
    for p in ("jitter", "heavy", "crowd"):
        base, ours, solver = load(room, f"base_{p}"), load(room, f"ours_{p}"), load(room, f"solver_{p}")
        if not base or not ours:
            continue
        tag = f"{room:10s} {p:6s}"
        if p == "jitter":
            if gi is None:
                print(f"SKIP {tag} I_p, OR: no base_exact run (the ground truth's own level)")
            else:
                lim_i, lim_o = min(gi + 0.5, base["I_p"]), min(go + 0.5, base["OR"])
                check(ours["I_p"] <= lim_i, f"{tag} I_p {ours['I_p']:.2f} <= min(gt {gi:.2f} + 0.5, planner {base['I_p']:.2f})")
                check(ours["OR"] <= lim_o, f"{tag} OR {ours['OR']:.2f} <= min(gt {go:.2f} + 0.5, planner {base['OR']:.2f})")
        else:
            check(ours["I_p"] <= 0.2 * base["I_p"], f"{tag} I_p {ours['I_p']:.2f} <= 20% of planner {base['I_p']:.2f}")
            check(ours["OR"] <= 0.2 * base["OR"], f"{tag} OR {ours['OR']:.2f} <= 20% of planner {base['OR']:.2f}")
        check(ours["R_o"] <= 0.5 * base["R_o"], f"{tag} R_o {ours['R_o']:.3f} <= 50% of planner {base['R_o']:.3f}")
        placed = (ours["gt_pairs"] - ours["gt_unplaced"]) / ours["gt_pairs"]
        check(placed >= 0.98, f"{tag} placed {placed:.3f} >= 0.98")
        ce, cb = ours["gt_centre_error_median"], base["gt_centre_error_median"]
        check(ce <= cb, f"{tag} centre error {ce:.3f} <= planner {cb:.3f}")
        if solver:
            cs = solver["gt_centre_error_median"]
            check(ce < cs, f"{tag} centre error {ce:.3f} < box solver {cs:.3f}")
            beats = ours["I_p"] < solver["I_p"] and ours["OR"] < solver["OR"] and ce < cs
            check(beats, f"{tag} beats the box solver on I_p ({ours['I_p']:.2f} vs {solver['I_p']:.2f}), "
                         f"OR ({ours['OR']:.2f} vs {solver['OR']:.2f}) and centre error at once")
        for cls, c in sorted(ours.get("gt_box_ratio", {}).items()):
            if c["n"] >= 10:
                v = c["volume"][1]
                check(0.9 <= v <= 1.1, f"{tag} {cls} ({c['n']}): median box/true volume {v:.2f} in [0.9, 1.1]")
print(f"{fails} failed")

# The volume target again, each class pooled over the room types: a check on real rooms
# of mixed types (30 rooms, one table of classes) pools them so, and a class with too
# few objects in any one room type here has enough pooled. Reported apart: the count
# above is per room type, as the targets were first checked.
pooled_fails = 0
for p in ("jitter", "heavy", "crowd"):
    by_class = {}
    for room in rooms:
        f = f"{work}/{room}/ours_{p}.metrics.json"
        if not os.path.exists(f):
            continue
        for scene in json.load(open(f))["scenes"]:
            for o in scene.get("gt_objects", []):
                r = o.get("size_ratio")
                if r:
                    by_class.setdefault(o["category"], []).append(r[0] * r[1] * r[2])
    for cls, v in sorted(by_class.items()):
        if len(v) < 10:
            continue
        n, med = len(v), statistics.median(v)
        ok = 0.9 <= med <= 1.1
        pooled_fails += 0 if ok else 1
        print(("PASS " if ok else "FAIL ") + f"pooled     {p:6s} {cls} ({n}): median box/true volume {med:.2f} in [0.9, 1.1]")
print(f"{pooled_fails} failed pooled over room types")
