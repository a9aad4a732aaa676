"""The text the command line prints: reports of results, validations, FOONs and batches.

Nothing here reads or computes; each function turns values into lines for people.
"""
from __future__ import annotations

from collections.abc import Sequence

from ..retrieval.result import Result, result_text
from ..timing import shown
from ..wording import counted

__all__ = ["result_text", "validation_text", "info_text", "shopping_line", "alternatives_text", "batch_text"]


def validation_text(tree: str, units, goal, reports: dict, main) -> str:
    """``validate``'s report: the verdict under each semantics, then the execution order."""
    lines = [f"tree      {tree} ({counted(len(units), 'unit')})", f"goal      {goal.describe()}"]
    for s, r in reports.items():
        mark = "*" if r is main else " "
        verdict = "CAN RUN" if r.valid else "CANNOT RUN"
        extra = (" (file order works)" if r.file_order_ok else " (needs reordering)") if r.valid else f": {r.reason}"
        lines.append(f"{mark}{s.value:<8} {verdict}{extra}")
        lines += [f"          also: {p.message}" for p in r.problems[1:6]]
    if main.valid:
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
