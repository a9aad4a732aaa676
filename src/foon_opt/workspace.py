"""Load a data set once, then retrieve, validate, compare and draw by goal label.

A data set is a FOON, a kitchen, goals, a robot profile and a utensil list. :func:`load`
finds them in a folder by their usual names (course-2021-10's layout; a folder of official
subgraphs, whose kitchen is the official default rule), takes any part given on its own
instead, and never mixes the embedded ``models/`` into a user's data: a missing profile
means every rate is 1, a missing kitchen is an error (or the official rule for official
data), and :attr:`Workspace.notes` says what was assumed.

>>> ws = load("models")
>>> r = ws.retrieve("tea cup", method="ilp")
>>> r.status.value, r.n_units
('optimal', 9)
"""
from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from .arguments import (checked_options, flag, goal_list, object_id, optional_word, sequence_of, tree_files_argument,
                        unit_ids, with_costs)
from .errors import InputError
from .foon import Foon
from .goal_patterns import GoalPattern, words
from .goals import goals_file_problem, resolve_goal
from .io.datafolder import DataFiles
from .io.kitchen import json_state_hint
from .model import FunctionalUnit, ObjectNode
from .profile import Profile, uniform_profile
from .retrieval import retrieve
from .retrieval.context import Context
from .retrieval.registry import check_limits, check_method, check_method_options, keywords, method_options
from .retrieval.result import Result
from .semantics import Semantics
from .validate import ValidationReport, validate

