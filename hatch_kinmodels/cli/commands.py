"""The command line, ``hatch-kinmodels`` (or ``python -m hatch_kinmodels``).

A second door onto the rooms the build hook uses: the loaders and their text
formatters (``show``, ``tree``), the spec reader and the generation pipeline
(``generate``, ``check``), and the cache of generated modules (``cache``). Nothing
here parses a description or derives a model.

Every problem ends with exit status 1 and one line on stderr beginning ``error:``
that names the file and what is wrong; ``check`` prints one such line per problem.
A bug of our own prints one ``error: internal error ...`` line and exits 2, unless
``HATCH_KINMODELS_DEBUG=1`` asks for the traceback. Nothing is written unless
everything asked for succeeded.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

from .. import __version__
from ..emit.backends import BACKENDS, DEFAULT_BACKEND, backend_names
from ..errors import KinModelsError, SpecError
from .check import cmd_check
from .output import DEBUG_ENV, PROG, cache_for, progress, say_error, say_warning
from .project import (
    UsageError,
    arg_options,
    package_options,
    project_packages,
    project_root,
    relative_packages,
)

if TYPE_CHECKING:
    from ..model import RobotModel
    from ..pipeline.generate import Generated
    from ..spec import RobotSpec


VERBS = "show, tree, generate, check, cache"


# -- output helpers -------------------------------------------------------------------


# -- descriptions (show, tree) --------------------------------------------------------


def load_description(
    path_text: str, args: Sequence[str] | None = None, packages: Sequence[str] | None = None
) -> RobotModel:
    """The model of the URDF, xacro or MJCF file ``path_text``, named as the user typed it;
    ``args`` (``NAME=VALUE``) and ``packages`` (``NAME=DIR``) are given to xacro.

    Warnings raised while loading (a non-unit axis, say) are printed as one ``warning:``
    line each, as ``generate`` prints them, not in Python's warning format.
    """
    from ..describe import format_of_file

    path = Path(path_text)
    fmt = format_of_file(path, path_text)
    xacro_args, folders = arg_options(args), package_options(packages)
    if (xacro_args and "xacro" not in fmt.option_keys) or (folders and not fmt.uses_packages):
        raise UsageError(f"{path_text}: --arg and --package apply to xacro files only")
    table = {"xacro": {"args": xacro_args}} if xacro_args else None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model = fmt.load_file(
            path,
            shown=path_text,
            table=table,
            packages=relative_packages(folders, Path(os.path.abspath(path)).parent),
        )
    for message in dict.fromkeys(str(record.message) for record in caught):
        say_warning(message)
    return model


def _spec_view(args: argparse.Namespace):
    """(model, base, tip, frames, floating) of the spec file ``args.path``: what ``show``/``tree``
    mark. Its xacro arguments are the spec's own, so ``--arg`` is refused."""
    from ..pipeline.generate import build_request

    if args.arg:
        raise UsageError(f"{args.path}: --arg applies to xacro files; a spec gives [xacro] args")
    (spec,) = load_specs([args.path], args.root, package_options(args.package))
    request = build_request(spec)
    return request.model, request.base, request.tip, request.frames, request.floating


def cmd_show(args: argparse.Namespace) -> int:
    from ..model.views import format_joint_table, selection_marks

    if args.path.endswith(".toml"):
        model, base, tip, frames, floating = _spec_view(args)
        print(format_joint_table(model, selection_marks(model, base, tip, frames, floating)[1]))
        return 0
    print(format_joint_table(load_description(args.path, args.arg, args.package)))
    return 0


def cmd_tree(args: argparse.Namespace) -> int:
    from ..model.views import format_tree, selection_marks

    marks = None
    start = args.start
    if args.path.endswith(".toml"):
        model, base, tip, frames, floating = _spec_view(args)
        marks = selection_marks(model, base, tip, frames, floating)[0]
        start = base if start is None else start
    else:
        model = load_description(args.path, args.arg, args.package)
    if start is not None:
        model.link(start)  # DescriptionError listing the links
    print(format_tree(model, start=start, max_depth=args.max_depth, marks=marks))
    return 0


# -- specs (generate) -------------------------------------------------------------------


def load_specs(
    paths: Sequence[str], root: str | None, packages: Sequence[tuple[str, Path]] = ()
) -> list[RobotSpec]:
    """The spec files ``paths``, each with its project root (``--root``, else the nearest
    pyproject.toml above it). Paths in them may leave the root (the command line makes
    no sdist); ROS packages come from ``packages`` (``--package``), the spec's own
    ``[packages]``, then the project's hook table."""
    from ..spec import load_spec_file

    specs: list[RobotSpec] = []
    for text in paths:
        path = Path(os.path.normpath(os.path.abspath(text)))
        if not path.is_file():
            raise SpecError(
                f"{text}: spec file not found" if not path.exists() else f"{text}: is not a file"
            )
        base = Path(os.path.abspath(root)) if root is not None else project_root(path)
        specs.append(
            load_spec_file(
                path,
                root=base,
                packages=project_packages(base),
                package_overrides=relative_packages(packages, base),
                inside_root=False,
            )
        )
    seen: dict[str, RobotSpec] = {}
    for spec in specs:
        if spec.name in seen:
            raise SpecError(
                f"{spec.origin}: robot name {spec.name!r} is also the name in "
                f"{seen[spec.name].origin}; each module needs its own name"
            )
        seen[spec.name] = spec
    return specs


