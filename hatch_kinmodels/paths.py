"""How messages and ``SOURCES`` name a file: relative to the project root, by path.

One rule, in one place: a file is inside the root when its normalised path has the
root's path components in front (the root as given or with its symlinks resolved), never
when its name merely starts with the root's characters: ``/p/proj_other/x.urdf`` is not
inside ``/p/proj``.
"""

from __future__ import annotations

import os
import re
from pathlib import Path, PurePosixPath

__all__ = ["posix_below", "relative_name", "relative_names_in"]

_PATH_CHARS = r"[^\s'\"`,;:()\[\]{}<>]"
"""Characters that continue a path written in a message (not a quote, space or bracket)."""


def _roots(root: Path) -> list[Path]:
    """The root as given and resolved (through symlinks), each once."""
    given = Path(os.path.normpath(os.path.abspath(root)))
    return list(dict.fromkeys((given, given.resolve())))


def relative_name(path: str | os.PathLike[str], root: str | os.PathLike[str]) -> str | None:
    """``path`` as a POSIX path relative to ``root`` when it lies inside it, else None.

    Both are normalised first (``a/../b``); ``root`` itself is ``"."``. Symlinks: a path
    written through the root's resolved form (``/real/proj`` for a symlink ``/link/proj``)
    is inside, and so is one through a symlink to the root (then named by where it
    leads); a path that lies inside as written is named as written.
    """
    full = Path(os.path.normpath(os.path.abspath(path)))
    roots = _roots(Path(root))
    for candidate, bases in ((full, roots), (full.resolve(), roots[-1:])):
        for base in bases:
            try:
                return candidate.relative_to(base).as_posix()
            except ValueError:
                continue
    return None


def posix_below(path: str, folder: str) -> str | None:
    """The POSIX ``path`` relative to the POSIX ``folder`` when it lies inside it (``""``
    is the top, ``"."`` the folder itself), else None: ``pkgx/models`` is not below ``pkg``.
    For paths inside a wheel or a source tree, which name no real folder yet."""
    try:
        return PurePosixPath(path).relative_to(PurePosixPath(folder)).as_posix()
    except ValueError:
        return None


def relative_names_in(message: str, root: str | os.PathLike[str]) -> str:
    """``message`` with every absolute path inside ``root`` written relative to it.

    MuJoCo and xacro name files by absolute path; messages name them from the project
    root. A path outside the root (a sibling ``proj_other`` of ``proj``, or one that
    leaves it with ``..``) is left as written.
    """
    for base in sorted(_roots(Path(root)), key=lambda p: -len(str(p))):
        pattern = re.compile(re.escape(str(base)) + rf"(?:[/\\]{_PATH_CHARS}*)?(?!{_PATH_CHARS})")
        message = pattern.sub(lambda m, base=base: _shorter(m.group(0), base), message)
    return message


def _shorter(path: str, root: Path) -> str:
    """``path`` relative to ``root`` when inside it, else as written."""
    rel = relative_name(path, root)
    return path if rel is None else rel
