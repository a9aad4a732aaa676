"""The names of the retrievers and of the ILP's objectives, without importing the retrievers
(the command line builds its options from these; ``foon-opt --help`` imports no solver)."""
from __future__ import annotations

__all__ = ["METHODS", "OBJECTIVES"]

#: The methods of :data:`~foon_opt.retrieval.RETRIEVERS`, in its order.
METHODS = ("iddfs", "iddfs-full", "h1", "h2", "ilp")
#: What ``--method ilp`` can minimise (or maximise: reliability).
OBJECTIVES = ("units", "reliability", "inputs", "cost", "units-reliability", "reliability-units")
