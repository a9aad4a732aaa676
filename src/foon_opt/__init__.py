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
from .export.graph import foon_graph
from .foon import Foon
from .goals import resolve_goal
from .io.foonfile import read_foon
from .io.kitchen import read_goals, read_kitchen
from .io.profile import read_profile, read_utensils
from .model import FunctionalUnit, ObjectNode
from .planning.limits import Limits
from .profile import Profile
from .retrieval import RETRIEVERS, retrieve
from .retrieval.context import Context
from .retrieval.result import Result, Status
from .semantics import Rules, Semantics
from .validate import validate
from .workspace import Workspace, load

__all__ = ["Context", "Foon", "FunctionalUnit", "Limits", "ObjectNode", "Profile", "RETRIEVERS", "Result", "Rules",
           "Semantics", "Status", "Workspace", "foon_graph", "load", "read_foon", "read_goals", "read_kitchen",
           "read_profile", "read_utensils", "resolve_goal", "retrieve", "validate"]
__version__ = "0.2.0"
