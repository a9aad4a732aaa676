"""The registry of retrievers (:data:`RETRIEVERS`, re-exported by :mod:`foon_opt.retrieval`).

A retriever is ``(ctx: Context, goal: int, **options) -> Result``; registering one is one line
here, and its name one entry of :data:`~foon_opt.retrieval.names.METHODS`.
"""
from __future__ import annotations

import inspect
import time
from collections.abc import Callable

from ..errors import InputError
from ..planning.limits import Limits
from ..planning.status import Status
from .context import Context
from .greedy import heuristic1, heuristic2
from .iddfs import iddfs, iddfs_full
from .ilp import retrieve_ilp
from .names import OBJECTIVES
from .result import Result, finish
from .unreachable import why_no_tree

Retriever = Callable[..., Result]

__all__ = ["Context", "OBJECTIVES", "RETRIEVERS", "Result", "Retriever", "Status", "retrieve"]


def _search(name: str, fn, claim: str) -> Retriever:
    """Wrap a search that returns (unit ids | None, stats, dead objects) into a Retriever."""

    def run(ctx: Context, goal: int, **options) -> Result:
        ctx.prepare()
        t0 = time.perf_counter()
        ids, stats, dead = fn(ctx, goal, **options)
        seconds = time.perf_counter() - t0
        if ids is not None:
            return finish(ctx, name, goal, Status.FEASIBLE, ids, seconds, stats, message=claim)
        status, blockers, message = why_no_tree(ctx, goal, dead, name)
        return finish(ctx, name, goal, status, [], seconds, stats, blockers, message)

    run.__name__ = f"retrieve_{name.replace('-', '_')}"
    run.__doc__ = fn.__doc__
    run.options = keywords(fn)
    return run


def keywords(fn, keyword_only: bool = False) -> tuple[str, ...] | None:
    """The options ``fn`` takes by name, read from its signature: a retriever's or search's
    parameters after ``ctx`` and ``goal``, None when it takes any (``**options``); with
    ``keyword_only``, an API function's options, its parameters after ``*`` (the workspace passes
    those before it by position, and says itself what a ``**options`` passes on).

    >>> def menu(ctx, goals, dishes=None, *, objective="units", **options): ...
    >>> keywords(heuristic2), keywords(menu), keywords(menu, keyword_only=True)
    (('count',), None, ('objective',))
    """
    params = list(inspect.signature(fn).parameters.values())[2:]
    if keyword_only:
        return tuple(p.name for p in params if p.kind is p.KEYWORD_ONLY)
    if any(p.kind is p.VAR_KEYWORD for p in params):
        return None
    return tuple(p.name for p in params if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY))


RETRIEVERS: dict[str, Retriever] = {
    "iddfs": _search("iddfs", iddfs, "paper's Algorithm 1 (first producer, iterative deepening); no optimality claim"),
    "iddfs-full": _search("iddfs-full", iddfs_full, "iterative deepening over all producers: minimal depth, not minimal size"),
    "h1": _search("h1", heuristic1, "Heuristic 1 (highest success rate per object); no optimality claim"),
    "h2": _search("h2", heuristic2, "Heuristic 2 (fewest inputs per object); no optimality claim"),
    "ilp": retrieve_ilp,
}
#: The keyword options of each retriever, checked before a call (a typo would be a TypeError deep inside).
OPTIONS: dict[str, tuple[str, ...] | None] = {name: fn.options if hasattr(fn, "options") else keywords(fn)
                                              for name, fn in RETRIEVERS.items()}


def refuse_unknown(options, takes: tuple[str, ...] | None, what: str, hint: str = "") -> None:
    """An :class:`InputError` for the first of ``options`` that ``what`` does not take (``takes``
    None: it takes any), naming the options it does take: a typo is never silently ignored."""
    odd = None if takes is None else next((k for k in options if k not in takes), None)
    if odd is not None:
        which = f"its options: {', '.join(takes)}" if takes else "it takes no options"
        raise InputError(f"{what} takes no option {odd!r} ({which}{hint})")


def check_limits(options) -> None:
    """The ``limits``, ``time_limit`` and ``mip_gap`` of ``options`` as a caller may give them: an
    :class:`InputError` (not the integer core's ``ValueError``) for a bad one."""
    given = options.get("limits")
    if given is not None and not isinstance(given, Limits):
        raise InputError(f"limits: expected a foon_opt.planning.limits.Limits, got {type(given).__name__} "
                         f"{given!r:.60} (or give time_limit=SECONDS and mip_gap=GAP)")
    if options.get("time_limit") is not None or options.get("mip_gap") is not None:
        try:                               # the integer core says ValueError; a caller's mistake here
            Limits(options.get("time_limit"), options.get("mip_gap"))
        except ValueError as e:
            raise InputError(str(e)) from None


def method_options(method: str) -> tuple[str, ...] | None:
    """The options the retriever ``method`` takes (None: any), one registered after import too."""
    return OPTIONS[method] if method in OPTIONS else keywords(RETRIEVERS[method])


def check_method_options(method: str, options) -> None:
    """The options of a ``method`` query: each one the retriever takes, the limits sound."""
    takes = method_options(method)
    hint = "; objective, costs, time_limit and mip_gap are options of method 'ilp'" if method != "ilp" else ""
    refuse_unknown(options, takes, f"method {method!r}", hint)
    check_limits(options)


def check_method(method: str) -> None:
    """``method`` is a registered retriever, else an :class:`InputError` naming them."""
    if method not in RETRIEVERS:
        raise InputError(f"unknown method {method!r}; choose from {', '.join(RETRIEVERS)}")


def retrieve(ctx: Context, goal: int, method: str = "iddfs", **options) -> Result:
    """Run one registered retriever; the result is already checked by the validator."""
    check_method(method)
    fn = RETRIEVERS[method]
    if options:
        check_method_options(method, options)
    return fn(ctx, goal, **options)
