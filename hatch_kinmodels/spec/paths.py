"""Paths in specs: relative to the spec file (inline robots: the project root), kept as
POSIX paths relative to the project root, inside it (the command line reads files anywhere).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path, PurePosixPath
from typing import Any

from ..describe.packages import PACKAGE_NAME, Packages, merge_packages
from ..errors import SpecError
from ..options import Where, read_string, read_table
from ..paths import relative_name

__all__ = ["OUTSIDE_HINT", "display_path", "project_path", "read_packages", "source_path"]


OUTSIDE_HINT = (
    "the build hook ships every file of a model in the sdist, so copy the file (or the ROS "
    "package it belongs to, mapped with `packages`) into the project, or build with the "
    "description inside the root; `hatch-kinmodels generate` and `check` read files anywhere"
)
"""What to do about a file outside the project root, for the build hook's messages."""


def project_path(
    value: str,
    what: str,
    base_dir: Path,
    root: Path,
    origin: str,
    *,
    inside_root: bool = True,
    kind: str = "description",
) -> tuple[str, Path]:
    """``value`` (relative to ``base_dir``, or absolute where allowed) as a POSIX path
    relative to ``root`` (``..`` only when not ``inside_root``), and the absolute path.

    Inside the root is required unless ``inside_root`` is false (the command line).
    """
    absolute = os.path.isabs(value) or PurePosixPath(value.replace("\\", "/")).is_absolute()
    if absolute and inside_root:
        raise SpecError(
            f"{what} is the absolute path {value!r}; give a path relative to {origin} inside "
            f"the project root: {OUTSIDE_HINT}"
        )
    full = Path(os.path.normpath(base_dir / value))
    named = relative_name(full, root)  # through the root as given or as resolved
    try:
        if named is None:
            raise ValueError(full)
        rel = named
        full.resolve().relative_to(root.resolve())
    except ValueError:
        if inside_root:
            raise SpecError(
                f"{what} = {value!r} points outside the project root; keep the {kind} inside "
                f"the project: {OUTSIDE_HINT}"
            ) from None
        rel = Path(os.path.relpath(full, root)).as_posix()
    return rel, full


def source_path(
    value: str, what: str, base_dir: Path, root: Path, origin: str, *, inside_root: bool = True
) -> tuple[str, str]:
    """The description file ``value``: (path relative to ``root``, how messages name it).

    A file outside the root (command line only) is named by its absolute path.
    """
    rel, full = project_path(value, what, base_dir, root, origin, inside_root=inside_root)
    shown = str(full) if rel.startswith("../") else ""
    if not full.is_file():
        raise SpecError(f"{what}: file {shown or rel} does not exist")
    return rel, shown


def read_packages(
    table: Mapping[str, Any],
    where: Where,
    base_dir: Path,
    root: Path,
    origin: str,
    *,
    inside_root: bool = True,
) -> Packages:
    """A ``packages`` table: ROS package name -> folder (relative to ``base_dir``), as
    folders relative to ``root``. Folders are checked when a description uses them."""
    value = read_table(table, "packages", where)
    inner = where.sub("packages")
    out: dict[str, str] = {}
    for name in value:
        if not PACKAGE_NAME.match(name):
            raise SpecError(
                f"{inner.option(name)}: {name!r} is not a ROS package name (letters, digits, "
                "`_`, `-` and `.`)"
            )
        text = read_string(value, name, inner)
        out[name], _ = project_path(
            text,
            inner.option(name),
            base_dir,
            root,
            origin,
            inside_root=inside_root,
            kind="package folder",
        )
    return merge_packages(out)


def display_path(path: Path, root: Path) -> str:
    """``path`` relative to ``root`` (POSIX) when inside it, else its file name only."""
    rel = relative_name(path, root)
    return path.name if rel is None else rel
