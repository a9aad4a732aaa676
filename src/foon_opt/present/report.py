"""The text the command line prints: reports of results, validations, FOONs and batches.

Nothing here reads or computes; each function turns values into lines for people.
"""
from __future__ import annotations

from collections.abc import Sequence

from ..retrieval.result import Result, result_text
from ..timing import shown
from ..wording import bulleted, counted

__all__ = ["result_text", "validation_text", "info_text", "shopping_line", "blocker_lines", "alternatives_text",
           "batch_text"]


def validation_text(tree: str, units, goal, reports: dict, main) -> str:
    """``validate``'s report: the verdict under each semantics, then the execution order."""
    lines = [f"tree      {tree} ({counted(len(units), 'unit')})", f"goal      {goal.describe()}"]
    for s, r in reports.items():
        mark = "*" if r is main else " "
        verdict = "CAN RUN" if r.valid else "CANNOT RUN"
        extra = (" (file order works)" if r.file_order_ok else " (needs reordering)") if r.valid else f": {r.reason}"
        lines.append(f"{mark}{s.value:<8} {verdict}{extra}")
        lines += [f"          also: {p.message}" for p in r.problems[1:6]]
        if len(r.problems) > 6:
            lines.append(f"          ... and {len(r.problems) - 6} more (--json lists them all)")
        if not r.valid and r.goal_made:
            lines.append("          the goal is made all the same: the tree fails only by the units above")
    if main.valid and not units:
        lines.append("\nno unit to run: the goal is at hand")
    elif main.valid:
        lines.append("\nexecution order (" + main.semantics.value + "):")
        lines += [f"  {step:>3}. unit {i + 1}: {units[i].describe()}" for step, i in enumerate(main.order, 1)]
    lines += [f"note: {rem.message}" for rem in main.remarks]
    return "\n".join(lines)


def info_text(info: dict) -> str:
    """``info``'s table: one ``key  value`` line per count."""
    width = max(map(len, info))
    return "\n".join(f"{k.replace('_', ' '):<{width}}  {', '.join(v) if isinstance(v, list) else v}"
                     for k, v in info.items())


def shopping_line(shop) -> str:
    """One line after an unreachable retrieval: what to buy, or why buying cannot help."""
    if shop.status.has_tree and shop.purchases:
        items = "; ".join(o.describe() for o in shop.purchases)
        return f"to make it reachable, buy: {items} (then {counted(len(shop.units), 'unit')}; see foon-opt explain)"
    return f"buying cannot help: {shop.message}"


def _blocking(missing, loops, cycle, units) -> list[str]:
    """Indented lines: objects nothing supplies, units needing their own output, cycles."""
    lines = []
    if missing:
        lines.append("  objects no unit makes and the kitchen lacks:")
        lines += bulleted([o.describe() for o in missing], 20, "    ", "--json lists them all")
    if loops:
        lines.append("  units that need their own output: " + ", ".join(f"{u + 1} ({units[u].motion})"
                                                                       for u in loops[:10]))
    if cycle:
        lines.append(f"  {counted(len(cycle), 'object')} can only be made from "
                     f"{'each other' if len(cycle) > 1 else 'itself'} (cyclic support), e.g.:")
        lines += bulleted([o.describe() for o in cycle], 5, "    ")
    return lines


def blocker_lines(shop, foon) -> list[str]:
    """``explain``'s blockers for the question it answered (a
    :class:`~foon_opt.analysis.shopping.ShoppingResult` on ``foon``).

    When no purchase helps: what still blocks with every buyable object allowed (for
    ``--buyable unproduced`` that is less than from the kitchen alone), and what buying got
    round. When a purchase helps, what blocks from the kitchen alone, as the reason to buy."""
    plain = (shop.missing, shop.self_loop_units, shop.cycle_objects)
    still = shop.still_blocking
    if still is None:
        if not any(plain):
            return []
        head = ("from the kitchen alone (the purchases get round these):" if shop.purchases
                else "from the kitchen alone:")
        return [head] + _blocking(*plain, foon.units)
    objects = foon.objects.__getitem__
    missing, cycle = [objects(o) for o in still.blockers], [objects(o) for o in still.cycle_objects]
    buyable = shop.stats.get("buyable", "leaves")
    head = (f"still blocking when any of the {shop.n_buyable} buyable objects ({buyable}) may be bought:"
            if shop.n_buyable else f"blocking (nothing to buy: no object is buyable as {buyable}):")
    lines = [head] + _blocking(missing, still.self_loop_units, cycle, foon.units)
    # what blocks from the kitchen alone but no longer once buying is allowed
    got_round = [f"unit {u + 1} ({foon.units[u].motion}) needing its own output" for u in shop.self_loop_units
                 if u not in still.self_loop_units]
    n_missing = sum(o not in missing for o in shop.missing)
    n_cycle = sum(o not in cycle for o in shop.cycle_objects)
    got_round += [f"{counted(n, 'object')} {what}" for n, what in
                  ((n_missing, "no unit makes"), (n_cycle, "that can only be made from each other")) if n]
    if got_round:
        lines.append("buying gets round the rest of what blocks from the kitchen alone: " + "; ".join(got_round))
    return lines


def alternatives_text(title: str, results: Sequence[Result]) -> str:
    """A numbered list of trees (k best, Pareto points)."""
    return "\n".join([title] + [f"\n#{i} " + result_text(r) for i, r in enumerate(results, 1)])


def batch_text(rows: Sequence[dict]) -> str:
    """One line per goal of a batch retrieval: status, units, reliability, seconds, tree file."""
    times = shown()
    head = (f"{'goal':<40} {'status':<18} {'runs':<4} {'units':>5} {'reliability':>11}"
            + (f" {'seconds':>8}" if times else "") + "  tree")
    lines = [head]
    for r in rows:
        units = "-" if r["n_units"] is None else str(r["n_units"])
        rel = "-" if r["reliability"] is None else f"{r['reliability']:.4g}"
        runs = "-" if r["valid"] is None else ("yes" if r["valid"] else "NO")
        lines.append(f"{r['goal'][:40]:<40} {r['status']:<18} {runs:<4} {units:>5} {rel:>11}"
                     + (f" {r['seconds']:>8.3f}" if times else "") + f"  {r['tree'] or '-'}")
    return "\n".join(lines)
