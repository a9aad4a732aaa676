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
        if self.default is not None:
            return self.default
        return min(self.rates.values()) if self.rates else 1.0

    def missing(self, motions) -> list[str]:
        return sorted(m for m in set(motions) if m not in self.rates)

    def cost(self, unit: FunctionalUnit) -> float:
        """-log(rate): reliabilities multiply, costs add."""
        return -math.log(self.rate(unit))

    @property
    def uniform(self) -> bool:
        """Every unit has the same rate (no rates were given): reliabilities say nothing."""
        return not self.rates and not self.overrides

    def __repr__(self) -> str:
        return (f"<Profile {self.source}: {len(self.rates)} motions, {len(self.overrides)} overrides"
                + (f", default {self.default:g}" if self.default is not None else "") + ">")


def uniform_profile(rate: float = 1.0) -> Profile:
    return Profile({}, {}, rate, "<uniform>")
