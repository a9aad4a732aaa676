"""Robot and human on course-2021-10: the human-cost/reliability front of three goals, and, over every
goal, choosing the tree and who does each step together against the fewest-units tree first (the most
reliable of the fewest-units trees, then the best assignment within it).

    python experiments/human.py [--out DIR] [--human-costs FILE] [--goal LABEL ...]

Human costs: models/human-costs-course.txt (a human step costs 1, knife work and fiddly motions 2-3,
the human always succeeds). Writes human_fronts.csv, human_joint.csv, human.md, human.png and
human.run.json into DIR (default a new folder under experiments/runs/).
"""
from __future__ import annotations

import argparse
import time

from _common import COURSE, add_out_argument, csv_text, dataset, start
from _common import table as markdown
from foon_opt import Status
from foon_opt.analysis.assignment import HumanCosts, assign, assign_after, human_pareto
from foon_opt.defaults import models_dir

GOALS = ("macaroni", "vinaigrette", "rib")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_out_argument(ap)
    ap.add_argument("--human-costs", default=str(models_dir() / "human-costs-course.txt"))
    ap.add_argument("--goal", action="append", help=f"goals of the fronts (default: {', '.join(GOALS)})")
    ap.add_argument("--max-human", type=int, default=3, help="H = 0 .. this in the joint-against-after table")
    args = ap.parse_args(argv)
    run = start("human", args, argv)
    ws = run.data(dataset(COURSE))
    ctx = ws.context()
    human = HumanCosts.read(args.human_costs)
    fronts = []
    for label in args.goal or GOALS:
        gid = ws.goal_id(label)
        t0 = time.perf_counter()
        pts = human_pareto(ctx, gid, human)
        seconds = time.perf_counter() - t0
        for i, p in enumerate(pts, 1):
            fronts.append({"goal": label, "point": i, "status": p.status.value, "human_cost": p.human_cost,
                           "reliability": p.reliability, "units": p.n_units, "human_steps": p.human_steps,
                           "front_seconds": round(seconds, 2)})
    run.write("human_fronts.csv", csv_text(fronts))
    joint_rows = []
    for g in ws.all_goals():
        gid = ws.foon.object_id[g]
        fewest = ws.retrieve(gid, method="ilp", objective="units-reliability")   # the fairest two-step baseline
        if fewest.status is not Status.OPTIMAL:
            continue
        for h in range(args.max_human + 1):
            j = assign(ctx, gid, human, max_human=h)
            a = assign_after(ctx, gid, fewest, human, max_human=h)
            if not (j.status.has_tree and a.status.has_tree):
                continue     # no ratio to take (cannot happen with the fewest tree at hand: all robot fits)
            joint_rows.append({"goal": g.label, "max_human": h, "joint_status": j.status.value,
                               "joint_reliability": j.reliability, "joint_units": j.n_units,
                               "after_status": a.status.value, "after_reliability": a.reliability,
                               "after_units": a.n_units, "ratio": j.reliability / a.reliability})
    run.write("human_joint.csv", csv_text(joint_rows))
    better = [r for r in joint_rows if r["ratio"] > 1 + 1e-9]
    best = max(joint_rows, key=lambda r: (r["max_human"] > 0, r["ratio"]))
    headline = {"fronts": {lab: [(p["human_cost"], round(p["reliability"], 4)) for p in fronts if p["goal"] == lab]
                           for lab in args.goal or GOALS},
                "all_proved": all(p["status"] == "optimal" for p in fronts) and
                all(r["joint_status"] == "optimal" and r["after_status"] == "optimal" for r in joint_rows),
                "cases": len(joint_rows), "joint_better": len(better),
                "goals_joint_better": sorted({r["goal"] for r in better}),
                "example": best}
    text = ["# Robot and human on course-2021-10", "",
            f"Human costs: `{args.human_costs}`. Every point and every assignment is proved optimal: "
            f"{headline['all_proved']}.", "", "## Fronts: human cost against reliability", "",
            markdown(fronts, ["goal", "point", "human_cost", "reliability", "units", "human_steps", "status"]),
            "## Tree and assignment together against the fewest-units tree first", "",
            f"In {len(better)} of {len(joint_rows)} (goal, H) cases the joint choice is more reliable "
            f"({len({r['goal'] for r in better})} goals). The largest ratio with a human step: {best['goal']}, "
            f"H = {best['max_human']}: {best['joint_reliability']:.4g} ({best['joint_units']} units) against "
            f"{best['after_reliability']:.4g} ({best['after_units']} units).", "",
            markdown(better, ["goal", "max_human", "joint_reliability", "joint_units", "after_reliability",
                              "after_units", "ratio"])]
    run.write("human.md", "\n".join(text))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.4))
    ax = axes[0]
    for label in args.goal or GOALS:
        pts = [p for p in fronts if p["goal"] == label]
        ax.step([p["human_cost"] for p in pts], [p["reliability"] for p in pts], where="post", marker="o", ms=4,
                label=f"{label} ({len(pts)} points)")
    ax.set_yscale("log")
    ax.set_xlabel("human cost")
    ax.set_ylabel("reliability (product of the success rates)")
    ax.set_title("Pareto fronts, each point proved")
    ax.legend(fontsize=8)
    ax = axes[1]
    shown = [g for g in dict.fromkeys(r["goal"] for r in joint_rows) if any(r["ratio"] > 1 + 1e-9 for r in joint_rows
                                                                              if r["goal"] == g)]
    for h in range(args.max_human + 1):
        sub = {r["goal"]: r["ratio"] for r in joint_rows if r["max_human"] == h}
        ax.scatter([i + (h - args.max_human / 2) * 0.12 for i in range(len(shown))], [sub[g] for g in shown], s=22,
                   label=f"H = {h}")
    ax.axhline(1, color="#999999", lw=0.8, ls="--")
    ax.set_xlim(-0.7, len(shown) - 0.3)
    ax.set_xticks(range(len(shown)), shown, rotation=35, ha="right", fontsize=8)
    ax.set_ylabel("reliability: together / fewest units first")
    ax.set_title(f"most reliable with at most H human steps: {len(better)} of {len(joint_rows)} (goal, H) better;\n"
                 f"the {len(joint_rows) // (args.max_human + 1) - len(shown)} other goals: equal", fontsize=10)
    ax.legend(fontsize=8)
    return run.finish_figure(fig, "human", **headline)


if __name__ == "__main__":
    raise SystemExit(main())