@dataclass(eq=False)
class Workspace:
    """A loaded data set: the FOON, the kitchen, goals, profile and utensils, ready to query.

    Methods take a goal as a label (narrowed by the goals file, ``states`` or ``container``),
    an :class:`~foon_opt.model.ObjectNode` or an object id.
    """

    foon: Foon
    kitchen: frozenset[ObjectNode]
    goals: list[ObjectNode] | None = None
    profile: Profile = field(default_factory=uniform_profile)
    utensils: frozenset[str] = frozenset()
    semantics: Semantics = Semantics.COURSE
    notes: list[str] = field(default_factory=list)
    files: DataFiles | None = None

    def __post_init__(self) -> None:
        self.semantics = Semantics.parse(self.semantics)
        self._context = Context(self.foon, self.kitchen, self.profile, self.semantics, self.utensils)

    def __repr__(self) -> str:
        where = f" from {self.files.origin}" if self.files is not None else ""
        return (f"<Workspace{where}: {self.foon.n_units} units, {len(self.kitchen)} kitchen objects, "
                f"{len(self.goals) if self.goals is not None else 0} goals, {self.semantics.value} semantics>")

    def context(self, semantics: Semantics | str | None = None) -> Context:
        """The retrieval context (under another semantics when asked)."""
        return self._context if semantics is None else self._context.under(semantics)

    # -- goals -----------------------------------------------------------------------------------
    def goal_id(self, goal: str | ObjectNode | int, states: Sequence[str] | None = None,
                container: str | None = None) -> int:
        """The object id of a goal given as a label, an object or an id."""
        if isinstance(goal, int) and not isinstance(goal, bool):     # True is not object 1
            return object_id(goal, self.foon.n_objects)
        if isinstance(goal, ObjectNode):
            gid = self.foon.object_id.get(goal.with_identity(self.foon.identity))
            if gid is None:
                raise InputError(f"{goal.describe()} is not an object of this FOON")
            return gid
        if not isinstance(goal, str):
            raise InputError(f"a goal is a label (str), an object (ObjectNode) or an object id (int), got "
                             f"{type(goal).__name__} {goal!r:.60}")
        return self.foon.object_id[resolve_goal(self.foon, goal, self.goals, list(words(states, "states")) or None,
                                                optional_word(container, "container"), self.goals_source,
                                                hint=json_state_hint)]

    @property
    def goals_source(self) -> str | None:
        """The goals file as messages name it when the user gave it; None when it came with a data
        folder (or there is none), so an unknown goal is not told to pick from a file never named."""
        if self.goals is None or (self.files is not None and "goals" not in self.files.given):
            return None
        return f"the goals file {self.files.goals}" if self.files is not None else "the goal file"

    def goals_problem(self) -> str | None:
        """The goals of the goals file that are not objects of this FOON, each with its closest labels
        (:func:`~foon_opt.goals.goals_file_problem`), or None when it holds them all (or there is none)."""
        if self.goals is None:
            return None
        name = str(self.files.goals) if self.files is not None and self.files.goals is not None else "the goal file"
        return goals_file_problem(self.foon, self.goals, name, hint=json_state_hint)

    def goal(self, goal: str | ObjectNode | int, **narrow) -> ObjectNode:
        """The goal object."""
        return self.foon.objects[self.goal_id(goal, **narrow)]

    def all_goals(self) -> list[ObjectNode]:
        """The goals of the goals file that this FOON holds, else the FOON's goal-marked objects."""
        if self.goals is not None:
            return [g for g in (g.with_identity(self.foon.identity) for g in self.goals) if g in self.foon.object_id]
        return list(self.foon.goals)

    # -- queries ---------------------------------------------------------------------------------
    def retrieve(self, goal, method: str = "ilp", *, semantics: Semantics | str | None = None,
                 states: Sequence[str] | None = None, container: str | None = None,
                 with_: Sequence[str] | str | None = None, without: Sequence[str] | str | None = None,
                 avoid_motions: Sequence[str] | str | None = None, **options) -> Result:
        """A task tree for ``goal`` by ``method`` (one of :data:`~foon_opt.retrieval.RETRIEVERS`),
        validated; ``options`` go to the retriever (``objective``, ``time_limit``, ...).

        With ``with_`` or ``without`` (or ``goal`` a :class:`~foon_opt.goal_patterns.GoalPattern`) the
        goal is a pattern: the best tree over every object of the label that contains every
        ``with_`` and no ``without`` ingredient, and no unit of the tree uses or makes a
        ``without`` ingredient; ``avoid_motions`` forbids motions (with a plain goal too). The
        answer is a :class:`~foon_opt.retrieval.variants.VariantResult` (the chosen match and
        every match considered); ``objective`` also ranks the heuristics' trees.

        >>> ws = load("models")
        >>> r = ws.retrieve("tea cup", method="ilp", avoid_motions=["stir"])
        >>> r.status.value
        'unreachable'
        """
        check_method(method)
        pattern = isinstance(goal, GoalPattern) or with_ or without or avoid_motions
        # a pattern's matches are ranked by objective and costs, whatever the method (as on the command line)
        check_method_options(method, {k: v for k, v in options.items()
                                      if not (pattern and k in ("objective", "costs"))})
        options = with_costs(options)
        ctx = self.context(semantics)
        if pattern:
            from .retrieval.variants import retrieve_variants

            return retrieve_variants(ctx, self.variant_goal(goal, states, container, with_, without), method,
                                     avoid=self.avoidance(avoid_motions), **options)
        return retrieve(ctx, self.goal_id(goal, states, container), method, **options)

    def variant_goal(self, goal, states=None, container=None, with_=None, without=None) -> GoalPattern | int:
        """The pattern (``goal`` one already, or a label with ``with_``/``without``), else the one goal id."""
        if isinstance(goal, GoalPattern):
            if with_ or without or states or container:
                raise InputError("give the pattern either as a GoalPattern or as a label with with_/without, not both")
            return self.checked_pattern(goal)
        if (with_ or without) and isinstance(goal, str):
            return GoalPattern(goal, words(with_, "with_"), words(without, "without"), (),
                               words(states, "states"), optional_word(container, "container"))
        if with_ or without:
            raise InputError("with_/without make a pattern of a goal label; give the goal as a label")
        return self.goal_id(goal, states, container)

    def checked_pattern(self, pattern: GoalPattern, source: str = "") -> GoalPattern:
        """``pattern``, once every motion it avoids is a motion of this FOON (checked as
        ``--avoid-motion`` is: a typo would forbid nothing); ``source`` (a patterns file) leads the
        message."""
        from .retrieval.avoid import Avoidance, check_motions

        where = (f"{source}: " if source else "") + f"pattern {pattern.label!r}: "
        check_motions(Avoidance(motions=pattern.avoid_motions), self.foon, where)
        return pattern

    def avoidance(self, motions):
        """The motions to avoid, each one a motion of this FOON (a typo would forbid nothing), as
        ``--avoid-motion`` checks them (:func:`~foon_opt.retrieval.avoid.check_motions`)."""
        from .retrieval.avoid import Avoidance, check_motions

        avoid = Avoidance(motions=words(motions, "avoid_motions"))
        check_motions(avoid, self.foon)
        return avoid

    def compare_variants(self, goal, *, with_=None, without=None, avoid_motions=None,
                         states: Sequence[str] | None = None, container: str | None = None,
                         methods: Sequence[str] | None = None, time_limit: float | None = None) -> list:
        """Every method on every variant of a pattern, side by side: rows of
        :func:`foon_opt.analysis.compare.compare_variants` (``format_variants(rows)`` prints them)."""
        from .analysis.compare import DEFAULT_METHODS, compare_variants

        check_limits({"time_limit": time_limit})
        return compare_variants(self._context, self.variant_goal(goal, states, container, with_, without),
                                self.avoidance(avoid_motions), words(methods, "methods") or DEFAULT_METHODS,
                                time_limit)

    # -- beyond the paper: meals, menus, a human sharing the work, substitutes ---------------------
    def meal(self, goals: Iterable, method: str = "ilp", **options):
        """One tree that makes every goal (shared units paid once): a
        :class:`~foon_opt.retrieval.meal.MealResult` with the saving against the separate trees.

        >>> ws = load("models")
        >>> m = ws.meal(["tea cup", "whipped cream"])
        >>> m.status.value, m.n_units, m.separate_total - m.value == m.saving
        ('optimal', 12, True)
        """
        from .retrieval.meal import retrieve_meal

        check_method(method)
        # the ILP solves each dish alone by ``ilp_backend``; a heuristic takes its own options
        takes = ("ilp_backend",) if method == "ilp" else method_options(method)
        options = checked_options(options, None if takes is None else keywords(retrieve_meal, keyword_only=True) + takes, "meal()")
        return retrieve_meal(self._context, [self.goal_id(g) for g in goal_list(goals)], method, **options)

    def menu(self, dishes: int | None = None, max_units: int | None = None, goals: Iterable | None = None,
             **options):
        """Which ``goals`` (default: the goals file's) can be made, and the best ``dishes`` of them within
        ``max_units`` units: a :class:`~foon_opt.analysis.menu.MenuResult`."""
        from .analysis.menu import menu

        options = checked_options(options, keywords(menu, keyword_only=True), "menu()")
        ids = [self.goal_id(g) for g in goal_list(goals)] if goals is not None else \
            [self.foon.object_id[g] for g in self.all_goals()]
        return menu(self._context, ids, dishes, max_units, **options)

    def human_costs(self, costs):
        """:class:`~foon_opt.analysis.assignment.HumanCosts` from a file, a dict by motion (``*``: default) or itself."""
        from .analysis.assignment import HumanCosts

        return costs if isinstance(costs, HumanCosts) else HumanCosts(dict(costs)) if isinstance(costs, dict) \
            else HumanCosts.read(costs)

    def assign(self, goal, human_costs, *, max_human: int | None = None, min_reliability: float | None = None,
               **options):
        """The tree and who does each step, chosen together (``max_human`` human steps at most:
        the most reliable; ``min_reliability``: the least human cost): an
        :class:`~foon_opt.analysis.assignment.AssignedResult`.

        >>> ws = load("models")
        >>> r = ws.assign("whipped cream", {"*": 1.0}, max_human=1)
        >>> r.status.value, r.human_steps
        ('optimal', 1)
        """
        from .analysis.assignment import assign

        options = checked_options(options, tuple(k for k in keywords(assign, keyword_only=True) if k not in ("max_human",
                                  "min_reliability")), "assign()")
        return assign(self._context, self.goal_id(goal), self.human_costs(human_costs), max_human=max_human,
                      min_reliability=min_reliability, **options)

    def human_pareto(self, goal, human_costs, **options) -> list:
        """The Pareto front of human cost against reliability (each point proved)."""
        from .analysis.assignment import human_pareto

        options = checked_options(options, keywords(human_pareto, keyword_only=True), "human_pareto()")
        return human_pareto(self._context, self.goal_id(goal), self.human_costs(human_costs), **options)

    def with_substitutes(self, goal, substitutes, **options):
        """The best tree when kitchen objects may stand in for missing ones (``substitutes``: a
        file of ``object<TAB>substitute<TAB>penalty`` lines or ``(object, substitute, penalty)``
        triples): a :class:`~foon_opt.analysis.substitutes.SubstituteResult`."""
        from .analysis.substitutes import read_substitutes, retrieve_with_substitutes

        options = checked_options(options, keywords(retrieve_with_substitutes, keyword_only=True), "with_substitutes()")
        rules = read_substitutes(substitutes) if isinstance(substitutes, (str, Path)) else substitutes
        return retrieve_with_substitutes(self._context, self.goal_id(goal), rules, **options)

    def validate(self, tree: Result | Sequence[FunctionalUnit] | str | Path, goal=None, *,
                 semantics: Semantics | str | None = None) -> ValidationReport:
        """Can ``tree`` (a result, units, or a tree file) run from the kitchen and make ``goal``?

        For a tree file ``goal`` may be left out when the file marks one goal (an official tree
        file does), and a label prefers the object the file marks, as ``foon-opt validate`` reads it.
        A unit that is not one of this FOON's units (a hand-built one, say) makes the tree invalid,
        with a problem of kind ``not_in_foon`` naming it."""
        if isinstance(tree, (str, Path)):
            from .io.foonfile import read_parsed
            parsed = read_parsed(tree)
            # a label or no goal: as ``foon-opt validate`` reads the file (its goal mark first)
            target = self.tree_goal(parsed, goal, ask="give the goal the tree should make (goal=LABEL)") \
                if goal is None or isinstance(goal, str) else self.goal(goal)
            return validate(parsed.units, self.kitchen, target, semantics or self.semantics, self.utensils,
                            self.foon)
        if isinstance(tree, Result):
            units, goal = tree.units, tree.goal if goal is None else goal
        else:
            units = sequence_of(tree, FunctionalUnit, "tree", "a Result, a tree file's path or functional units")
        if goal is None:
            raise InputError("give the goal the tree should make")
        return validate(units, self.kitchen, self.goal(goal), semantics or self.semantics, self.utensils,
                        self.foon)

    def tree_goal(self, tree, goal: str | None = None, states: Sequence[str] | None = None,
                  container: str | None = None, ask: str = "give --goal LABEL") -> ObjectNode:
        """The goal a read tree file (:func:`~foon_opt.io.foonfile.read_parsed`) is checked for: the
        label ``goal`` (narrowed), preferring an object the file marks; without it, the one object
        the file marks (else an :class:`InputError` starting with ``ask``)."""
        from .goals import narrow

        marked = list(dict.fromkeys(tree.goals))
        if goal is None:
            if len(marked) != 1:
                raise InputError(f"{ask}: " + (
                    f"the tree file marks {len(marked)} goal objects ({'; '.join(g.describe() for g in marked)})"
                    if marked else "the tree file marks no goal object (" + (
                        "of the tree formats, only the official one carries goal marks)" if tree.units else
                        "an empty tree has no object to mark)")))
            return marked[0]
        if self.foon.n_units:
            # the goal the tree file marks, when it names one object of the FOON with this label (a
            # merged FOON may mark several: foon-111 has two macaroni and cheese); else the goal as
            # retrieve names it (a goal-marked object first), so its tree files check as written
            ours = [g for g in narrow([g for g in marked if g.label == goal.strip().lower()], states, container)
                    if g.with_identity(self.foon.identity) in self.foon.object_id]
            return ours[0] if len(ours) == 1 else \
                self.goal(goal, states=states, container=container).with_identity(tree.identity)
        # no FOON: the tree's own objects, with the goals file as retrieve reads it (one rule)
        return resolve_goal(Foon.from_units(tree.units, goals=marked), goal, self.goals, states, container,
                            self.goals_source)

    def compare(self, goals: Iterable | None = None, methods: Sequence[str] | str | None = None,
                trees: Mapping[str, str | Path | Mapping[str, str | Path]] | None = None,
                time_limit: float | None = None) -> list:
        """Rows of :func:`foon_opt.analysis.compare.compare` (``pandas.DataFrame(rows)`` takes them).

        ``methods`` is a list of method names (a string: one method). ``trees`` names tree files
        to score as extra rows: per name, a path (str or Path; ``{goal}`` in it stands for each
        goal's label, as ``--tree NAME=PATH`` takes it) or a dict from goal label to path. A file
        that cannot be read gets a row with status ``unreadable`` saying why.

        >>> ws = load("models")
        >>> [(r.method, r.units) for r in ws.compare("tea cup", methods="ilp:units")]
        [('ilp:units', 9)]
        """
        from .analysis.compare import DEFAULT_METHODS, compare
        from .analysis.treefiles import check_tree_names

        chosen = [self.goal(g) for g in goal_list(goals)] if goals is not None else self.all_goals()
        if not chosen:      # as ``foon-opt compare`` refuses it: an empty table would answer nothing
            problem = self.goals_problem() if goals is None else None
            raise InputError(problem or "compare needs goals: give goals=LABEL or a list of them, load a goals "
                             "file (load(goals=FILE)) or a FOON that marks its goals")
        methods = words(methods, "methods") or DEFAULT_METHODS
        if isinstance(trees, Mapping):      # before looking for the files: the name is the mistake
            check_tree_names(trees, methods, "trees:")
        return compare(self._context, chosen, methods, tree_files_argument(trees, chosen), time_limit)

    def picture(self, what: Result | Sequence[FunctionalUnit], goal=None, *, title: str = "",
                layout: str = "auto", rankdir: str = "TB"):
        """A :class:`~foon_opt.present.render.Graph` of a tree: shown inline in Jupyter (SVG, when
        Graphviz is installed), ``.write(path)`` saves it as SVG, PNG, PDF or DOT, ``.to_dot()`` is
        the Graphviz text. Units that cannot run are drawn dark red with the validator's reason.

        Parameters
        ----------
        what : Result or sequence of FunctionalUnit
            A retrieval result, or units in execution order (then ``goal`` names the goal).
        goal : str, ObjectNode or int, optional
        title : str, optional
        layout : {"auto", "plain", "panels"}
            ``auto``: sub-dish panels when the plain picture would be wider than 1600 px.
        rankdir : {"TB", "LR", "BT", "RL"}

        Examples
        --------
        >>> ws = load("models")
        >>> g = ws.picture(ws.retrieve("tea cup", method="ilp"))
        >>> g.counts()["motions"]
        9
        """
        from .present.render import available_objects, result_graph, tree_graph

        ctx = self._context
        notes = None
        if isinstance(what, Result):
            shared = getattr(what, "assignment", None)
            if shared:
                rates = [what.rates[u] for u in what.unit_ids]
                notes = [shared.get(u, "robot") for u in what.unit_ids]
                return result_graph(what, ctx, title or None, rankdir, layout, rates=rates, notes=notes)
            return result_graph(what, ctx, title or None, rankdir, layout)
        units = sequence_of(what, FunctionalUnit, "what", "a Result or functional units")
        goal_obj = self.goal(goal) if goal is not None else None
        report = None
        if goal_obj is not None:
            report = validate(units, ctx.kitchen, goal_obj, ctx.semantics, ctx.utensils, foon=ctx.foon)
            if report.valid:
                units, report = [units[i] for i in report.order], None
        rates = None if self.profile.all_one else [self.profile.rate(u) for u in units]
        return tree_graph(units, goal=goal_obj, rates=rates, title=title, rankdir=rankdir, notes=notes,
                          available=available_objects(units, ctx.kitchen, ctx.semantics, ctx.utensils), report=report,
                          layout=layout, rules=ctx.rules)

    def graph(self, what: Result | Sequence[int] | None = None):
        """The networkx graph of the FOON, or of a tree (a result or unit ids)."""
        from .export.graph import foon_graph

        ids = what.unit_ids if isinstance(what, Result) else (
            None if what is None else unit_ids(what, self.foon.n_units, "what", "a Result or unit ids (ints)"))
        goal = self.foon.object_id[what.goal] if isinstance(what, Result) else None
        return foon_graph(self.foon, ids, self._context, goal)


