"""The retrievers: the CLI, compare and the tests all pick methods from :data:`RETRIEVERS`.

The registry and the query API are imported on first use (:mod:`.registry`), so that the
method names (:data:`~.names.METHODS`, :data:`~.names.OBJECTIVES`) cost no import of numpy
or of a solver.

>>> from foon_opt.retrieval import METHODS, RETRIEVERS
>>> tuple(RETRIEVERS) == METHODS
True
"""
from __future__ import annotations

from ..planning.lazy import lazy_names
from .names import METHODS, OBJECTIVES

__all__ = ["Context", "METHODS", "OBJECTIVES", "RETRIEVERS", "Result", "Retriever", "Status", "retrieve"]
_LAZY = {"Context": "registry", "RETRIEVERS": "registry", "Result": "registry", "Retriever": "registry",
         "Status": "registry", "retrieve": "registry"}

__getattr__, __dir__ = lazy_names(__name__, _LAZY, __all__)