def _report(result: Generated) -> None:
    how = "cached" if result.cached else f"{result.seconds:.2f} s"
    variables = result.joint_names
    progress(
        f"{result.name}: {result.label}, {how}; {len(variables)} joint variable(s): "
        f"{', '.join(variables) or '(none)'}"
    )
    for message in result.warnings:
        say_warning(f"{result.label}: {message}" if result.label not in message else message)


def check_output_folder(folder: Path, shown: str) -> None:
    """The output folder must be a writable folder, or not exist yet."""
    existing = folder
    while not existing.exists():
        existing = existing.parent
    if existing == folder and not folder.is_dir():
        raise KinModelsError(f"{shown}: is not a folder; --output needs a folder")
    if not existing.is_dir():
        raise KinModelsError(f"{shown}: {existing.name} is a file, so the folder cannot be made")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise KinModelsError(f"{shown}: folder is not writable")


def cmd_generate(args: argparse.Namespace) -> int:
    from ..pipeline.generate import generate_all
    from ..pipeline.output import write_output

    folder = Path(args.output)
    check_output_folder(folder, args.output)
    specs = load_specs(args.specs, args.root, package_options(args.package))
    if args.backend is not None:
        from dataclasses import replace

        specs = [replace(spec, backend=args.backend) for spec in specs]
    if len(specs) > 1 or sys.stderr.isatty():  # a terminal sees that work has started
        names = ", ".join(spec.name for spec in specs)
        progress(f"generating {len(specs)} robot(s): {names}")
    results = generate_all(specs, cache=cache_for(args.no_cache), jobs=args.jobs, on_done=_report)
    files: dict[str, str | bytes] = {f"{result.name}.py": result.text for result in results}
    for result in results:
        if result.extension is not None:
            files[result.extension_file] = result.extension
    try:
        written = write_output(folder, files)
    except OSError as exc:
        raise KinModelsError(f"{args.output}: cannot write ({exc.strerror or exc})") from None
    for path in written:
        print(f"wrote {path}")
    return 0


# -- the cache (cache) ------------------------------------------------------------------


def _size(count: int) -> str:
    """``count`` bytes, readable: ``512 bytes``, ``12.3 kB (12345 bytes)``, ``1.4 MB (...)``."""
    if count < 1000:
        return f"{count} byte{'' if count == 1 else 's'}"
    unit, scale = ("kB", 1e3) if count < 1e6 else ("MB", 1e6)
    return f"{count / scale:.1f} {unit} ({count} bytes)"


def cmd_cache(args: argparse.Namespace) -> int:
    from ..pipeline.cache import DAYS_ENV, default_cache

    cache = default_cache()
    if cache.folder.exists() and not cache.folder.is_dir():
        raise KinModelsError(f"{cache.folder}: is not a folder; the cache needs a folder")
    if args.clear:
        held = cache.clear()
        entries = f"{held.entries} entr{'y' if held.entries == 1 else 'ies'}"
        print(f"removed {entries}, {_size(held.bytes)}, from {cache.folder}")
        return 0
    stats = cache.stats()
    if cache.max_age_days:
        pruning = (
            f"entries unused for more than {cache.max_age_days} days are removed when a build "
            f"or generate writes to the cache (set by ${DAYS_ENV}; 0 keeps them)"
        )
    else:
        pruning = f"off (${DAYS_ENV}=0): entries are kept until `{PROG} cache --clear`"
    print(f"folder:  {cache.folder}")
    print(f"entries: {stats.entries}")
    print(f"size:    {_size(stats.bytes)}")
    print(f"pruning: {pruning}")
    return 0


# -- parser --------------------------------------------------------------------------------------


