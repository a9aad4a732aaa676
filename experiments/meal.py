"""Meals: every pair of course-2021-10 goals as one tree, the saving against the two separate optima,
and the menu curve (the proved fewest units for the best M dishes, M = 1 .. all).

    python experiments/meal.py [--out DIR]

Writes meal_pairs.csv, meal.md, menu_curve.csv, meal.png and meal.run.json into DIR (default a new
folder under experiments/runs/).
"""
from __future__ import annotations

import argparse
import itertools
import time

from _common import COURSE, add_out_argument, csv_text, dataset, start
from _common import table as markdown
from foon_opt import Status
from foon_opt.analysis.menu import menu
from foon_opt.retrieval.meal import retrieve_meal


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_out_argument(ap)
    ap.add_argument("--heuristic", default="h2", help="the heuristic whose goal-by-goal union is compared (h2)")
    args = ap.parse_args(argv)
    run = start("meal", args, argv)
    ws = run.data(dataset(COURSE))
    ctx = ws.context()
    goals = [ws.foon.object_id[g] for g in ws.all_goals()]
    alone = {g: ws.retrieve(g, method="ilp") for g in goals}
    ok = [g for g in goals if alone[g].status is Status.OPTIMAL]
    rows = []
    for a, b in itertools.combinations(ok, 2):
        t0 = time.perf_counter()
        m = retrieve_meal(ctx, [a, b])
        seconds = time.perf_counter() - t0
        h = retrieve_meal(ctx, [a, b], args.heuristic)
        rows.append({"goal_a": ws.foon.objects[a].label, "goal_b": ws.foon.objects[b].label,
                     "status": m.status.value, "alone_a": alone[a].n_units, "alone_b": alone[b].n_units,
                     "separate": alone[a].n_units + alone[b].n_units, "meal": m.n_units, "saving": m.saving,
                     "saving_proved": m.saving_proved, "shared_units": len(m.shared),
                     f"{args.heuristic}_union": h.n_units if h.status.has_tree else None,
                     f"{args.heuristic}_valid": h.valid, "seconds": round(seconds, 3)})
    run.write("meal_pairs.csv", csv_text(rows))
    curve = []
    for mm in range(1, len(ok) + 1):
        t0 = time.perf_counter()
        r = menu(ctx, goals, dishes=mm)
        curve.append({"dishes": mm, "status": r.status.value, "units": r.tree.n_units if r.tree else None,
                      "alone_sum": sum(d.alone.n_units for d in r.chosen) if r.tree else None,
                      "chosen": "; ".join(d.goal.label for d in r.chosen), "seconds": round(time.perf_counter() - t0, 2)})
    run.write("menu_curve.csv", csv_text(curve))

    savings = [r["saving"] for r in rows]
    hist = {s: savings.count(s) for s in sorted(set(savings))}
    hu = f"{args.heuristic}_union"
    h_gap = [r[hu] - r["meal"] for r in rows if r[hu] is not None and r[f"{args.heuristic}_valid"]]
    headline = {"pairs": len(rows), "all_proved": all(r["status"] == "optimal" for r in rows),
                "pairs_with_saving": sum(s > 0 for s in savings), "largest_saving": max(savings),
                "largest_pair": next(f"{r['goal_a']} + {r['goal_b']}" for r in rows if r["saving"] == max(savings)),
                "saving_histogram": {f"{k:g}": v for k, v in hist.items()},
                "median_seconds": sorted(r["seconds"] for r in rows)[len(rows) // 2],
                f"{args.heuristic}_mean_extra_units": round(sum(h_gap) / len(h_gap), 2) if h_gap else None,
                "menu_curve": [c["units"] for c in curve]}
    top = sorted(rows, key=lambda r: -r["saving"])[:10]
    text = ["# Meals: pairs of course-2021-10 goals in one tree", "",
            f"{len(rows)} pairs of the {len(ok)} reachable goals, fewest units, every meal proved optimal: "
            f"{headline['all_proved']}. Pairs with a saving: {headline['pairs_with_saving']}; savings "
            + ", ".join(f"{k:g}: {v} pairs" for k, v in hist.items()) + f"; median time {headline['median_seconds']} s.",
            f"{args.heuristic} goal by goal (valid unions): {headline[f'{args.heuristic}_mean_extra_units']} units "
            "above the meal's optimum on average.", "", "## The largest savings", "",
            markdown(top, ["goal_a", "goal_b", "alone_a", "alone_b", "meal", "saving", "shared_units", hu]),
            "## The menu curve: the best M dishes (fewest units of the joint tree, proved)", "",
            markdown(curve, ["dishes", "status", "units", "alone_sum", "seconds", "chosen"])]
    run.write("meal.md", "\n".join(text))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4))
    ax = axes[0]
    # a numeric axis with every whole saving ticked, so that a saving no pair has shows as a gap
    ax.bar(list(hist), list(hist.values()), width=0.8, color="#4c72b0")
    for k, v in hist.items():
        ax.text(k, v, str(v), ha="center", va="bottom", fontsize=8)
    ax.set_xticks(range(int(min(hist)), int(max(hist)) + 1))
    ax.set_xlabel("units saved by one tree for both (separate optima - meal optimum)")
    ax.set_ylabel("pairs of goals")
    ax.set_title(f"{len(rows)} pairs of course goals: the saving, proved")
    ax = axes[1]
    ax.scatter([r["separate"] for r in rows], [r["meal"] for r in rows], s=12, alpha=0.6, color="#4c72b0",
               label="meal optimum (ILP)")
    if h_gap:
        ax.scatter([r["separate"] for r in rows if r[hu] is not None], [r[hu] for r in rows if r[hu] is not None],
                   s=8, alpha=0.4, color="#dd8452", marker="x", label=f"{args.heuristic}, goal by goal")
    lim = max(r["separate"] for r in rows) + 3
    ax.plot([0, lim], [0, lim], color="#999999", lw=0.8, ls="--", label="no saving")
    for r in top[:3]:
        ax.annotate(f"{r['goal_a']} +\n{r['goal_b']} (-{r['saving']:g})", (r["separate"], r["meal"]), fontsize=7,
                    xytext=(6, -18), textcoords="offset points")
    ax.set_xlabel("sum of the two separate optima (units)")
    ax.set_ylabel("units of the tree for both")
    ax.set_title("one tree for two dishes")
    ax.legend(fontsize=7, loc="upper left")
    ax = axes[2]
    xs = [c["dishes"] for c in curve if c["units"] is not None]
    ax.plot(xs, [c["units"] for c in curve if c["units"] is not None], marker="o", ms=3, label="best M dishes together")
    ax.plot(xs, [c["alone_sum"] for c in curve if c["units"] is not None], marker=".", ms=3, ls=":",
            label="the same dishes, separate optima")
    ax.set_xlabel("dishes M")
    ax.set_ylabel("fewest units (proved)")
    ax.set_title("menu: the cheapest M dishes of 23")
    ax.legend(fontsize=7)
    return run.finish_figure(fig, "meal", **headline)


if __name__ == "__main__":
    raise SystemExit(main())
