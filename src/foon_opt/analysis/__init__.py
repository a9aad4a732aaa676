"""Analyses built on the exact planner: what to buy, the k best trees, the units/reliability front.

:func:`shopping_list`
    the cheapest purchases (objects no unit makes) that make an unreachable goal reachable.
:func:`k_best`
    the k best distinct minimal task trees, each proved optimal among the trees not yet listed.
:func:`pareto`
    the Pareto front of fewest units against highest reliability (epsilon-constraint method).
"""
from __future__ import annotations

from .alternatives import k_best, pareto
from .shopping import ShoppingResult, buy_costs, buyable_objects, shopping_list

__all__ = ["ShoppingResult", "buy_costs", "buyable_objects", "k_best", "pareto", "shopping_list"]
