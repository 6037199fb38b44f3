"""xacro descriptions: a ``urdf`` path ending in ``.xacro``, expanded by xacro, read as URDF.

The ``xacro`` package (PyPI, ``xacro>=2.1,<2.2``; the version range whose internals this
module was written against) expands the file with the spec's ``[xacro] args``
(xacro's ``name:=value``); the expanded document is read by the URDF loader. Around
each expansion, in one process one expansion at a time, this module replaces the few
functions of xacro through which everything it reads passes, and puts every one back
afterwards:

- ``xacro.parse`` (the main file and each ``<xacro:include>``) and the ``open`` that
  ``xacro.load_yaml`` calls: each file passes the hostile-XML guard (XML) or the size
  and alias checks (YAML) before xacro parses it, and is recorded with the sha256 of
  exactly the bytes xacro was given. Those files are the model's inputs (``SOURCES``,
  manifest, cache key, sdist): they come from what xacro opened, never from scanning
  the files, since include and YAML paths are often computed (``$(arg ur_type)``).
- ``$(find NAME)`` resolves through :mod:`.packages` (the ``packages`` mapping, then
  ``ROS_PACKAGE_PATH`` and ``AMENT_PREFIX_PATH``); PyPI xacro would ask
  ``ament_index_python``, which PyPI does not have. The packages used are recorded.
- xacro's module state (``all_includes``, the substitution arguments, the file and
  macro stacks, its global symbol table, PyYAML's loader tags) is fresh for each
  expansion, so no two robots share any of it, whether they generate in one process
  (``--jobs 1``) or in forked workers.

What a description may compute is what xacro means to allow, enforced where xacro
itself does not (xacro 2.1's ``${...}`` sandbox can be left through generator frames
or ``vars()``, and ``$(eval ...)`` runs with Python's full builtins, ``open`` and
``exec`` included): every ``${...}`` and ``$(eval ...)`` expression is parsed first and
refused if it names an attribute starting with ``_``, a frame, code or generator
internal (``gi_frame``, ``f_globals``, ...), ``vars``, ``getattr`` and the like;
``$(eval ...)`` then runs with xacro's own short list of builtins. ``$(env)``,
``$(optenv)`` and ``$(cwd)`` are refused: a model must not depend on the machine that
builds it (give the value as an argument instead). The expansion is bounded
(``MAX_FILES`` file reads, ``MAX_STEPS`` macro and block expansions, ``MAX_NODES``
inserted nodes; Python's recursion limit for an include or macro that calls itself), so
a description that expands endlessly stops with one line.

xacro's warnings become KinModelsWarnings; every failure is one DescriptionError line
naming the main file, the file where it happened and, for an argument that is not
set, the argument.
"""

from __future__ import annotations

import ast
import hashlib
import io
import os
import tempfile
import threading
import warnings
from collections import OrderedDict
from collections.abc import Callable, Iterator, Mapping
from contextlib import ExitStack, contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import DescriptionError, KinModelsError, KinModelsWarning, SpecError
from ..model import RobotModel, floats
from ..options import Where, check_keys, describe_type, read_table
from .base import Description, Reading, Reference
from .packages import Packages, find_package, search_path_text
from .urdf import URDFFormat, load_urdf_bytes, urdf_for_mujoco
from .xml import MAX_XML_BYTES, check_xml_bytes, read_file_bytes, read_xml_bytes

REQUIREMENT = "xacro>=2.1,<2.2"
"""The xacro versions this module is written against (2.1.0 and 2.1.1 share the internals
it replaces); ``dependencies()`` adds it for a wheel build with a xacro robot."""
INSTALL_HINT = 'pip install "hatch-kinmodels[xacro]" (or pip install "xacro>=2.1,<2.2")'

