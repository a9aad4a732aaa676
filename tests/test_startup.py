"""Start-up: building the command line imports neither numpy nor a solver (issue 12, item 3)."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("numpy", "scipy", "cvxpy", "highspy", "clarabel", "networkx", "matplotlib", "graphviz")
PROBE = """
import json, sys
from foon_opt.cli import main
try:
    main(sys.argv[1:])
except SystemExit:
    pass
print(json.dumps(sorted(m for m in {heavy} if m in sys.modules)), file=sys.stderr)
"""


def heavy_after(*argv: str) -> list[str]:
    out = subprocess.run([sys.executable, "-c", PROBE.format(heavy=HEAVY), *argv], capture_output=True, text=True,
                         timeout=120)
    return json.loads(out.stderr.strip().splitlines()[-1])


@pytest.mark.parametrize("argv", [["--help"], ["--version"], ["retrieve", "--help"], ["compare", "--help"],
                                  ["export", "--help"], ["render", "--help"], ["meal", "--help"]])
def test_help_imports_no_numpy_and_no_solver(argv):
    assert heavy_after(*argv) == []


def test_a_search_imports_no_solver(tmp_path):
    # h2 on the embedded models needs numpy (the planning arrays), never a MILP solver
    heavy = heavy_after("retrieve", "--goal", "tea cup", "--method", "h2", "-q")
    assert "cvxpy" not in heavy


def test_the_parser_names_are_the_registries():
    from foon_opt.cli.draw import EXPORT_FORMATS
    from foon_opt.export import FORMATS
    from foon_opt.retrieval import METHODS, OBJECTIVES, RETRIEVERS
    from foon_opt.retrieval.ilp import OBJECTIVES as ILP_OBJECTIVES

    assert EXPORT_FORMATS == FORMATS
    assert tuple(RETRIEVERS) == METHODS
    assert OBJECTIVES is ILP_OBJECTIVES


def test_the_package_names_resolve_lazily():
    import foon_opt

    for name in foon_opt.__all__:
        assert getattr(foon_opt, name) is not None
    with pytest.raises(AttributeError):
        foon_opt.no_such_name  # noqa: B018


def test_the_validate_function_is_not_hidden_by_its_module():
    import types

    import foon_opt
    import foon_opt.validate  # noqa: F401  (the submodule, imported before the name is used)
    from foon_opt import validate

    assert not isinstance(validate, types.ModuleType) and validate.__name__ == "validate"
    assert foon_opt.validate is validate
