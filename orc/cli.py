"""Command line: argument parsing and exit codes only (0 ok, 1 user error, 2 usage error).

Each command's work lives elsewhere: orc/commands.py names the handler of each command.
"""
from __future__ import annotations

import argparse
import sys
from typing import NoReturn

from . import __version__


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # usage errors exit 2, like argparse, without traceback
        self.print_usage(sys.stderr)
        print(f"orc: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def _root(p: argparse.ArgumentParser) -> None:
    p.add_argument("--root", metavar="DIR",
                   help="project root: no `use` reads outside it (default: the current directory)")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="orc", description="orc: Robot-task compiler (ORCCAD rebuilt)")
    p.add_argument("--version", action="version", version=f"orc {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    c = sub.add_parser("check", help="parse and check .rt files")
    c.add_argument("files", nargs="+", metavar="FILE")
    _root(c)

    d = sub.add_parser("dump", help="print one pipeline stage as canonical text")
    d.add_argument("--stage", required=True,
                   choices=["tokens", "tree", "ast", "ir", "esterel", "automaton", "context"])
    d.add_argument("--task", help="robot task to dump (default: every task)")
    d.add_argument("--set", action="append", default=[], metavar="MODULE.PARAM=VALUE")
    d.add_argument("file", metavar="FILE")
    _root(d)

    for name, helptext in (("compile", "generate the C++ of a robot task"),
                           ("run", "compile, build and simulate a robot task")):
        r = sub.add_parser(name, help=helptext)
        r.add_argument("file", metavar="SPEC")
        r.add_argument("-o", "--output", metavar="DIR")
        r.add_argument("--task", help="robot task to build (default: the file's only task)")
        r.add_argument("--set", action="append", default=[], metavar="MODULE.PARAM=VALUE")
        _root(r)
        if name == "run":
            r.add_argument("--quiet", action="store_true", help="no progress, no summary table")
            r.add_argument("--plots", action="store_true", help="also write PNG plots")
            r.add_argument("--fail-on", metavar="KINDS",
                           help="exit 7 when a handled exception of these kinds fired, e.g. T3,T2 "
                                "(default: handled exceptions exit 0)")

    m = sub.add_parser("model", help="evaluate a robot's models at a configuration")
    m.add_argument("file", metavar="ROBOTFILE")
    m.add_argument("--q", required=True,
                   help="joint positions, comma separated, rad or m (also pi, -pi/2, 90deg; may start with -)")
    m.add_argument("--qd", help="joint velocities, comma separated (SI)")
    m.add_argument("--robot", help="robot name when the file declares several")
    m.add_argument("--json", action="store_true")

    e = sub.add_parser("esterel", help="run a standalone Esterel v5 module on instants")
    e.add_argument("file", metavar="FILE.strl")
    e.add_argument("--inputs", default="", help='instants separated by ";", e.g. "; A B; R"')
    e.add_argument("--states", action="store_true", help="print the automaton")
    e.add_argument("--dot", action="store_true", help="print the automaton as Graphviz DOT")

    v = sub.add_parser("verify", help="check safety properties on a robot task's automaton")
    v.add_argument("file", metavar="SPEC")
    v.add_argument("--task")
    _root(v)

    k = sub.add_parser("cache", help="the build cache: where it is and how big, or empty it",
                       epilog="example: orc cache info")
    k.add_argument("action", choices=("info", "clean"),
                   help="info: folder, entries, size; clean: remove every entry")
    return p


VALUE_OPTIONS = ("--q", "--qd")  # their value may start with '-': `--q -0.1,0,...`


def _join_values(argv: list[str]) -> list[str]:
    """`--q -0.1,0` -> `--q=-0.1,0`, which argparse would otherwise read as an option."""
    out: list[str] = []
    for a in argv:
        if out and out[-1] in VALUE_OPTIONS and a.startswith("-") and a[1:2] in "0123456789.p":
            out[-1] = f"{out[-1]}={a}"
        else:
            out.append(a)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(_join_values(sys.argv[1:] if argv is None else argv))
    if not args.command:
        parser.print_help()
        return 2
    # Loaded once the arguments are parsed: the handlers import the whole compiler (lark, numpy,
    # jinja2: about 0.25 s), which `orc --help` and usage errors do without.
    from .commands import HANDLERS

    try:
        return HANDLERS[args.command](args)
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # `orc dump ... | head`: the reader left; not an error of ours
        sys.stderr.close()
        return 0


if __name__ == "__main__":
    sys.exit(main())