XACRO_KEYS: tuple[str, ...] = ("args",)
MAX_FILES = 1000
"""Most file reads (includes and YAML files, repeats counted) in one expansion."""
MAX_STEPS = 10_000
"""Most macro calls, block insertions and other node replacements in one expansion (real
descriptions make tens to hundreds; xacro's time grows with the square of this for
expansions that pile up siblings: 10 000 take about 5 s)."""
MAX_NODES = 500_000
"""Most XML nodes all replacements together may insert (nested ones counted at each level;
real descriptions expand to hundreds or thousands)."""
MAX_YAML_NODES = 1_000_000
"""Largest YAML document, counted with every alias expanded (a "YAML bomb" is refused)."""
MEMO_SIZE = 64

BLOCKED_NAMES = frozenset(
    {
        "vars",
        "getattr",
        "setattr",
        "delattr",
        "globals",
        "locals",
        "eval",
        "exec",
        "compile",
        "open",
        "breakpoint",
        "input",
        "help",
        "dir",
        "memoryview",
    }
)
"""Names an expression may not use (most are not defined in xacro's symbols anyway)."""
BLOCKED_ATTRIBUTES = frozenset(
    {
        "vars",
        "gi_frame",
        "gi_code",
        "gi_yieldfrom",
        "cr_frame",
        "cr_code",
        "cr_await",
        "cr_origin",
        "ag_frame",
        "ag_code",
        "ag_await",
        "tb_frame",
        "tb_next",
        "f_back",
        "f_globals",
        "f_locals",
        "f_builtins",
        "f_code",
    }
)
"""Attributes that lead from a value to frames, code or namespaces (besides ``_...``)."""
EVAL_BUILTINS = ("list", "dict", "map", "str", "float", "int")
"""The builtins xacro's ``$(eval ...)`` means to offer (``substitution_args._eval_dict``)."""

_LOCK = threading.Lock()
"""One expansion at a time in a process: xacro's state is module-level."""


# -- the spec's options ------------------------------------------------------------------


@dataclass(frozen=True)
class XacroOptions:
    """A xacro description's options: its arguments and the ROS packages it may find.

    ``args`` are (name, value) as xacro's ``name:=value`` strings, sorted; ``packages``
    the merged ``packages`` mapping (command line over spec over hook table).
    """

    args: tuple[tuple[str, str], ...] = ()
    packages: Packages = ()


def read_xacro_args(table: Mapping[str, Any], where: Where) -> tuple[tuple[str, str], ...]:
    """The validated ``[xacro]`` table of a robot: ``args = { name = value }``.

    Values may be strings, integers, finite numbers or booleans; they become the
    strings xacro would get on its command line (``true``/``false``, ``repr`` of a float).
    """
    xacro = read_table(table, "xacro", where)
    inner = where.sub("xacro")
    check_keys(xacro, XACRO_KEYS, inner)
    if "args" not in xacro:
        return ()
    args = read_table(xacro, "args", inner)
    out: dict[str, str] = {}
    for name, value in args.items():
        what = inner.sub("args").option(name)
        if not name.strip() or any(c.isspace() for c in name) or "$" in name:
            raise SpecError(f"{what}: {name!r} is not an argument name")
        out[name] = arg_text(value, what)
    return tuple(sorted(out.items()))


