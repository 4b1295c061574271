#!/usr/bin/env python3
"""What the learned model adds: ours against the no-model row (each object its anchor's
box, then the same retrieval and placement) on the metrics scripts/paper_tables.sh leaves
in WORK (default out/tables). One row a room type and profile: I_p and OR x 10^3, the
share of objects placed, the median centre error and gt_iou of both, and the sign test of
ours against the no-model row with its two-sided p: for the centre error over the objects
placed in both runs (ours nearer / farther by more than 5 mm), for the IoU over every
object (better / worse by more than 0.01; an object a run left unplaced counts 0), for
the Chamfer distance of the placed CAD surface to the true one over the objects placed
in both (nearer / farther by more than 5 mm).
   python3 scripts/model_contribution.py [WORK]"""
import json, math, os, sys

work = sys.argv[1] if len(sys.argv) > 1 else "out/tables"
rooms = [r for r in ("bedroom", "livingroom", "diningroom", "shelf") if os.path.isdir(f"{work}/{r}")]
profiles = ("exact", "jitter", "heavy", "crowd")


def metrics(room, name):
    f = f"{work}/{room}/{name}.metrics.json"
    return json.load(open(f)) if os.path.exists(f) else None


def matched(m):
    return {(sc["scene_id"], o["index"]): o for sc in m["scenes"] for o in sc.get("gt_objects", [])}


def sign_test(wins, losses):
    """Two-sided p of `wins` against `losses` under a fair coin."""
    n, k = wins + losses, min(wins, losses)
    if n == 0:
        return 1.0
    return min(1.0, 2.0 * sum(math.comb(n, i) for i in range(k + 1)) / 2.0 ** n)


def paired(a, b, key, margin, lower_is_better, missing=None):
    """Sign test over the objects of both runs; `missing`: the value of an object a run
    left unplaced (None: such objects are left out)."""
    wins = losses = 0
    for k in set(a) | set(b):
        va = a[k].get(key) if k in a else missing
        vb = b[k].get(key) if k in b else missing
        if va is None or vb is None:
            continue
        d = va - vb
        if lower_is_better:
            d = -d
        wins += d > margin
        losses += d < -margin
    return wins, losses, sign_test(wins, losses)


def placed(s):
    if not s.get("gt_pairs"):
        return "-"
    return f"{(s['gt_pairs'] - s['gt_unplaced']) / s['gt_pairs']:.3f}"


def iou_all(s):
    """gt_iou over every matched object, an unplaced one counting 0 (gt_iou itself is over
    the placed ones only)."""
    if s.get("gt_iou") is None:
        return "-"
    n = s["gt_iou_pairs"] + s["gt_unplaced"]
    return f"{s['gt_iou'] * s['gt_iou_pairs'] / n:.3f}"


def fmt(s, key, digits=2):
    v = s.get(key)
    return "-" if v is None else f"{v:.{digits}f}"


print("| room | anchors | placed, no model / ours | I_p / OR, no model | I_p / OR, ours | centre err (m), no model / ours "
      "| nearer / farther (p) | gt_iou of the placed, no model / ours | gt_iou of all (unplaced 0) | better / worse (p) "
      "| chamfer (cm), no model / ours | nearer / farther (p) |")
print("|" + " --- |" * 12)
for room in rooms:
    for p in profiles:
        ours, none = metrics(room, f"ours_{p}"), metrics(room, f"nomodel_{p}")
        if ours is None or none is None:
            continue
        so, sn = ours["summary"], none["summary"]
        a, b = matched(ours), matched(none)
        cw, cl, cp = paired(a, b, "centre_error", 0.005, True)
        iw, il, ip = paired(a, b, "iou", 0.01, False, missing=0.0)
        hw, hl, hp = paired(a, b, "chamfer", 0.005, True)
        cd = "-" if so.get("gt_chamfer") is None or sn.get("gt_chamfer") is None else \
            f"{100 * sn['gt_chamfer']:.1f} / {100 * so['gt_chamfer']:.1f}"
        print(f"| {room} | {p} | {placed(sn)} / {placed(so)} | {fmt(sn, 'I_p')} / {fmt(sn, 'OR')} | {fmt(so, 'I_p')} / {fmt(so, 'OR')} | "
              f"{fmt(sn, 'gt_centre_error_median', 3)} / {fmt(so, 'gt_centre_error_median', 3)} | {cw} / {cl} ({cp:.2g}) | "
              f"{fmt(sn, 'gt_iou', 3)} / {fmt(so, 'gt_iou', 3)} | {iou_all(sn)} / {iou_all(so)} | {iw} / {il} ({ip:.2g}) | "
              f"{cd} | {hw} / {hl} ({hp:.2g}) |")
