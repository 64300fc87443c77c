#!/usr/bin/env python3
"""Compare two results.json files of the paper reproduction by their
statistics rather than bit for bit: for every group of runs (tracking:
trajectory x controller x optimizer; planning: world x planner), is the new
median of each metric inside the old run's interquartile range? Also prints
the REPORT.md verdict lines that differ. Used when a change is expected to
move last digits (which can send an optimizer down another path) but not
conclusions.

    python3 .ci/compare-medians.py OLD_DIR NEW_DIR
"""
import json, statistics, sys, os

def quartiles(xs):
    xs = sorted(x for x in xs if x is not None)
    if not xs:
        return None
    def q(p):
        h = (len(xs) - 1) * p
        lo = int(h)
        hi = min(lo + 1, len(xs) - 1)
        return xs[lo] + (h - lo) * (xs[hi] - xs[lo])
    return q(0.25), q(0.5), q(0.75)

def groups(results):
    out = {}
    for r in results["tracking"]:
        key = ("tracking", r["trajectory"], r["controller"], r["algorithm"])
        row = {"cost": r["cost"]}
        row.update({k: v for k, v in r["metrics"].items()})
        out.setdefault(key, []).append(row)
    for r in results["planning"]:
        key = ("planning", r["world"], r["planner"])
        row = {k: r[k] for k in ("first_planned_length", "final_planned_length", "traveled_length",
                                 "time_to_goal", "replans", "min_gap", "first_plan_heading_changes")}
        out.setdefault(key, []).append(row)
    return out

old_dir, new_dir = sys.argv[1:3]
old = groups(json.load(open(os.path.join(old_dir, "results.json"))))
new = groups(json.load(open(os.path.join(new_dir, "results.json"))))
checked = outside = 0
for key in sorted(old, key=str):
    if key not in new:
        print("missing in new:", key); outside += 1; continue
    for metric in old[key][0]:
        a = quartiles([r[metric] for r in old[key]])
        b = quartiles([r[metric] for r in new[key]])
        if a is None or b is None:
            continue
        checked += 1
        q1, m, q3 = a
        if not (q1 <= b[1] <= q3):
            outside += 1
            print(f"{'/'.join(map(str, key))} {metric}: new median {b[1]:.9g} outside old IQR [{q1:.9g}, {q3:.9g}] (old median {m:.9g})")
print(f"{checked} medians checked, {outside} outside the old interquartile range")

def verdicts(d):
    text = open(os.path.join(d, "REPORT.md")).read()
    sec = text.split("## Verdict", 1)[1].split("\n## ", 1)[0]
    return [l for l in sec.splitlines() if l.startswith("- ")]

va, vb = verdicts(old_dir), verdicts(new_dir)
def head(l):
    return l.split("** ")[0] if "**" in l else l.split(" — ")[0]
changed = 0
for a, b in zip(va, vb):
    ka = a.split("—")[1].split(".")[0] if "—" in a else ""
    kb = b.split("—")[1].split(".")[0] if "—" in b else ""
    if ka != kb:
        changed += 1
        print("verdict changed:\n  old:", a, "\n  new:", b)
print(f"{len(va)} verdict lines, {changed} with a different verdict")
