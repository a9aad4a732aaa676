"""``demo``: a guided run on the embedded models: two dishes, every method, a recipe, a picture."""
from __future__ import annotations

import getpass
import os
import tempfile
from pathlib import Path

from ..errors import OutputError
from ..wording import counted
from .common import EXIT_NO_GRAPHVIZ, EXIT_OK, Console, dump

EXAMPLE = ("example: foon-opt demo            (pictures in foon-opt-demo-USER in the temporary folder)\n"
           "         foon-opt demo --out demo/ --picture png\n"
           "Exit 4 when Graphviz is missing: the tour is printed all the same and each picture's DOT text\n"
           "written instead (--picture dot needs no Graphviz).")


def add_parsers(sub, fmt) -> None:
    p = sub.add_parser("demo", help="a guided run on the embedded models: two dishes, every method, pictures",
                       epilog=EXAMPLE, formatter_class=fmt)
    p.add_argument("--out", metavar="DIR", help="folder for the pictures (default: foon-opt-demo-USER in the "
                   "system's temporary folder, the same one every run, so that the output is too)")
    p.add_argument("--picture", default="svg", choices=["svg", "png", "pdf", "dot"], help="picture format (svg)")
    p.add_argument("--json", action="store_true", help="machine-readable output on stdout")
    p.set_defaults(run=cmd_demo)


def cmd_demo(args, console: Console) -> int:
    from ..io.files import make_folder
    from ..present.demo import BEST_RULE, run_demo

    out = make_folder(args.out or default_folder(), "--out")
    if not args.out and hasattr(os, "getuid") and out.stat().st_uid != os.getuid():
        raise OutputError(f"{out} belongs to another user; give the pictures a folder: --out DIR")
    report = run_demo(out, args.picture)
    code = _pictures_exit(report, console)
    if args.json:
        dump(report.to_dict())
        return code
    yes = {True: "yes", False: "no"}
    print(f"foon-opt demo: the embedded models/ FOON ({report.foon_units} units), a kitchen of "
          f"{report.kitchen_objects} objects, {report.semantics} semantics")
    for dish in report.dishes:
        print(f"\n== {dish.name}: {dish.goal.describe()}")
        print(f"  {'method':<16} {'units':>5} {'reliability':>11}  {'strict':<6} {'course':<6} status")
        for run in dish.runs:
            r = run.row
            units = "-" if r["units"] is None else str(r["units"])
            rel = "-" if r["reliability"] is None else f"{r['reliability']:.4f}"
            print(f"  {r['method']:<16} {units:>5} {rel:>11}  {yes[r['valid_strict']]:<6} "
                  f"{yes[r['valid_course']]:<6} {r['status']}")
        if dish.best is None:
            print("  no method found a tree")
            continue
        print(f"  best ({BEST_RULE}): {dish.best.method}")
        for line in dish.recipe.lines()[1:]:
            print("  " + line)
        pic = dish.picture
        print(f"  picture: {pic.path}" if pic.complete else f"  picture: {pic.message}")
    print("\nnext: foon-opt retrieve --goal 'whipped cream' --method ilp --objective reliability --steps")
    return code


def _pictures_exit(report, console: Console) -> int:
    """Exit 4, as for ``render``, when a picture was asked for and only its DOT text could be
    written; the tables and recipes are printed all the same. The error is said on stderr even
    under -q (stdout's ``picture:`` lines say it too, but a script may read only the status)."""
    missed = [d.picture for d in report.dishes if d.picture is not None and not d.picture.complete]
    if not missed:
        return EXIT_OK
    more = f" (and the same for {counted(len(missed) - 1, 'more picture')})" if len(missed) > 1 else ""
    console.error(missed[0].message + more)
    return EXIT_NO_GRAPHVIZ


def default_folder() -> Path:
    """Where the demo's pictures go by default: one folder per user, reused, so that two runs
    print the same path (a new temporary folder a run left one more behind each time)."""
    try:
        user = getpass.getuser()
    except (KeyError, OSError):          # no name for this uid (a container)
        user = "user"
    return Path(tempfile.gettempdir()) / f"foon-opt-demo-{user}"