def arg_text(value: object, what: str) -> str:
    """A TOML value as the text xacro gets for ``name:=value``."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if value != value or value in (float("inf"), float("-inf")):
            raise SpecError(f"{what} must be a finite number, not {value!r}")
        return repr(value)
    if isinstance(value, str):
        return value
    raise SpecError(f"{what} must be a string, number or boolean, not {describe_type(value)}")


# -- the expansion -----------------------------------------------------------------------


@dataclass(frozen=True)
class Expansion:
    """What one expansion produced and read.

    ``document`` is the expanded URDF (UTF-8); ``inputs`` every file xacro read
    (absolute, normalised, first read first, the main file first) with the sha256 of
    the bytes it was given; ``packages`` the ROS packages ``$(find)`` resolved, with
    their folders; ``globs`` the include patterns xacro expanded and what they matched;
    ``warnings`` xacro's messages.
    """

    document: bytes
    inputs: tuple[tuple[Path, str], ...]
    packages: tuple[tuple[str, Path], ...]
    globs: tuple[tuple[str, tuple[str, ...]], ...] = ()
    warnings: tuple[str, ...] = ()

    def is_current(self, options: XacroOptions, root: Path) -> bool:
        """Whether expanding again would read the same: same files, packages and globs."""
        import glob

        for path, sha in self.inputs:
            try:
                if hashlib.sha256(path.read_bytes()).hexdigest() != sha:
                    return False
            except OSError:
                return False
        try:
            for name, folder in self.packages:
                if find_package(name, options.packages, root) != folder:
                    return False
        except DescriptionError:
            return False
        return all(tuple(sorted(glob.glob(p))) == found for p, found in self.globs)


_MEMO: OrderedDict[tuple[str, str, XacroOptions], Expansion] = OrderedDict()
"""Expansions of this process, reused while every file they read is unchanged: the
inputs (for the cache key), the model and the canonical spec then come from one
expansion."""


def expand(description: Description) -> Expansion:
    """The expansion of a xacro description, reused while its inputs are unchanged.

    Warnings of the expansion are raised on every call (callers collect them once).
    """
    options = description.options if isinstance(description.options, XacroOptions) else None
    options = options or XacroOptions()
    assert description.file is not None, "a xacro description is a file"
    main = Path(os.path.normpath(description.file))
    key = (str(description.root), str(main), options)
    with _LOCK:
        result = _MEMO.get(key)
        if result is None or not result.is_current(options, description.root):
            result = _Expansion(main, description.shown, description.root, options).run()
            _MEMO[key] = result
            while len(_MEMO) > MEMO_SIZE:
                _MEMO.popitem(last=False)
        _MEMO.move_to_end(key)
    for message in result.warnings:
        warnings.warn(message, KinModelsWarning, stacklevel=2)
    return result


def import_xacro(shown: str) -> Any:
    """The xacro package; KinModelsError saying what to install when it is missing."""
    try:
        import xacro
    except ImportError:
        raise KinModelsError(
            f"{shown}: a .xacro description needs the xacro package, which is not "
            f"installed; {INSTALL_HINT}"
        ) from None
    return xacro


_REPLACED = {
    "xacro": (
        "parse",
        "safe_eval",
        "eval_extension",
        "replace_node",
        "print_location",
        "message",
        "glob",
        "all_includes",
        "substitution_args_context",
        "_global_symbols",
        "create_global_symbols",
        "init_stacks",
        "process_doc",
        "XacroException",
        "verbosity",
    ),
    "substitution_args": (
        "_eval",
        "_eval_find",
        "_eval_env",
        "_eval_optenv",
        "_eval_arg",
        "_DictWrapper",
        "ArgException",
    ),
    "color": ("message",),
}
"""Everything of xacro this module uses or replaces: a xacro without one is not supported."""


class _Args(dict):  # type: ignore[type-arg]
    """The substitution arguments, remembering every name xacro looked up or declared."""

    def __init__(self, items: Mapping[str, str]) -> None:
        super().__init__(items)
        self.seen: set[str] = set()

    def __getitem__(self, key: str) -> str:
        self.seen.add(key)
        return super().__getitem__(key)

    def __contains__(self, key: object) -> bool:
        if isinstance(key, str):
            self.seen.add(key)
        return super().__contains__(key)

    def get(self, key: str, default: Any = None) -> Any:
        self.seen.add(key)
        return super().get(key, default)


class _Missing(FileNotFoundError):
    """The missing file of an include (xacro skips an optional one on an OSError); it says
    nothing itself, the message names the file."""

    def __str__(self) -> str:
        return ""


class _NamedText(io.StringIO):
    """A YAML file's text for xacro, named so PyYAML's messages name the file."""

    def __init__(self, text: str, name: str) -> None:
        super().__init__(text)
        self.name = name


class _Expansion:
    """One run of xacro on one file, with xacro's readers replaced (see the module doc)."""

    def __init__(self, main: Path, shown: str, root: Path, options: XacroOptions) -> None:
        self.main = main
        self.shown = shown
        self.root = root
        self.options = options
        self.inputs: dict[Path, str] = {}
        self.packages: dict[str, Path] = {}
        self.globs: dict[str, tuple[str, ...]] = {}
        self.messages: list[str] = []
        self.reads = 0
        self.steps = 0
        self.nodes = 0
        self.args = _Args(dict(options.args))

    # -- naming files ----------------------------------------------------------------
    def name_of(self, path: str | os.PathLike[str] | None) -> str:
        """A file as messages name it: root-relative, ``package://``, else absolute."""
        if not path:
            return self.shown
        full = Path(os.path.normpath(os.path.abspath(path)))
        if full == self.main:
            return self.shown
        try:
            return full.relative_to(self.root).as_posix()
        except ValueError:
            pass
        for name, folder in self.packages.items():
            try:
                return f"package://{name}/{full.relative_to(folder).as_posix()}"
            except ValueError:
                continue
        return str(full)

    def current(self) -> str:
        """The file xacro is working on (an include's name, else the main file)."""
        stack = getattr(self.xacro, "filestack", None) or [None]
        return self.name_of(stack[-1])

    def fail(self, message: str, file: str | None = None) -> DescriptionError:
        where = self.current() if file is None else file
        prefix = self.shown if where == self.shown else f"{self.shown}: in {where}"
        return DescriptionError(f"{prefix}: {' '.join(message.split())}")

    # -- reading -----------------------------------------------------------------------
    def _count_read(self, path: Path) -> None:
        self.reads += 1
        if self.reads > MAX_FILES:
            raise self.fail(
                f"xacro read more than {MAX_FILES} files (an include that includes itself?); "
                "refused"
            )

    def _record(self, path: Path, data: bytes) -> None:
        sha = hashlib.sha256(data).hexdigest()
        if self.inputs.setdefault(path, sha) != sha:
            raise self.fail(f"{self.name_of(path)} changed while xacro was reading it")

    def parse(self, inp: Any, filename: str | None = None) -> Any:
        """xacro's ``parse``: a file through the XML guard, recorded; other input as xacro."""
        import xml.dom.minidom
        from xml.parsers.expat import ExpatError

        if inp is not None:
            return self.original["parse"](inp, filename)
        assert filename is not None
        path = Path(os.path.normpath(os.path.join(self.xacro.root_dir, filename)))
        shown = self.name_of(path)
        if not path.is_file():  # as xacro: an optional include may be missing
            self.xacro.filestack.pop()
            raise self.xacro.XacroException(f"file {shown} does not exist", exc=_Missing())
        self._count_read(path)
        data = read_xml_bytes(path, shown)
        self._record(path, data)
        try:
            return xml.dom.minidom.parseString(data)
        except ExpatError as exc:
            raise DescriptionError(
                f"{shown}: line {exc.lineno}: XML does not parse: "
                f"{' '.join(str(exc).split(':')[0].split())}"
            ) from None

    def open(self, file: Any, mode: str = "r", *args: Any, **kwargs: Any) -> io.StringIO:
        """The ``open`` of ``xacro.load_yaml``: a YAML file, checked and recorded."""
        path = Path(os.path.normpath(os.path.abspath(os.fspath(file))))
        shown = self.name_of(path)
        if any(c in mode for c in "wax+"):
            raise self.fail(f"xacro tried to open {shown} for writing; refused")
        if not path.is_file():
            raise self.fail(f"xacro.load_yaml: file {shown} does not exist")
        self._count_read(path)
        data = read_file_bytes(path, shown)
        text = decode_text(data, shown)
        check_yaml(text, shown)
        self._record(path, data)
        return _NamedText(text, shown)

    def find(self, name: str) -> str:
        """``$(find NAME)``: the package's folder, from the mapping or the environment."""
        try:
            folder = find_package(name, self.options.packages, self.root)
        except DescriptionError as exc:
            raise self.fail(f"$(find {name}): {exc}") from None
        if folder is None:
            raise self.fail(
                f"$(find {name}): ROS package {name!r} is not known; map it to its folder "
                f'in the spec\'s [packages] table ({name} = "path/to/{name}"), in the '
                f"build hook's `packages` table or with --package {name}=DIR (searched: "
                f"the packages given, {search_path_text()})"
            )
        self.packages.setdefault(name, folder)
        return str(folder)

    def glob(self, pattern: str) -> list[str]:
        import glob

        found = sorted(glob.glob(pattern))
        self.globs[pattern] = tuple(found)
        return found

    # -- evaluating ------------------------------------------------------------------------
    def safe_eval(self, expr: str, globals: Any, locals: Any = None) -> Any:
        """xacro's ``safe_eval`` after :func:`check_expression`."""
        check_expression(expr, self.fail)
        return self.original["safe_eval"](expr, globals, locals)

    def eval_subst(self, s: str, context: dict[str, Any]) -> str:
        """``$(eval ...)`` as xacro means it: its functions, six builtins, nothing else."""
        subst = self.subst
        if "__" in s:
            raise subst.SubstitutionException(
                "$(eval ...) may not contain double underscore expressions"
            )
        check_expression(s, self.fail)
        args = context.setdefault("arg", {})

        def arg(name: str) -> Any:
            return subst.convert_value(subst._eval_arg(name, args=args), "auto")

        def dirname() -> str:
            return subst._eval_dirname(context.get("filename"))

        import math

        functions: dict[str, Any] = {"arg": arg, "dirname": dirname}
        functions.update({k: v for k, v in math.__dict__.items() if not k.startswith("_")})
        functions.update(floats.MATH_FUNCTIONS)  # the same bits on every machine
        functions.update(
            {
                "true": True,
                "false": False,
                "True": True,
                "False": False,
                "env": self.env,
                "optenv": self.env,
                "find": self.find,
            }
        )
        import builtins as python

        builtins = {name: getattr(python, name) for name in EVAL_BUILTINS}
        code = compile(s.strip(), "<eval>", "eval")
        return str(eval(code, {"__builtins__": builtins}, subst._DictWrapper(args, functions)))

    def env(self, name: str, default: str | None = None) -> str:
        raise self.fail(
            f"$(env {name}) / $(optenv {name}) reads an environment variable, so the model "
            "would depend on the machine that builds it; give the value as an xacro argument "
            f'instead ([xacro] args = {{ {name.lower()} = "..." }} and $(arg {name.lower()}))'
        )

    def eval_extension(self, s: str) -> Any:
        if s.strip() == "$(cwd)":
            raise self.fail(
                "$(cwd) is the folder the build runs in, so the model would depend on it; "
                "use $(dirname) or a path relative to the file"
            )
        return self.original["eval_extension"](s)

    def replace_node(self, node: Any, by: Any = None, content_only: bool = False) -> Any:
        """xacro's ``replace_node``, counted: every macro call, block and conditional."""
        self.steps += 1
        todo = [] if by is None else list(by) if isinstance(by, list) else [by]
        while todo and self.nodes <= MAX_NODES:
            item = todo.pop()
            self.nodes += 1
            todo.extend(item.childNodes or ())
        if self.steps > MAX_STEPS or self.nodes > MAX_NODES:
            raise self.fail(
                f"xacro expanded more than {MAX_STEPS} macros, blocks and conditionals or "
                f"{MAX_NODES} nodes (a macro that calls itself, or an expansion that doubles "
                "at each level?); refused"
            )
        return self.original["replace_node"](node, by=by, content_only=content_only)

    def message(self, msg: Any, *args: Any, **kwargs: Any) -> None:
        """xacro's message printer: its warnings are kept, to be raised as warnings."""
        text = " ".join(" ".join(str(m) for m in (msg, *args)).split())
        if text and text not in self.messages:
            self.messages.append(text)

    # -- running -------------------------------------------------------------------------
    @contextmanager
    def patched(self) -> Iterator[None]:
        """xacro with this expansion's readers, state and checks; everything restored after."""
        import yaml

        xacro = import_xacro(self.shown)
        from xacro import color, substitution_args

        modules = {"xacro": xacro, "substitution_args": substitution_args, "color": color}
        missing = [
            f"{module}.{name}"
            for module, names in _REPLACED.items()
            for name in names
            if not hasattr(modules[module], name)
        ]
        if missing:
            version = getattr(xacro, "__version__", "") or _version("xacro")
            raise KinModelsError(
                f"{self.shown}: xacro {version} is not supported (it lacks "
                f"{', '.join(missing)}); install {REQUIREMENT}"
            )
        self.xacro, self.subst = xacro, substitution_args
        self.original = {
            "parse": xacro.parse,
            "safe_eval": xacro.safe_eval,
            "eval_extension": xacro.eval_extension,
            "replace_node": xacro.replace_node,
        }
        shim = type("glob", (), {"glob": staticmethod(self.glob)})
        loader_tags = yaml.SafeLoader.__dict__.get("yaml_constructors")
        with ExitStack() as stack:

            def put(module: Any, name: str, value: Any) -> None:
                had = name in vars(module)
                old = vars(module).get(name)
                setattr(module, name, value)
                stack.callback(
                    (lambda: setattr(module, name, old)) if had else (lambda: delattr(module, name))
                )

            put(xacro, "parse", self.parse)
            put(xacro, "open", self.open)
            put(xacro, "safe_eval", self.safe_eval)
            put(xacro, "eval_extension", self.eval_extension)
            put(xacro, "replace_node", self.replace_node)
            put(xacro, "print_location", lambda *a, **k: None)
            put(xacro, "message", self.message)
            put(color, "message", self.message)
            put(xacro, "glob", shim)
            put(xacro, "all_includes", [])
            put(xacro, "substitution_args_context", {})
            put(xacro, "filestack", None)
            put(xacro, "macrostack", None)
            put(xacro, "verbosity", 1)
            put(substitution_args, "_eval", self.eval_subst)
            put(substitution_args, "_eval_find", self.find)
            put(substitution_args, "_eval_env", self.env)
            put(substitution_args, "_eval_optenv", self.env)
            # a fresh symbol table: an expression can change its namespaces (math.update)
            put(xacro, "_global_symbols", xacro.create_global_symbols())

            def restore_tags() -> None:
                if loader_tags is not None:
                    yaml.SafeLoader.yaml_constructors = loader_tags
                elif "yaml_constructors" in vars(yaml.SafeLoader):
                    delattr(yaml.SafeLoader, "yaml_constructors")

            if loader_tags is not None:
                yaml.SafeLoader.yaml_constructors = dict(loader_tags)
            stack.callback(restore_tags)
            yield

    def run(self) -> Expansion:
        with self.patched():
            try:
                # process_file without its banner, which names the main file's absolute path
                self.xacro.init_stacks(str(self.main))
                doc = self.xacro.parse(None, str(self.main))
                self.xacro.process_doc(doc, mappings=self.args, verbosity=1)
                document = doc.toxml(encoding="utf-8")
            except KinModelsError as exc:
                raise self.named(exc) from None
            except RecursionError:
                raise self.fail(
                    "xacro recursed too deep (a macro or include that calls itself?)"
                ) from None
            except Exception as exc:
                raise self.error(exc) from None
            included = [Path(os.path.normpath(p)) for p in self.xacro.all_includes]
        for path in included:  # what xacro says it read; every one was opened above
            if path.is_file() and path not in self.inputs:  # pragma: no cover - defensive
                self.inputs[path] = hashlib.sha256(path.read_bytes()).hexdigest()
        if len(document) > MAX_XML_BYTES:
            raise self.fail(f"the expanded document is larger than {MAX_XML_BYTES} bytes")
        check_xml_bytes(document, self.shown)
        unused = sorted(set(dict(self.options.args)) - self.args.seen)
        messages = [f"{self.shown}: xacro: {m}" for m in self.messages]
        if unused:
            read = sorted(self.args.seen) or ["none"]
            messages.append(
                f"{self.shown}: xacro argument(s) {', '.join(unused)} given but never read by "
                f"the description (it reads: {', '.join(read)})"
            )
        inputs = sorted(self.inputs.items(), key=lambda item: item[0] != self.main)
        return Expansion(
            document=document,
            inputs=tuple(inputs),
            packages=tuple(self.packages.items()),
            globs=tuple(self.globs.items()),
            warnings=tuple(messages),
        )

    def named(self, exc: KinModelsError) -> KinModelsError:
        """``exc`` with the main file in front, unless it names it already."""
        text = str(exc)
        if text.startswith(self.shown):
            return exc
        return type(exc)(f"{self.shown}: {text}")

    def error(self, exc: BaseException) -> KinModelsError:
        """One line for an exception out of xacro: ours as it is, xacro's with the file."""
        chain = list(_chain(exc))
        for item in chain:
            if isinstance(item, KinModelsError):
                return self.named(item)
        for item in chain:
            if isinstance(item, self.subst.ArgException) or (
                isinstance(item, KeyError) and "xacro.arg" in str(exc)
            ):
                name = str(item.args[0]) if item.args else str(item)
                return self.fail(
                    f"xacro argument {name!r} is not set ($(arg {name})); give it in the "
                    f'spec\'s [xacro] table, args = {{ {name} = "..." }} (on the command '
                    f"line: --arg {name}=VALUE); an argument read before the <xacro:arg> "
                    f'that declares its default, as in <robot name="$(arg {name})">, must '
                    "always be given"
                )
        text = str(exc) or type(exc).__name__
        macros = getattr(self.xacro, "macrostack", None) or []
        if macros:
            text += f" (in macro {macros[-1].body.getAttribute('name')!r})"
        return self.fail(f"xacro: {text}")


