"""Substitutes on course-2021-10: 45 kitchens with one item missing (an item the goal's fewest-units
tree takes from the kitchen, whose removal makes the goal unreachable), and how many of them the
substitutes file makes makeable again.

    python experiments/substitutes.py [--out DIR] [--substitutes FILE] [--cases 45]

Cases: for each reachable goal in file order, the kitchen items of its fewest-units tree in recipe
order whose removal alone makes the goal unreachable (forward reachability, a proof); taken round-robin
over the goals (the first such item of every goal, then the second, ...) until there are --cases.
Writes substitutes_cases.csv, substitutes.md, substitutes.png and substitutes.run.json into DIR.
"""
from __future__ import annotations

import argparse
import time
from collections import Counter

from _common import COURSE, add_out_argument, csv_text, dataset, start
from _common import table as markdown
from foon_opt import Context, Status
from foon_opt.analysis.substitutes import read_substitutes, retrieve_with_substitutes
from foon_opt.defaults import models_dir
from foon_opt.present.steps import result_recipe
from foon_opt.retrieval.unreachable import is_reachable

KINDS = (("oil", ("oil",)), ("dairy", ("milk", "cream", "butter", "yogurt", "cheese", "cheddar", "mozzarella",
                                       "gruyere")), )


def kind(rule) -> str:
    words = (rule.missing, rule.substitute)
    for name, keys in KINDS:
        if any(k in w for w in words for k in keys):
            return name
    containers = {"bowl", "mixing bowl", "salad bowl", "container", "jar", "bottle", "packet", "bag", "box", "cup",
                  "measuring cup", "shaker", "grinder", "pot", "saucepan", "pan", "cooking pan", "frying pan",
                  "skillet", "tin can", "can"}
    return "container" if rule.missing in containers else "produce and pantry"


def cases(ws, n: int) -> list[tuple]:
    ctx = ws.context()
    per_goal = []
    for g in ws.all_goals():
        gid = ws.foon.object_id[g]
        r = ws.retrieve(gid, method="ilp")
        if r.status is not Status.OPTIMAL:
            continue
        found = []
        for item in result_recipe(r, ctx).kitchen_items:
            c2 = Context(ctx.foon, ctx.kitchen - {item}, ctx.profile, ctx.semantics, ctx.utensils)
            if not is_reachable(c2, gid):
                found.append((g, gid, item, c2, r.n_units))
        per_goal.append(found)
    out, k = [], 0
    while len(out) < n and any(k < len(f) for f in per_goal):
        out += [f[k] for f in per_goal if k < len(f)][: n - len(out)]
        k += 1
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_out_argument(ap)
    ap.add_argument("--substitutes", default=str(models_dir() / "substitutes-course.txt"))
    ap.add_argument("--cases", type=int, default=45)
    args = ap.parse_args(argv)
    run = start("substitutes", args, argv)
    ws = run.data(dataset(COURSE))
    rules = read_substitutes(args.substitutes)
    rows = []
    for g, gid, item, c2, fewest in cases(ws, args.cases):
        t0 = time.perf_counter()
        r = retrieve_with_substitutes(c2, gid, rules)
        rows.append({"goal": g.label, "removed": item.describe(), "status": r.status.value, "makeable": r.status.has_tree,
                     "valid": r.valid if r.status.has_tree else None, "units": r.n_units if r.status.has_tree else None,
                     "units_with_item": fewest, "penalty": r.penalty if r.status.has_tree else None,
                     "substitutions": "; ".join(f"{s.have.describe()} for {s.missing.describe()}" for s in r.used),
                     "kinds": "; ".join(sorted({kind(s.rule) for s in r.used})), "considered": r.considered,
                     "seconds": round(time.perf_counter() - t0, 2)})
    run.write("substitutes_cases.csv", csv_text(rows))
    made = [r for r in rows if r["makeable"]]
    by_kind = Counter(k for r in made for k in r["kinds"].split("; ") if k)
    headline = {"cases": len(rows), "makeable": len(made), "goals": len({r["goal"] for r in rows}),
                "all_proved": all(r["status"] in ("optimal", "unreachable") for r in rows),
                "by_kind": dict(by_kind), "rules": len(rules),
                "extra_units_mean": round(sum(r["units"] - r["units_with_item"] for r in made) / len(made), 2)
                if made else None}
    text = ["# Substitutes on course-2021-10: kitchens with one item missing", "",
            f"{len(rows)} cases over {headline['goals']} goals; the substitutes file `{args.substitutes}` "
            f"({len(rules)} rules) makes {len(made)} of them makeable again (every answer proved: "
            f"{headline['all_proved']}). Substitutions used, by kind: "
            + ", ".join(f"{k} {v}" for k, v in by_kind.items()) + ".", "",
            markdown(rows, ["goal", "removed", "status", "units", "units_with_item", "penalty", "substitutions"])]
    run.write("substitutes.md", "\n".join(text))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6), gridspec_kw={"width_ratios": [1, 1.6]})
    ax = axes[0]
    first = Counter(r["kinds"].split("; ")[0] for r in made)
    names = [k for k, _ in KINDS] + ["container", "produce and pantry"]
    values = [first.get(k, 0) for k in names] + [len(rows) - len(made)]
    labels = [f"{k.replace('produce and ', '')}\nswap" for k in names] + ["still out\nof reach"]
    ax.bar(labels, values, color=["#55a868"] * len(names) + ["#c44e52"])
    for i, v in enumerate(values):
        ax.text(i, v, str(v), ha="center", va="bottom")
    ax.tick_params(axis="x", labelsize=8)
    ax.set_ylabel("kitchens with one item missing")
    ax.set_title(f"{len(rows)} cases, each proved either way: {len(made)} makeable again")
    ax = axes[1]
    goals = list(dict.fromkeys(r["goal"] for r in rows))
    ok = [sum(r["makeable"] for r in rows if r["goal"] == g) for g in goals]
    no = [sum(not r["makeable"] for r in rows if r["goal"] == g) for g in goals]
    ax.barh(goals, ok, color="#55a868", label="makeable with substitutes")
    ax.barh(goals, no, left=ok, color="#c44e52", alpha=0.6, label="still out of reach")
    ax.invert_yaxis()
    ax.tick_params(axis="y", labelsize=7)
    ax.set_xlabel("cases (items removed)")
    ax.xaxis.get_major_locator().set_params(integer=True)
    ax.set_title("by goal")
    ax.legend(fontsize=7, loc="lower right")
    return run.finish_figure(fig, "substitutes", **headline)


if __name__ == "__main__":
    raise SystemExit(main())
