"""Integer-id form of a task-tree query: a delete-free (relaxed) STRIPS task.

Objects are facts, functional units are actions whose preconditions are their
inputs and whose add effects are their outputs; nothing is ever deleted.  The
rest of the package maps a FOON and a kitchen onto this form; everything in
:mod:`foon_opt.retrieval` works on it with integer ids only.

References
----------
T. Imai and A. Fukunaga, "On a practical, integer-linear programming model for
delete-free tasks and its use as a heuristic for cost-optimal planning",
JAIR 54 (2015) 631-677.
"""
from __future__ import annotations

import array
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from itertools import chain

import numpy as np
import scipy.sparse as sp

__all__ = ["PlanningProblem", "gather_rows"]

_INT = np.int64


def gather_rows(indptr: np.ndarray, indices: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Concatenate the column indices of several CSR rows, without a Python loop.

    Parameters
    ----------
    indptr, indices : numpy.ndarray
        CSR structure arrays.
    rows : numpy.ndarray
        Row numbers to gather (any order, repeats allowed).

    Returns
    -------
    numpy.ndarray
        ``indices[indptr[r]:indptr[r+1]]`` for every ``r`` in ``rows``, concatenated.

    Examples
    --------
    >>> gather_rows(np.array([0, 2, 3]), np.array([5, 7, 9]), np.array([1, 0]))
    array([9, 5, 7])
    """
    rows = np.asarray(rows, dtype=_INT)
    starts = indptr[rows]
    lens = indptr[rows + 1] - starts
    total = int(lens.sum())
    if total == 0:
        return np.empty(0, dtype=indices.dtype)
    # position of each gathered entry = its row start + its rank inside the row
    offsets = np.cumsum(lens) - lens
    pos = np.repeat(starts - offsets, lens) + np.arange(total, dtype=_INT)
    return indices[pos]


class _Rows(Sequence):
    """Per-unit sorted id arrays as views of one flat array: a row is made when asked for, so
    that a million units cost two arrays, not a million array objects (about 100 bytes and
    0.3 us each)."""

    __slots__ = ("indptr", "indices", "_ptr")

    def __init__(self, indptr: np.ndarray, indices: np.ndarray):
        self.indptr, self.indices, self._ptr = indptr, indices, None

    def __len__(self) -> int:
        return len(self.indptr) - 1

    def __getitem__(self, u):
        if isinstance(u, slice):
            return tuple(self[i] for i in range(*u.indices(len(self))))
        p = self.indptr
        return self.indices[p[u]:p[u + 1]]

    def __repr__(self) -> str:
        return f"<{len(self)} rows, {self.indices.size} ids>"

    def lists(self) -> "_RowLists":
        """The rows as sequences of Python ints, one at a time (for the simulator of :mod:`.plans`)."""
        if self._ptr is None:
            # plain offsets and a flat array.array: slicing one is a C call that yields ints,
            # as fast as a list's and without a numpy view per row (8 bytes an id, as in numpy)
            flat = array.array("q")
            flat.frombytes(self.indices.astype(np.int64, copy=False).tobytes())
            self._ptr = (self.indptr.tolist(), flat)
        return _RowLists(*self._ptr)


class _RowLists:
    """Rows of :class:`_Rows` as array.array slices (iterate to Python ints)."""

    __slots__ = ("_ptr", "_flat")

    def __init__(self, ptr: list[int], flat: array.array):
        self._ptr, self._flat = ptr, flat

    def __getitem__(self, u: int) -> array.array:
        p = self._ptr
        return self._flat[p[u]:p[u + 1]]

    def __len__(self) -> int:
        return len(self._ptr) - 1


def _flatten(lists: Sequence[Iterable[int]]) -> tuple[np.ndarray, np.ndarray]:
    """(unit id, object id) pairs of a list of id lists."""
    if isinstance(lists, _Rows):
        return np.repeat(np.arange(len(lists), dtype=_INT), np.diff(lists.indptr)), lists.indices
    if all(isinstance(a, np.ndarray) for a in lists):
        lens = np.fromiter((a.size for a in lists), dtype=_INT, count=len(lists))
        objs = (np.concatenate([a.ravel() for a in lists]).astype(_INT, copy=False)
                if len(lists) else np.empty(0, dtype=_INT))
    else:
        try:                                  # sized rows (lists, tuples): no copy of the outer list
            lens = np.fromiter(map(len, lists), dtype=_INT, count=len(lists))
        except TypeError:
            lists = [a if isinstance(a, (list, tuple, np.ndarray)) else list(a) for a in lists]
            lens = np.fromiter(map(len, lists), dtype=_INT, count=len(lists))
        objs = np.fromiter(chain.from_iterable(lists), dtype=_INT, count=int(lens.sum()))
    units = np.repeat(np.arange(len(lists), dtype=_INT), lens)
    return units, objs


def _split_sorted_unique(units: np.ndarray, objs: np.ndarray, n_units: int, n_objects: int
                         ) -> tuple[_Rows, tuple[np.ndarray, np.ndarray]]:
    """Per-unit sorted unique object arrays, and their (unit, object) pairs, vectorised."""
    key = np.sort(units * max(n_objects, 1) + objs)  # by unit, then object
    key = key[np.concatenate(([True], key[1:] != key[:-1]))] if key.size else key
    u = key // max(n_objects, 1)
    o = key - u * max(n_objects, 1)
    return _Rows(np.searchsorted(u, np.arange(n_units + 1, dtype=_INT)), o), (u, o)


def _is_sorted_unique(arrays: tuple[np.ndarray, ...]) -> bool:
    units, objs = _flatten(arrays)
    if objs.size < 2:
        return True
    same_unit = units[1:] == units[:-1]
    return bool(np.all(objs[1:][same_unit] > objs[:-1][same_unit]))


class _Lists:
    """A read-only view of per-unit id arrays that gives each row as a Python list."""

    __slots__ = ("_arrays",)

    def __init__(self, arrays: Sequence[np.ndarray]):
        self._arrays = arrays

    def __getitem__(self, u: int) -> list[int]:
        return self._arrays[u].tolist()

    def __len__(self) -> int:
        return len(self._arrays)


@dataclass(frozen=True, eq=False)
class PlanningProblem:
    """A delete-free planning task over integer object and unit ids.

    Parameters
    ----------
    n_objects : int
        Number of objects; ids are ``0 .. n_objects-1``.
    unit_inputs : sequence of numpy.ndarray
        Per unit, the sorted unique object ids it requires (from :meth:`from_lists`: views
        of one flat array, made when asked for).
    unit_outputs : sequence of numpy.ndarray
        Per unit, the sorted unique object ids it produces (may be empty).
    initial : numpy.ndarray
        ``bool[n_objects]``: available at the start (the kitchen).
    goal : int
        The object to make.

    Notes
    -----
    A unit's own output never satisfies its own input: a unit whose inputs contain
    one of its outputs still needs that input from elsewhere.  :attr:`add_eff` is
    the add matrix with those (unit, object) pairs removed; every algorithm in
    this package uses it when it asks "who can supply object o".

    Arrays given out of order are sorted and de-duplicated in ``__post_init__``.
    Derived matrices are cached; :meth:`with_goal` returns a problem for another
    goal that shares the goal-independent caches (matrices, forward reachability).

    References
    ----------
    Imai & Fukunaga, JAIR 54 (2015), section 2 (delete-free STRIPS tasks).

    Examples
    --------
    >>> p = PlanningProblem.from_lists(3, [[0], [1]], [[1], [2]], [0], goal=2)
    >>> p.n_units, p.pre.shape, p.add.toarray().astype(int).tolist()
    (2, (3, 2), [[0, 0], [1, 0], [0, 1]])
    """

    n_objects: int
    unit_inputs: Sequence[np.ndarray]
    unit_outputs: Sequence[np.ndarray]
    initial: np.ndarray
    goal: int
    _shared: dict = field(default_factory=dict, repr=False, compare=False)

    def __repr__(self) -> str:
        return f"<PlanningProblem: {self.n_units} units, {self.n_objects} objects, goal {self.goal}>"

    def __post_init__(self) -> None:
        n = int(self.n_objects)
        if n < 1:
            raise ValueError("n_objects must be at least 1 (the goal is an object)")
        if len(self.unit_inputs) != len(self.unit_outputs):
            raise ValueError("unit_inputs and unit_outputs must have one entry per unit")
        goal = int(self.goal)
        if not 0 <= goal < n:
            raise ValueError(f"goal {goal} is not an object id in [0, {n})")
        initial = np.asarray(self.initial, dtype=bool).ravel()
        if initial.shape != (n,):
            raise ValueError(f"initial must be a bool array of length n_objects={n}")
        object.__setattr__(self, "n_objects", n)
        object.__setattr__(self, "goal", goal)
        object.__setattr__(self, "initial", initial)
        if "pre_pairs" in self._shared:  # built by with_goal from a validated problem
            return
        n_units = len(self.unit_inputs)
        for name in ("unit_inputs", "unit_outputs"):
            arrays = tuple(np.asarray(a, dtype=_INT).ravel() for a in getattr(self, name))
            units, objs = _flatten(arrays)
            if objs.size and (objs.min() < 0 or objs.max() >= n):
                bad = int(units[(objs < 0) | (objs >= n)][0])
                raise ValueError(f"unit {bad} has an object id outside [0, {n}) in {name}")
            if not _is_sorted_unique(arrays):
                arrays, (units, objs) = _split_sorted_unique(units, objs, n_units, n)
            object.__setattr__(self, name, arrays)
            self._shared["pre_pairs" if name == "unit_inputs" else "add_pairs"] = (units, objs)

    @classmethod
    def from_lists(cls, n_objects: int, inputs: Sequence[Iterable[int]],
                   outputs: Sequence[Iterable[int]], initial_ids: Iterable[int],
                   goal: int) -> "PlanningProblem":
        """Build a problem from plain Python lists.

        Parameters
        ----------
        n_objects : int
            Number of objects.
        inputs, outputs : sequence of iterables of int
            Per unit, its input and output object ids (any order, repeats allowed).
        initial_ids : iterable of int
            Ids of the objects in the kitchen.
        goal : int
            Goal object id.

        Returns
        -------
        PlanningProblem

        Examples
        --------
        >>> p = PlanningProblem.from_lists(2, [[0, 0]], [[1]], [0], 1)
        >>> p.unit_inputs[0].tolist(), bool(p.initial[0])
        ([0], True)
        """
        if len(inputs) != len(outputs):
            raise ValueError("inputs and outputs must have one entry per unit")
        n = int(n_objects)
        n_units = len(inputs)
        init = np.zeros(max(n, 0), dtype=bool)
        ids = np.fromiter((int(i) for i in initial_ids), dtype=_INT)
        if ids.size and (ids.min() < 0 or ids.max() >= n):
            raise ValueError(f"an initial object id is outside [0, {n})")
        init[ids] = True
        if not 0 <= int(goal) < n:
            raise ValueError(f"goal {int(goal)} is not an object id in [0, {n})")
        split, shared = [], {}
        for lists, key in ((inputs, "pre_pairs"), (outputs, "add_pairs")):
            units, objs = _flatten(lists)
            if objs.size and (objs.min() < 0 or objs.max() >= n):
                bad = int(units[(objs < 0) | (objs >= n)][0])
                raise ValueError(f"unit {bad} has an object id outside [0, {n})")
            arrays, shared[key] = _split_sorted_unique(units, objs, n_units, n)
            split.append(arrays)  # already validated: __post_init__ skips the checks
        return cls(n, split[0], split[1], init, int(goal), shared)

    def with_goal(self, goal: int) -> "PlanningProblem":
        """The same FOON and kitchen with another goal; goal-independent caches are shared.

        Examples
        --------
        >>> p = PlanningProblem.from_lists(3, [[0], [1]], [[1], [2]], [0], goal=2)
        >>> q = p.with_goal(1)
        >>> q.goal, q.pre is p.pre
        (1, True)
        """
        return PlanningProblem(self.n_objects, self.unit_inputs, self.unit_outputs,
                               self.initial, int(goal), self._shared)

    # ------------------------------------------------------------------ sizes
    @property
    def n_units(self) -> int:
        """Number of functional units."""
        n = self._shared.get("n_units")          # asked once per unit by the simulator's checks
        if n is None:
            n = self._shared["n_units"] = len(self.unit_inputs)
        return n

    def cached(self, key, build):
        """A value built once and shared by every :meth:`with_goal` copy: goal-independent, or
        holding its goal (as :func:`~.bounds.backward_relevant`'s one-goal slot does)."""
        value = self._shared.get(key)
        if value is None:
            value = self._shared[key] = build()
        return value

    def _matrix(self, which: str) -> sp.csr_matrix:
        units, objs = self._shared["pre_pairs" if which == "pre" else "add_pairs"]
        data = np.ones(objs.size, dtype=np.float64)  # float: safe in products with costs
        m = sp.csr_matrix((data, (objs, units)), shape=(self.n_objects, self.n_units))
        m.sort_indices()
        return m

    # ------------------------------------------------------------ incidences
    @property
    def pre(self) -> sp.csr_matrix:
        """``objects x units`` CSR, ``pre[o, u] = 1`` iff ``o`` is an input of ``u``."""
        return self.cached("pre", lambda: self._matrix("pre"))

    @property
    def add(self) -> sp.csr_matrix:
        """``objects x units`` CSR, ``add[o, u] = 1`` iff ``u`` outputs ``o``."""
        return self.cached("add", lambda: self._matrix("add"))

    @property
    def add_eff(self) -> sp.csr_matrix:
        """``add`` without the pairs where ``o`` is also an input of ``u``.

        Those outputs can never be supplied by ``u`` (it needs them first), so
        ``add_eff`` answers "which units can be the first achiever of o".
        """
        def build():
            m = (self.add - self.add.multiply(self.pre)).tocsr()
            m.eliminate_zeros()
            m.sort_indices()
            return m
        return self.cached("add_eff", build)

    @property
    def pre_by_unit(self) -> sp.csr_matrix:
        """``units x objects`` CSR of inputs (rows are :attr:`unit_inputs`)."""
        return self.cached("pre_T", lambda: self.pre.T.tocsr())

    @property
    def add_eff_by_unit(self) -> sp.csr_matrix:
        """``units x objects`` CSR of effective outputs."""
        return self.cached("add_eff_T", lambda: self.add_eff.T.tocsr())

    @property
    def unit_input_lists(self):
        """Per unit, its inputs as a sequence of Python ints (for the simulator of :mod:`.plans`)."""
        rows = self.unit_inputs
        return rows.lists() if isinstance(rows, _Rows) else _Lists(rows)

    @property
    def unit_output_lists(self):
        """Per unit, its outputs as a Python list."""
        rows = self.unit_outputs
        return rows.lists() if isinstance(rows, _Rows) else _Lists(rows)

    @property
    def n_inputs(self) -> np.ndarray:
        """Number of inputs of each unit (``int64[n_units]``)."""
        return self.cached("n_inputs", lambda: np.diff(self.pre_by_unit.indptr).astype(_INT))