def _chain(exc: BaseException) -> Iterator[BaseException]:
    """``exc``, what it wraps (xacro's ``.exc``) and its causes, each once."""
    seen: set[int] = set()
    todo: list[BaseException | None] = [exc]
    while todo:
        item = todo.pop(0)
        if item is None or id(item) in seen:
            continue
        seen.add(id(item))
        yield item
        inner = getattr(item, "exc", None)
        todo += [inner if isinstance(inner, BaseException) else None]
        todo += [item.__cause__, item.__context__]


def _version(dist: str) -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(dist)
    except PackageNotFoundError:  # pragma: no cover
        return "(unknown version)"


# -- checks ------------------------------------------------------------------------------


def check_expression(text: str, fail: Callable[[str], Exception]) -> None:
    """Refuse an expression that reaches beyond values: see the module docstring.

    A text that does not parse is left to xacro, which reports it.
    """
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except (SyntaxError, ValueError):
        return
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and (
            node.attr.startswith("_") or node.attr in BLOCKED_ATTRIBUTES
        ):
            what = f"attribute `{node.attr}`"
        elif isinstance(node, ast.Name) and (node.id.startswith("__") or node.id in BLOCKED_NAMES):
            what = f"name `{node.id}`"
        else:
            continue
        shown = " ".join(text.split())
        raise fail(
            f"expression `{shown[:120]}` uses the {what}, which a description may not use: "
            "it reaches beyond values (files, frames, Python internals); refused"
        )


