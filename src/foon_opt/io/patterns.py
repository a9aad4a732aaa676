"""Goal-pattern files: recipe variants given as data (``--patterns FILE``)."""
from __future__ import annotations

from ..errors import InputError
from ..goal_patterns import GoalPattern
from .files import parse_json, read_text, source_name


def read_patterns(path) -> list[GoalPattern]:
    """A patterns file: a JSON list of patterns (or ``{"patterns": [...]}``), each
    ``{"label", "with", "without", "avoid_motions", "states", "container"}`` (only ``label``
    is required; see :class:`~foon_opt.goal_patterns.GoalPattern`).

    >>> import json, pathlib, tempfile
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "patterns.json"
    >>> _ = f.write_text(json.dumps([{"label": "salad bowl", "with": ["avocado"], "without": ["black pepper"]}]))
    >>> read_patterns(f)[0].describe()
    'salad bowl with avocado; without black pepper'
    """
    what = 'a JSON list of goal patterns ({"label": ..., "with": [...], "without": [...]})'
    data = parse_json(read_text(path, what), source_name(path), what)
    if isinstance(data, dict) and "patterns" in data:
        data = data["patterns"]
    if isinstance(data, dict):
        data = [data]
    if not isinstance(data, list) or not data:
        raise InputError(f"{path}: expected {what}")
    return [GoalPattern.from_dict(d, f"{path}: pattern {i + 1}: ") for i, d in enumerate(data)]
