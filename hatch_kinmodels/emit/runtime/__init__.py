"""Runtime helpers pasted into generated modules, kept here as real, linted, tested code.

Each file is an ordinary module: its imports, then the line ``PASTE_MARK``, then the
definitions a generated module gets verbatim. :func:`helper` reads a file with
``importlib.resources`` and returns the imports it needs and the text to paste, so
the module printer imports exactly what the pasted code uses. Names a helper reads
from the generated module (``NJ``) are defined above the mark for linting only.
"""

from __future__ import annotations

import ast
import re
from dataclasses import dataclass
from functools import cache
from importlib import resources

PASTE_MARK = "# -- pasted into generated modules below this line --"


def extension_name(robot: str) -> str:
    """The extension module of robot ``robot``: ``_kinmodels_<robot>``, beside its module
    (the wrapper loads it by this name, ``extension.py``)."""
    return f"_kinmodels_{robot}"


@dataclass(frozen=True)
class Helper:
    """A runtime file's pasted text and the ``import x as _x`` lines it needs (module, alias)."""

    name: str
    imports: tuple[tuple[str, str], ...]
    text: str


@cache
def helper(name: str, package: str = __name__) -> Helper:
    """The runtime helper file ``<package>/<name>.py``, split at ``PASTE_MARK``."""
    source = resources.files(package).joinpath(f"{name}.py").read_text(encoding="utf-8")
    head, mark, text = source.partition(PASTE_MARK + "\n")
    if not mark:
        raise ValueError(f"runtime helper {name}.py has no paste mark")
    imports = []
    for node in ast.parse(head).body:
        if isinstance(node, ast.Import):
            imports += [(alias.name, alias.asname or alias.name) for alias in node.names]
    return Helper(name=name, imports=tuple(imports), text=text.strip("\n") + "\n")


_C_SECTION = re.compile(r"^/\* == section ([a-z-]+)[^\n]*== \*/\n", re.MULTILINE)
"""A C runtime file is cut into named sections by lines ``/* == section <name>: ... == */``."""


@dataclass(frozen=True)
class CHelper:
    """A C runtime file read by its sections: ``head`` (section ``includes``, the
    extension's first lines) and ``text`` (section ``runtime``, pasted after the
    extension's own ``KM_NJ``); section ``stand-ins`` is for the file alone (it defines
    what each extension defines itself, so the file compiles and lints on its own).
    ``limits`` are its fixed sizes (``#define KM_MAX_<NAME> <n>``: ``ARRAYS``, ``SHARED``,
    ``OUTPUTS``, ``DIMS``, ...), read from the text so that the printer checks a routine
    against the runtime it pastes."""

    name: str
    head: str
    text: str
    limits: tuple[tuple[str, int], ...] = ()

    def limit(self, name: str) -> int:
        """The runtime's ``KM_MAX_<name>``."""
        return dict(self.limits)[name]


_LIMIT = re.compile(r"^#define KM_MAX_([A-Z]+) (\d+)\b", re.MULTILINE)


def c_sections(source: str) -> dict[str, str]:
    """Section name -> text of a C runtime file (what precedes the first section, its
    comment, is not a section)."""
    parts = _C_SECTION.split(source)
    return dict(zip(parts[1::2], parts[2::2], strict=True))


@cache
def c_helper(name: str, package: str = __name__) -> CHelper:
    """The C runtime file ``<package>/<name>.c``: its includes and the text to paste."""
    source = resources.files(package).joinpath(f"{name}.c").read_text(encoding="utf-8")
    sections = c_sections(source)
    missing = {"includes", "runtime"} - set(sections)
    if missing:
        raise ValueError(f"runtime file {name}.c has no section {', '.join(sorted(missing))}")
    text = sections["runtime"]
    limits = tuple((m.group(1), int(m.group(2))) for m in _LIMIT.finditer(text))
    return CHelper(
        name=name, head=sections["includes"], text=text.strip("\n") + "\n", limits=limits
    )
