"""foon_opt: task-tree retrieval from FOON knowledge graphs, heuristic and provably optimal.

Entry points
------------
load(data)                  a data folder (or its parts) -> a :class:`Workspace`
Workspace.retrieve(goal, method="ilp")   a validated task tree (:class:`Result`)
Workspace.validate(tree, goal)           can a tree (a file, units or a result) run?
Workspace.compare(goals)                 every method against the proven optimum (rows)
Workspace.picture(result)                a Graphviz drawing, shown inline in Jupyter
Workspace.graph(result)                  the networkx graph of the FOON or of a tree
RETRIEVERS                  the registry of methods: iddfs, iddfs-full, h1, h2, ilp
read_foon, read_kitchen, read_goals, read_profile, read_utensils   the readers
validate(units, kitchen, goal)           the validator on objects
Context, retrieve(ctx, goal_id, method)  the lower-level query API
foon_graph(foon)            a FOON as a networkx DiGraph

>>> import foon_opt
>>> ws = foon_opt.load("models")
>>> print(ws.retrieve("tea cup", method="h2").status)
feasible
"""
import sys
from types import ModuleType

from .planning.lazy import lazy_names

#: Where each public name lives; imported on first use, so that ``import foon_opt.cli`` (and
#: ``foon-opt --help``) costs no import of numpy, networkx or a solver.
_LAZY = {"foon_graph": "export.graph", "Foon": "foon", "resolve_goal": "goals", "read_foon": "io.foonfile",
         "read_goals": "io.kitchen", "read_kitchen": "io.kitchen", "read_profile": "io.profile",
         "read_utensils": "io.profile", "FunctionalUnit": "model", "ObjectNode": "model", "Limits": "planning.limits",
         "Profile": "profile", "RETRIEVERS": "retrieval", "retrieve": "retrieval", "Context": "retrieval.context",
         "Result": "retrieval.result", "Status": "retrieval.result", "Rules": "semantics", "Semantics": "semantics",
         "validate": "validate", "Workspace": "workspace", "load": "workspace"}


class _Package(ModuleType):
    """This package: importing the submodule :mod:`foon_opt.validate` does not hide the function
    :func:`~foon_opt.validate.validate` of the same name (an eager ``from .validate import
    validate`` used to rebind it; the name is now resolved on first use)."""

    def __setattr__(self, name: str, value) -> None:
        if isinstance(value, ModuleType) and _LAZY.get(name) == name:
            return
        super().__setattr__(name, value)


__all__ = ["Context", "Foon", "FunctionalUnit", "Limits", "ObjectNode", "Profile", "RETRIEVERS", "Result", "Rules",
           "Semantics", "Status", "Workspace", "foon_graph", "load", "read_foon", "read_goals", "read_kitchen",
           "read_profile", "read_utensils", "resolve_goal", "retrieve", "validate"]
__getattr__, __dir__ = lazy_names(__name__, _LAZY, __all__)
sys.modules[__name__].__class__ = _Package
__version__ = "0.2.0"
