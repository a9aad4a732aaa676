"""``info`` (what a FOON holds) and ``validate`` (can this tree run?)."""
from __future__ import annotations

from .common import EXIT_NO_TREE, EXIT_OK, Console, add_data, dump

EXAMPLES = {
    "info": "example: foon-opt info ../shared/foon/course-2021-10/FOON.txt --json\n"
            "         foon-opt info ../shared/foon/foon-111\n"
            "         foon-opt info --foon ../shared/foon/foon-111/0001-whipped_cream.txt "
            "../shared/foon/foon-111/0002-bacon_macaroni_and_cheese.txt",
    "validate": "example: foon-opt validate macaroni.txt --goal macaroni       (a tree for the embedded models/)\n"
                "         foon-opt validate greek.txt --data ../shared/foon/course-2021-10 --goal 'greek salad' "
                "--semantics strict",
}


def add_parsers(sub, fmt) -> None:
    from .common import FOON_FORMATS, IDENTITIES

    p = sub.add_parser("info", help="what a FOON holds", epilog=EXAMPLES["info"], formatter_class=fmt)
    p.add_argument("files", nargs="*", metavar="FILE", help="FOON files, data folders (their FOON.txt) or folders "
                   "of subgraphs")
    p.add_argument("--data", metavar="DIR", help="a data folder, as every command takes it (its FOON.txt, or its "
                   "subgraph files); 'models' is the embedded demo data")
    p.add_argument("--foon", nargs="+", metavar="FILE", help="FOON file(s) or folder(s) of subgraphs, as every "
                   "command takes them (with --data: instead of the folder's FOON)")
    p.add_argument("--format", default="auto", choices=FOON_FORMATS)
    p.add_argument("--identity", choices=IDENTITIES, help="how objects are compared (default: the files' rule)")
    p.add_argument("--official-loader-quirks", action="store_true", dest="quirks",
                   help="read official files as the official FOON loader does")
    p.add_argument("--no-cache", action="store_true", help="parse the FOON files even when the cache of read "
                   "FOONs holds them")
    p.add_argument("--json", action="store_true")
    p.set_defaults(run=cmd_info)

    p = sub.add_parser("validate", help="can this task tree run?", epilog=EXAMPLES["validate"], formatter_class=fmt)
    p.add_argument("tree", metavar="TREE", help="a task-tree file (course text format, or any FOON format)")
    add_data(p, goal="optional")
    p.set_defaults(run=cmd_validate)


def cmd_info(args, console: Console) -> int:
    from ..analysis.summary import foon_summary
    from ..io.datafolder import DataFiles
    from ..io.foonfile import read_foon
    from ..present.report import info_text

    if bool(args.files) == bool(args.data or args.foon):
        args.parser.error("give the FOON to describe: FILE (a FOON file or folder), or --data DIR and/or --foon "
                          "FILE as every command takes them; not both FILE and those options")
    files = list(args.files) or list(DataFiles.choose(args.data, foon=args.foon).foon)
    try:
        foon = read_foon(files, args.format, warn=console.quirk, identity=args.identity, quirks=args.quirks,
                         cache=not args.no_cache)
    finally:
        console.flush()
    info = foon_summary(foon)
    if args.json:
        dump(info)
    else:
        print(info_text(info))
    return EXIT_OK


def cmd_validate(args, console: Console) -> int:
    from ..io.foonfile import read_parsed
    from ..present.report import validation_text
    from ..semantics import Semantics
    from ..validate import validate

    ws = load_world_for_tree(args, console)
    tree = read_parsed(args.tree)
    if ws.files.origin == "models" and args.data is None:
        console.note("note: no --data, --foon or --kitchen given, so the tree is judged against the embedded demo "
                     "data models/ (its FOON, kitchen and utensils); give --data DIR (or --kitchen FILE) for the "
                     "tree's own data")
    units = tree.units
    goal = tree_goal(args, ws, tree)
    reports = {s: validate(units, ws.kitchen, goal, s, ws.utensils, ws.foon) for s in Semantics}
    main = reports[Semantics.parse(args.semantics)]
    if args.json:
        dump({"tree": args.tree, "goal": goal.to_dict(), "semantics": main.semantics.value,
              "valid": main.valid, "reports": {s.value: r.to_dict() for s, r in reports.items()}})
    else:
        print(validation_text(args.tree, units, goal, reports, main))
    return EXIT_OK if main.valid else EXIT_NO_TREE


def tree_goal(args, ws, tree):
    """The goal a tree file is checked for: ``--goal`` (narrowed), preferring the object the
    tree file marks; without ``--goal``, the one object the file marks (the API's rule:
    :meth:`~foon_opt.workspace.Workspace.tree_goal`)."""
    return ws.tree_goal(tree, args.goal, args.state, args.container)


def load_world_for_tree(args, console: Console):
    """The data set a tree file is judged against (the tree brings its own units, so no FOON
    is needed unless the options name one)."""
    from .common import load

    return load(args, console, need_foon=False)