class _Parser(argparse.ArgumentParser):
    """argparse that raises UsageError (one ``error:`` line, exit 1) instead of exiting 2."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{self.prog}: {message}; see `{self.prog} --help`")


def _non_negative(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text!r} is negative; give 0 or more")
    return value


def _positive(text: str) -> int:
    value = _non_negative(text)
    if value == 0:
        raise argparse.ArgumentTypeError("0 jobs; give 1 or more")
    return value


def build_parser() -> tuple[_Parser, dict[str, _Parser]]:
    parser = _Parser(
        prog=PROG,
        description="Inspect robot descriptions and generate exact, fast, numpy-only robot "
        "model modules (forward kinematics, Jacobian, gravity).",
        epilog=f"Run `{PROG} help VERB` for the options of one verb.",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="verb", metavar="VERB", parser_class=_Parser)
    verbs: dict[str, _Parser] = {}

    def verb(name: str, text: str, func: Callable[[argparse.Namespace], int]) -> _Parser:
        p = sub.add_parser(name, help=text, description=text)
        p.set_defaults(func=func)
        verbs[name] = p
        return p

    def package_option(p: _Parser) -> None:
        p.add_argument(
            "--package",
            metavar="NAME=DIR",
            action="append",
            help="folder of ROS package NAME for $(find NAME) in xacro files (repeatable; "
            "wins over `packages` tables, ROS_PACKAGE_PATH and AMENT_PREFIX_PATH)",
        )

    def loose_options(p: _Parser) -> None:
        p.add_argument(
            "--arg",
            metavar="NAME=VALUE",
            action="append",
            help="xacro argument (xacro's NAME:=VALUE; repeatable)",
        )
        package_option(p)

    path_help = (
        "a .urdf, .xacro, .xml (URDF, xacro or MJCF) or .mjcf file, or a spec .toml file (then "
        "what its model covers is marked: joint variables q0.., base, tip and frames)"
    )
    root_help = "with a spec: the project root (default: as for generate)"
    p = verb("show", "Print the joint table of a URDF, xacro or MJCF file (or a spec's).", cmd_show)
    p.add_argument("path", metavar="PATH", help=path_help)
    p.add_argument("--root", metavar="DIR", help=root_help)
    loose_options(p)

    p = verb(
        "tree", "Print the link (body) tree of a URDF, xacro or MJCF file (or a spec's).", cmd_tree
    )
    p.add_argument("path", metavar="PATH", help=path_help)
    p.add_argument(
        "--start",
        metavar="NAME",
        help="link (body) to start from; default: the root (a spec's base)",
    )
    p.add_argument("--max-depth", metavar="N", type=_non_negative, help="levels to print")
    p.add_argument("--root", metavar="DIR", help=root_help)
    loose_options(p)

    p = verb(
        "generate",
        "Write DIR/<name>.py (and its compiled extension for backend c) for each spec file; "
        "nothing is written unless all succeed.",
        cmd_generate,
    )
    p.add_argument("specs", metavar="SPEC.toml", nargs="+", help="robot spec files")
    p.add_argument("--output", "-o", metavar="DIR", required=True, help="folder to write into")
    p.add_argument(
        "--root",
        metavar="DIR",
        help="project root the spec's paths are named from (default: the nearest folder "
        "above the spec with a pyproject.toml, else the spec's folder); files outside it "
        "(or given by absolute paths) are read too",
    )
    p.add_argument("--jobs", "-j", metavar="N", type=_positive, help="worker processes")
    p.add_argument("--no-cache", action="store_true", help="do not read or fill the cache")
    package_option(p)
    p.add_argument(
        "--backend",
        choices=backend_names(),
        help="what runs the functions, for every spec (default: each spec's `backend`, else "
        f"{DEFAULT_BACKEND!r}): " + "; ".join(f"{b.name!r}: {b.help}" for b in BACKENDS.values()),
    )

    p = verb(
        "check",
        "Check a project: every spec, description and generated module, all problems at once.",
        cmd_check,
    )
    p.add_argument(
        "project",
        metavar="PROJECT_DIR",
        nargs="?",
        default=".",
        help="folder with pyproject.toml (default: the current folder)",
    )
    p.add_argument("--no-cache", action="store_true", help="do not read or fill the cache")
    package_option(p)

    p = verb(
        "cache",
        "Show the cache of generated modules (folder, entries, size); --clear empties it.",
        cmd_cache,
    )
    p.add_argument("--clear", action="store_true", help="remove every entry")

    p = verb("help", "Show the help of a verb.", lambda a: 0)
    p.add_argument("topic", metavar="VERB", nargs="?", help=f"one of: {VERBS}")
    return parser, verbs


def run(argv: Sequence[str] | None) -> int:
    parser, verbs = build_parser()
    args = parser.parse_args(argv)
    if args.verb is None:
        parser.print_help()
        return 0
    if args.verb == "help":
        if args.topic is None:
            parser.print_help()
            return 0
        if args.topic not in verbs or args.topic == "help":
            raise UsageError(f"{PROG} help: unknown verb {args.topic!r}; verbs are: {VERBS}")
        verbs[args.topic].print_help()
        return 0
    return int(args.func(args))


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (0 ok, 1 bad input, 2 our bug)."""
    try:
        return run(argv)
    except KinModelsError as exc:
        say_error(str(exc))
        return 1
    except KeyboardInterrupt:
        say_error("interrupted")
        return 130
    except BrokenPipeError:  # e.g. `hatch-kinmodels show x.urdf | head`: the reader left
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so the final flush at exit does not fail again
        return 0
    except Exception as exc:
        if os.environ.get(DEBUG_ENV):
            raise
        say_error(
            f"internal error ({type(exc).__name__}: {exc}); this is a bug in {PROG} "
            f"{__version__}: please report it; set {DEBUG_ENV}=1 to see the traceback"
        )
        return 2


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
