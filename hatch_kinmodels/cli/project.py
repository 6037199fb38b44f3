"""What the command line's verbs share: their option values (``--package``, ``--arg``)
and the project they run in (its root, its hook table and ROS packages). Both
``commands`` and ``check`` import it; it imports neither, so the two never import each
other."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..errors import KinModelsError


class UsageError(KinModelsError):
    """The command line itself is wrong (unknown verb, missing argument)."""


def package_options(values: Sequence[str] | None) -> list[tuple[str, Path]]:
    """``--package NAME=DIR`` values as (name, absolute folder); UsageError when malformed."""
    from ..describe.packages import PACKAGE_NAME

    out: dict[str, Path] = {}
    for text in values or ():
        name, sep, folder = text.partition("=")
        if not sep or not PACKAGE_NAME.match(name) or not folder:
            raise UsageError(
                f"--package {text!r}: give NAME=DIR, a ROS package name and its folder"
            )
        out[name] = Path(os.path.normpath(os.path.abspath(folder)))
    return list(out.items())


def relative_packages(packages: Sequence[tuple[str, Path]], root: Path) -> tuple:
    """``packages`` with folders relative to ``root`` (POSIX, ``..`` where outside)."""
    return tuple(sorted((n, Path(os.path.relpath(f, root)).as_posix()) for n, f in packages))


def arg_options(values: Sequence[str] | None) -> dict[str, str]:
    """``--arg NAME=VALUE`` values (xacro arguments); UsageError when malformed."""
    out: dict[str, str] = {}
    for text in values or ():
        name, sep, value = text.partition("=")
        if not sep or not name.strip() or any(c.isspace() for c in name):
            raise UsageError(f"--arg {text!r}: give NAME=VALUE, a xacro argument and its value")
        out[name] = value
    return out


def project_root(spec_path: Path) -> Path:
    """The nearest folder at or above the spec's that holds pyproject.toml, else the spec's.

    Names in modules are relative to this root, so the CLI writes the same bytes as the
    build hook, whatever the working folder or the spelling of the spec path.
    """
    folder = spec_path.parent
    for candidate in (folder, *folder.parents):
        if (candidate / "pyproject.toml").is_file():
            return candidate
    return folder


def project_packages(root: Path) -> tuple:
    """The ``packages`` of the project's kinmodels hook table (``()`` when there is none),
    so that ``generate`` resolves ROS packages as the build does."""
    from ..spec import hook_packages

    pyproject = root / "pyproject.toml"
    if not pyproject.is_file():
        return ()
    from ..options import read_toml

    table = hook_table(read_toml(pyproject, "pyproject.toml"))
    return () if table is None else hook_packages(table, root)


def _table_at(data: Any, *keys: str) -> Any:
    """``data[k1][k2]...``, or None where a level is missing or not a table."""
    for key in keys:
        if not isinstance(data, dict):
            return None
        data = data.get(key)
    return data


def hook_table(pyproject: dict[str, Any]) -> dict[str, Any] | None:
    """The ``kinmodels`` build hook table: global, or the wheel target's."""
    for path in (("hooks",), ("targets", "wheel", "hooks")):
        table = _table_at(pyproject, "tool", "hatch", "build", *path, "kinmodels")
        if isinstance(table, dict):
            return table
    return None
