"""The guided demo on the embedded models/: two dishes, every retriever, one table, one picture each.

``foon-opt demo`` retrieves the sweetened tea and the whipped cream with every method of
:data:`~foon_opt.retrieval.RETRIEVERS` (and the ILP once more for the most reliable tree),
compares them (units, reliability, valid under strict and course, status) and draws the
best tree of each dish: the one that runs under both semantics with the highest
reliability, then the fewest units. Nothing here prints; the CLI does.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..wording import counted

# (what the dish is called, its label in models/goals.json)
DISHES = (("sweetened tea", "tea cup"), ("whipped cream", "whipped cream"))
BEST_RULE = "runs under both semantics, then most reliable, then fewest units, then proved optimal"


@dataclass
class Run:
    method: str
    result: object                    # retrieval Result

    @property
    def row(self) -> dict:
        r = self.result
        has = r.status.has_tree
        return {"method": self.method, "status": r.status.value, "units": r.n_units if has else None,
                "reliability": r.reliability if has else None,
                "valid_strict": bool(has and r.validity["strict"].valid),
                "valid_course": bool(has and r.validity["course"].valid), "ms": r.seconds * 1e3}


@dataclass
class Dish:
    name: str
    goal: object                      # ObjectNode
    runs: list[Run] = field(default_factory=list)
    best: Run | None = None
    picture: object = None            # picture.RenderOutcome
    recipe: object = None             # steps.Recipe


@dataclass
class DemoReport:
    foon_units: int
    kitchen_objects: int
    semantics: str
    dishes: list[Dish]
    out_dir: Path

    def to_dict(self) -> dict:
        return {"foon_units": self.foon_units, "kitchen_objects": self.kitchen_objects,
                "semantics": self.semantics, "best_rule": BEST_RULE, "out_dir": str(self.out_dir),
                "dishes": [{"dish": d.name, "goal": d.goal.to_dict(), "rows": [r.row for r in d.runs],
                            "best": d.best.method if d.best else None,
                            "picture": str(d.picture.path) if d.picture else None,
                            "picture_complete": bool(d.picture and d.picture.complete),
                            "picture_message": d.picture.message if d.picture else "",
                            "recipe": d.recipe.to_dict() if d.recipe else None} for d in self.dishes]}


def _best(runs: list[Run]) -> Run | None:
    ok = [r for r in runs if r.result.status.has_tree]
    if not ok:
        return None
    return min(ok, key=lambda r: (not r.row["valid_strict"] or not r.row["valid_course"],
                                  -round(r.result.reliability, 12), r.result.n_units,
                                  r.result.status.value != "optimal", runs.index(r)))


def run_demo(out_dir: str | Path, fmt: str = "svg", semantics: str = "course") -> DemoReport:
    """Run the demo; pictures go to ``out_dir`` (which must exist) as ``<dish>.<fmt>``."""
    from ..defaults import default_paths
    from ..goals import resolve_goal
    from ..io.foonfile import read_foon
    from ..io.kitchen import read_goals, read_kitchen
    from ..io.profile import read_profile, read_utensils
    from ..retrieval import RETRIEVERS, retrieve
    from ..retrieval.context import Context
    from .render import result_graph
    from .steps import result_recipe

    d = default_paths()
    foon = read_foon(d["foon"])
    ctx = Context(foon, frozenset(read_kitchen(d["kitchen"])), read_profile(d["profile"]), semantics,
                  read_utensils(d["utensils"]))
    goals = read_goals(d["goals"])
    out_dir = Path(out_dir)
    dishes = []
    for name, label in DISHES:
        goal = resolve_goal(foon, label, goals)
        gid = foon.object_id[goal]
        dish = Dish(name, goal)
        for method in RETRIEVERS:
            dish.runs.append(Run(method, retrieve(ctx, gid, method)))
        dish.runs.append(Run("ilp reliability", retrieve(ctx, gid, "ilp", objective="reliability")))
        dish.best = _best(dish.runs)
        if dish.best is not None:
            res = dish.best.result
            title = (f"{name}: best of {counted(len(dish.runs), 'run')} = {dish.best.method}, "
                     f"{counted(res.n_units, 'unit')}, reliability {res.reliability:.3f}")
            g = result_graph(res, ctx, title)
            dish.picture = g.write(out_dir / f"{name.replace(' ', '-')}.{fmt}")
            dish.recipe = result_recipe(res, ctx)
        dishes.append(dish)
    return DemoReport(foon.n_units, len(ctx.kitchen), ctx.semantics.value, dishes, out_dir)