def decode_text(data: bytes, shown: str) -> str:
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise DescriptionError(
            f"{shown}: is not UTF-8 text ({exc.reason} at byte {exc.start})"
        ) from None


def check_yaml(text: str, shown: str) -> None:
    """Refuse a YAML document whose aliases make it huge, or that refers to itself.

    The document is composed (no values constructed) and its size counted with every
    alias expanded, each node counted once per path that reaches it.
    """
    import yaml

    try:
        nodes = list(yaml.compose_all(text, Loader=yaml.SafeLoader))
    except yaml.YAMLError as exc:
        detail = " ".join(str(exc).split())
        raise DescriptionError(f"{shown}: YAML does not parse: {detail}") from None
    sizes: dict[int, int] = {}
    busy: set[int] = set()

    def size(node: Any) -> int:
        key = id(node)
        if key in sizes:
            return sizes[key]
        if key in busy:
            raise DescriptionError(f"{shown}: YAML refers to itself through an alias; refused")
        busy.add(key)
        total = 1
        if isinstance(node, yaml.SequenceNode):
            total += sum(size(child) for child in node.value)
        elif isinstance(node, yaml.MappingNode):
            total += sum(size(k) + size(v) for k, v in node.value)
        busy.discard(key)
        sizes[key] = total
        if total > MAX_YAML_NODES:
            raise DescriptionError(
                f"{shown}: YAML expands to more than {MAX_YAML_NODES} values through its "
                "aliases; refused"
            )
        return total

    for node in nodes:
        size(node)


