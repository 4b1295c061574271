#!/usr/bin/env python3
"""The placement targets (collisions, floor, fidelity against the planner and the box
solver), checked on the metrics that scripts/paper_tables.sh leaves
in WORK (default out/tables): one line a target, room type and profile, PASS or FAIL;
then the per-class volume target with each class pooled over the room types.
A failed fidelity target is followed by what tells a real shortfall from the noise of a
small split: for a centre error, the objects matched in both runs on which ours is nearer
or farther than the rival and the sign test's two-sided p; for a class's volume, the
median the planner's boxes give that class (the anchors' own size noise).
   python3 scripts/placement_targets.py [WORK]"""
import json, math, os, statistics, sys

work = sys.argv[1] if len(sys.argv) > 1 else "out/tables"
rooms = [r for r in ("bedroom", "livingroom", "diningroom", "shelf") if os.path.isdir(f"{work}/{r}")]


def load(room, name):
    f = f"{work}/{room}/{name}.metrics.json"
    return json.load(open(f))["summary"] if os.path.exists(f) else None


def objects(room, name):
    """Per matched object ((scene, index) -> its gt record) of a run, {} without one."""
    f = f"{work}/{room}/{name}.metrics.json"
    if not os.path.exists(f):
        return {}
    return {(sc["scene_id"], o["index"]): o for sc in json.load(open(f))["scenes"] for o in sc.get("gt_objects", [])}


def sign_test(nearer, farther):
    """Two-sided p of `nearer` against `farther` under a fair coin."""
    n, k = nearer + farther, min(nearer, farther)
    if n == 0:
        return 1.0
    return min(1.0, 2.0 * sum(math.comb(n, i) for i in range(k + 1)) / 2.0 ** n)


def paired_centre(room, ours, rival):
    a, b = objects(room, ours), objects(room, rival)
    d = [a[k]["centre_error"] - b[k]["centre_error"] for k in a
         if k in b and a[k].get("centre_error") is not None and b[k].get("centre_error") is not None]
    nearer, farther = sum(x < -0.005 for x in d), sum(x > 0.005 for x in d)
    return f"      paired: ours nearer on {nearer}, farther on {farther} of {len(d)} (by > 5 mm), sign test p = {sign_test(nearer, farther):.2f}"


def volumes_by_class(rooms_, name):
    """Per class, every object's box/true volume of run `name` in the room types `rooms_`."""
    by_class = {}
    for room in rooms_:
        for o in objects(room, name).values():
            r = o.get("size_ratio")
            if r:
                by_class.setdefault(o["category"], []).append(r[0] * r[1] * r[2])
    return by_class


def volume_against_planner(rooms_, p, cls):
    """The planner's median for the class, and each run's typical error (the median of
    max(r, 1/r)): a median off 1 with an error no larger than the planner's is its noise."""
    ours = volumes_by_class(rooms_, f"ours_{p}").get(cls)
    planner = volumes_by_class(rooms_, f"base_{p}").get(cls)
    if not ours or not planner:
        return "      no planner run"
    typical = lambda v: statistics.median(max(r, 1.0 / r) for r in v)
    return (f"      the planner's boxes: {statistics.median(planner):.2f}; typical error factor "
            f"ours {typical(ours):.2f}, planner {typical(planner):.2f}")


def gt_level(room):
    """The ground truth's own I_p / OR: the planner's boxes at exact anchors, size
    retrieval (synthetic: every model at its catalog size, so the true models)."""
    s = load(room, "base_exact")
    return (s["I_p"], s["OR"]) if s else (None, None)


fails = 0
def check(ok, what, why=None):
    """`why`: what explains a failure, printed under it (a function: only computed then)."""
    global fails
    fails += 0 if ok else 1
    print(("PASS " if ok else "FAIL ") + what)
    if not ok and why:
        print(why())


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
        check(ce <= cb, f"{tag} centre error {ce:.3f} <= planner {cb:.3f}",
              lambda: paired_centre(room, f"ours_{p}", f"base_{p}"))
        if solver:
            cs = solver["gt_centre_error_median"]
            check(ce < cs, f"{tag} centre error {ce:.3f} < box solver {cs:.3f}",
                  lambda: paired_centre(room, f"ours_{p}", f"solver_{p}"))
            beats = ours["I_p"] < solver["I_p"] and ours["OR"] < solver["OR"] and ce < cs
            check(beats, f"{tag} beats the box solver on I_p ({ours['I_p']:.2f} vs {solver['I_p']:.2f}), "
                         f"OR ({ours['OR']:.2f} vs {solver['OR']:.2f}) and centre error at once")
        for cls, c in sorted(ours.get("gt_box_ratio", {}).items()):
            if c["n"] >= 10:
                v = c["volume"][1]
                check(0.9 <= v <= 1.1, f"{tag} {cls} ({c['n']}): median box/true volume {v:.2f} in [0.9, 1.1]",
                      lambda: volume_against_planner([room], p, cls))
print(f"{fails} failed")

# The volume target again, each class pooled over the room types: a check on real rooms
# of mixed types (30 rooms, one table of classes) pools them so, and a class with too
# few objects in any one room type here has enough pooled. Reported apart: the count
# above is per room type, as the targets were first checked.
pooled_fails = 0
for p in ("jitter", "heavy", "crowd"):
    for cls, v in sorted(volumes_by_class(rooms, f"ours_{p}").items()):
        if len(v) < 10:
            continue
        n, med = len(v), statistics.median(v)
        ok = 0.9 <= med <= 1.1
        pooled_fails += 0 if ok else 1
        print(("PASS " if ok else "FAIL ") + f"pooled     {p:6s} {cls} ({n}): median box/true volume {med:.2f} in [0.9, 1.1]")
        if not ok:
            print(volume_against_planner(rooms, p, cls))
print(f"{pooled_fails} failed pooled over room types")
