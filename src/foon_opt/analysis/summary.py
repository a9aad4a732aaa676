"""What a FOON holds: the counts ``foon-opt info`` reports."""
from __future__ import annotations

import numpy as np

from ..foon import Foon
from ..planning.graphs import strong_components


def cycle_summary(foon: Foon) -> dict:
    """Strongly connected components of the object graph (object -> unit -> object).

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> cycle_summary(tiny_context()[0].foon)
    {'components': 0, 'largest': 0, 'objects_on_cycles': 0}
    """
    tails, heads = [], []
    for ins, outs in zip(foon.unit_inputs, foon.unit_outputs):
        for a in ins:
            for b in outs:
                if a != b:
                    tails.append(a)
                    heads.append(b)
    labels = strong_components(foon.n_objects, np.array(tails, dtype=np.int64), np.array(heads, dtype=np.int64))
    sizes = np.bincount(labels) if labels.size else np.zeros(0, dtype=np.int64)
    big = sizes[sizes > 1]
    return {"components": int(big.size), "largest": int(big.max()) if big.size else 0,
            "objects_on_cycles": int(big.sum())}


def foon_summary(foon: Foon) -> dict:
    """Files, dialects, identity rule, units, objects, motions, leaves, self-loops, cycles,
    goal marks and the size of the official default kitchen."""
    cyc = cycle_summary(foon)
    return {"files": len(foon.sources), "dialects": list(foon.dialects), "identity": foon.identity,
            "units": foon.n_units, "duplicates_dropped": foon.duplicates_dropped, "objects": foon.n_objects,
            "motions": len(foon.motions), "motion_labels": len(foon.motion_labels),
            "leaves": len(foon.leaves), "self_loop_units": len(foon.self_loops),
            "cycle_components": cyc["components"], "largest_cycle_component": cyc["largest"],
            "goal_marked_objects": len(foon.goals), "official_kitchen": len(foon.official_kitchen())}