# -- the format ----------------------------------------------------------------------------


class XacroFormat(URDFFormat):
    """A ``urdf`` path ending in ``.xacro``: expanded by xacro, then read as URDF."""

    name = "xacro"
    title = "xacro"
    suffixes = (".xacro",)
    root_tag = None
    requirements = (REQUIREMENT, "PyYAML>=5.1")
    output_dependencies = ("xacro", "PyYAML")  # PyYAML reads the files load_yaml() opens
    option_keys = ("xacro",)
    uses_packages = True
    option_rows = (
        (
            "`[xacro]` `args`",
            "table of strings, numbers, booleans",
            "`{}`",
            "xacro's `name:=value` arguments (`true`/`false`, numbers as written); only for "
            "`.xacro`",
        ),
        (
            "`[packages]`",
            "table of paths",
            "`{}`",
            "ROS packages for `$(find NAME)`: name -> folder, relative to the spec; only for "
            "`.xacro`",
        ),
    )

    def from_file(
        self,
        path: str,
        root: Path,
        *,
        table: Mapping[str, Any] | None = None,
        where: Where | None = None,
        packages: Packages = (),
        shown: str = "",
    ) -> Description:
        args: tuple[tuple[str, str], ...] = ()
        if table is not None and "xacro" in table:
            args = read_xacro_args(table, where or Where(path))
        options = XacroOptions(args=args, packages=tuple(sorted(packages)))
        return Description(self.name, path, root, options=options, shown=shown)

    def load(self, description: Description, *, name: str = "robot") -> RobotModel:
        return load_urdf_bytes(expand(description).document, source=description.shown)

    def read(self, description: Description) -> Reading:
        """One expansion gives the inputs (with the sha256 of the bytes xacro read), the
        canonical entries (the packages it used) and the model."""
        expansion = expand(description)
        return Reading(
            inputs=expansion.inputs,
            canonical=self._canonical(description, expansion),
            loader=lambda name: load_urdf_bytes(expansion.document, source=description.shown),
        )

    def input_files(self, description: Description) -> tuple[Path, ...]:
        return tuple(path for path, _ in expand(description).inputs)

    def input_label(self, description: Description, path: Path) -> str:
        for name, folder in expand(description).packages:
            try:
                return f"package://{name}/{Path(path).relative_to(folder).as_posix()}"
            except ValueError:
                continue
        return Path(path).name

    def canonical(self, description: Description) -> dict[str, Any]:
        """The path, the arguments given and each package used with its folder (relative to
        the project root, ``..`` when outside it)."""
        return self._canonical(description, expand(description))

    def _canonical(self, description: Description, expansion: Expansion) -> dict[str, Any]:
        out: dict[str, Any] = {self.key: description.path}
        options = description.options
        if isinstance(options, XacroOptions) and options.args:
            out["xacro"] = {"args": dict(options.args)}
        used = expansion.packages
        if used:
            out["packages"] = {
                name: Path(os.path.relpath(folder, description.root)).as_posix()
                for name, folder in used
            }
        return out

    def reference(self, description: Description) -> Reference:
        """MuJoCo's compiled model of the same description."""
        return Reference("mujoco", "MuJoCo", model=self.mujoco_model(description))

    def mujoco_model(self, description: Description) -> Any:
        import mujoco

        with tempfile.TemporaryDirectory(prefix="hatch-kinmodels-xacro-") as folder:
            expanded = Path(folder) / "expanded.urdf"
            expanded.write_bytes(expand(description).document)
            out = Path(folder) / "mujoco"
            out.mkdir()
            return mujoco.MjModel.from_xml_path(str(urdf_for_mujoco(expanded, out)))


XACRO = XacroFormat()
