"""A three-unit FOON for doctests: kitchen {raw egg, bowl}, goal = scrambled egg."""
from __future__ import annotations


def tiny_context():
    from ..foon import Foon
    from ..model import FunctionalUnit as U
    from ..model import ObjectNode as O
    from .context import Context

    egg, bowl = O.make("egg", ["raw"]), O.make("bowl", ["empty"])
    cracked = O.make("bowl", ingredients=["egg"])
    scrambled = O.make("egg", ["scrambled"], container="bowl")
    foon = Foon.from_units([U((egg, bowl), "crack", (cracked,)), U((cracked,), "whisk", (scrambled,)),
                            U((scrambled,), "whisk", (scrambled,))])
    return Context(foon, frozenset({egg, bowl})), foon.object_id[scrambled]
