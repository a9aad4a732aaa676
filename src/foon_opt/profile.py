"""Robot success rates: a domain value that readers fill and planners read."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from .model import FunctionalUnit


@dataclass
class Profile:
    """Success rates per motion, with overrides per (motion, object label).

    The paper notes that rates depend on the objects as well as the motion; an override
    applies when the unit has an input with that label (the lowest matching one wins,
    so a profile never makes a unit look safer than its riskiest object).

    Parameters
    ----------
    rates : dict of str to float
        Success rate in (0, 1] by motion name.
    overrides : dict of (str, str) to float
        Success rate by (motion, input label).
    default : float or None
        The rate of a motion not in ``rates``; None: the lowest rate given (1 when none is).
    source : str
        Where the rates came from, for reprs and messages.

    >>> from foon_opt.model import FunctionalUnit as U, ObjectNode as O
    >>> p = Profile({"slice": 0.9, "pour": 0.8}, {("slice", "onion"): 0.5}, source="motion.txt")
    >>> slice_onion = U((O.make("onion"),), "slice", (O.make("onion", ["sliced"]),))
    >>> p.rate(slice_onion), p.rate(U((O.make("bread"),), "slice", ())), p.rate(U((O.make("tea"),), "stir", ()))
    (0.5, 0.9, 0.8)
    >>> p
    <Profile motion.txt: 2 motions, 1 overrides>
    """

    rates: dict[str, float]
    overrides: dict[tuple[str, str], float] = field(default_factory=dict)
    default: float | None = None
    source: str = "<memory>"

    def rate(self, unit: FunctionalUnit) -> float:
        motion = unit.motion_name
        over = [self.overrides[(motion, o.label)] for o in unit.inputs if (motion, o.label) in self.overrides]
        if over:
            return min(over)
        if motion in self.rates:
            return self.rates[motion]
        return self.fallback

    @property
    def fallback(self) -> float:
        """The rate of a motion not in ``rates``: ``default``, else the lowest rate given
        (a profile never makes an unlisted motion look safer than a listed one), else 1."""
        if self.default is not None:
            return self.default
        return min(self.rates.values()) if self.rates else 1.0

    def missing(self, motions) -> list[str]:
        """The ``motions`` without a rate of their own (they get :attr:`fallback`), sorted."""
        return sorted(m for m in set(motions) if m not in self.rates)

    def cost(self, unit: FunctionalUnit) -> float:
        """-log(rate): reliabilities multiply, costs add."""
        return -math.log(self.rate(unit))

    @property
    def uniform(self) -> bool:
        """Every unit has the same rate (no rates were given): reliabilities say nothing."""
        return not self.rates and not self.overrides

    @property
    def all_one(self) -> bool:
        """Every rate is 1 (no profile, or a default of 1 alone): a picture draws no rates.

        >>> Profile({}, {}, 0.7).all_one, uniform_profile().all_one
        (False, True)
        """
        return self.uniform and self.fallback == 1.0

    def __repr__(self) -> str:
        return (f"<Profile {self.source}: {len(self.rates)} motions, {len(self.overrides)} overrides"
                + (f", default {self.default:g}" if self.default is not None else "") + ">")


def uniform_profile(rate: float = 1.0) -> Profile:
    """A profile that gives every unit the same success rate (what a FOON without one gets).

    >>> p = uniform_profile()
    >>> p, p.uniform
    (<Profile <uniform>: 0 motions, 0 overrides, default 1>, True)
    """
    return Profile({}, {}, rate, "<uniform>")
