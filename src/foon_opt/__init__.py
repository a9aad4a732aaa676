"""foon_opt: task-tree retrieval from FOON knowledge graphs, heuristic and provably optimal."""
from .foon import Foon
from .goals import resolve_goal
from .io.foonfile import read_foon
from .io.kitchen import read_goals, read_kitchen
from .io.profile import read_profile, read_utensils
from .model import FunctionalUnit, ObjectNode
from .retrieval import RETRIEVERS, retrieve
from .retrieval.context import Context
from .retrieval.result import Result, Status
from .semantics import Semantics
from .validate import validate

__all__ = ["Context", "Foon", "FunctionalUnit", "ObjectNode", "RETRIEVERS", "Result", "Semantics", "Status",
           "read_foon", "read_goals", "read_kitchen", "read_profile", "read_utensils", "resolve_goal",
           "retrieve", "validate"]
__version__ = "0.1.0"
