"""Public names a package imports on first use (PEP 562), for the packages' ``__init__`` files.

A package that re-exports the names of its modules would import them all, numpy and the solvers
with them, whenever any of its modules is imported (``foon-opt --help`` imports the CLI, which
imports a few light modules). :func:`lazy_names` gives the package a ``__getattr__`` that imports
a name's module the first time the name is asked for, and a ``__dir__`` that lists the names.
It lives in the integer core because every layer may import the core, and the core nothing else.

>>> getattr_, dir_ = lazy_names("foon_opt.planning", {"Limits": "limits"}, ["Limits"])
>>> getattr_("Limits").__name__, "Limits" in dir_()
('Limits', True)
"""
from __future__ import annotations

import sys
from collections.abc import Callable, Mapping, Sequence
from importlib import import_module

__all__ = ["lazy_names"]


def lazy_names(package: str, where: Mapping[str, str], names: Sequence[str]) -> tuple[Callable, Callable]:
    """``__getattr__`` and ``__dir__`` for ``package``: ``where[name]`` is the module (relative to
    the package) that defines ``name``; a name once imported is kept in the package's namespace,
    so that the next access is a plain attribute."""

    def __getattr__(name: str):
        module = where.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(import_module(f".{module}", package), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted({*vars(sys.modules[package]), *names})

    return __getattr__, __dir__