def load(data: str | Path | None = None, *, foon=None, kitchen=None, goals=None, profile=None, utensils=None,
         semantics: Semantics | str = Semantics.COURSE, identity: str | None = None, quirks: bool = False,
         warn: Callable[[str], None] | None = None, cache: bool = True) -> Workspace:
    """Load a data set: a folder (``"models"`` for the embedded demo), and/or its parts.

    Parameters
    ----------
    data : str or Path, optional
        A data folder (see :meth:`DataFiles.in_folder`). Without it and without ``foon``,
        the embedded ``models/``.
    foon, kitchen, goals, profile, utensils : str or Path, optional
        Parts given on their own (``kitchen="official"``: the official default kitchen).
    semantics : {"course", "strict"}
    identity : {"course", "official"}, optional
        How objects are compared (default: the FOON files' own rule).
    quirks : bool
        Read official files as the official loader does.
    warn : callable, optional
        Where data-quirk warnings go (default: stderr).
    cache : bool
        Look the FOON files' content up in the cache of read FOONs first, and keep what was
        parsed there (:mod:`foon_opt.io.cache`; ``FOON_OPT_CACHE=0`` turns it off).

    Returns
    -------
    Workspace
    """
    for name, v in (("data", data), ("kitchen", kitchen), ("goals", goals), ("profile", profile),
                    ("utensils", utensils)):
        if v is not None and not isinstance(v, (str, Path)):
            raise InputError(f"load({name}=...): expected a path (str or Path), got {type(v).__name__}")
    return load_files(DataFiles.choose(data, foon=foon, kitchen=kitchen, goals=goals, profile=profile,
                                       utensils=utensils), semantics=semantics, identity=identity,
                      quirks=flag(quirks, "load(quirks=...)"), warn=warn, cache=cache)


def load_files(files: DataFiles, *, semantics: Semantics | str = Semantics.COURSE, identity: str | None = None,
               quirks: bool = False, warn: Callable[[str], None] | None = None, need_kitchen: bool = True,
               need_foon: bool = True, fmt: str = "auto", cache: bool = False) -> Workspace:
    """Read the parts :class:`DataFiles` names into a :class:`Workspace` (``fmt`` forces the FOON
    format; without ``need_kitchen`` a missing kitchen is an empty one; without ``need_foon`` a
    missing FOON is an empty one, for judging a tree file on its own; ``cache``: see :func:`load`)."""
    from .parts import read_parts

    got = read_parts(files, semantics=semantics, identity=identity, quirks=quirks, warn=warn,
                     need_kitchen=need_kitchen, need_foon=need_foon, fmt=fmt, cache=cache)
    return Workspace(got.foon, got.kitchen, got.goals, got.profile or uniform_profile(), got.utensils, semantics,
                     got.notes, files)
