"""The retrievers: the CLI, compare and the tests all pick methods from :data:`RETRIEVERS`.

The registry and the query API are imported on first use (:mod:`.registry`), so that the
method names (:data:`~.names.METHODS`, :data:`~.names.OBJECTIVES`) cost no import of numpy
or of a solver.

>>> from foon_opt.retrieval import METHODS, RETRIEVERS
>>> tuple(RETRIEVERS) == METHODS
True
"""
from __future__ import annotations

from importlib import import_module

from .names import METHODS, OBJECTIVES

__all__ = ["Context", "METHODS", "OBJECTIVES", "RETRIEVERS", "Result", "Retriever", "Status", "retrieve"]
_LAZY = {"Context": "registry", "RETRIEVERS": "registry", "Result": "registry", "Retriever": "registry",
         "Status": "registry", "retrieve": "registry"}


def __getattr__(name: str):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(import_module(f".{module}", __name__), name)
    globals()[name] = value              # the next access is a plain attribute
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
