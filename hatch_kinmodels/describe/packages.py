"""ROS packages: where ``$(find NAME)`` (and ``package://NAME/...``) points.

A description that names a ROS package is resolved in this order, first match wins:

1. the ``packages`` mapping (name -> folder) the spec, the hook table or the command
   line gives (the caller merges them; folders are kept relative to the project root);
2. ``ROS_PACKAGE_PATH`` (ROS 1): each entry is searched as ``rospack`` does, the entry
   itself and the folders below it, a package being a folder that holds a
   ``package.xml`` (named by its ``<name>``, else by the folder), not descending into
   a package or into a folder holding ``CATKIN_IGNORE``, ``COLCON_IGNORE`` or
   ``AMENT_IGNORE``;
3. ``AMENT_PREFIX_PATH`` (ROS 2): ``PREFIX/share/NAME`` for the first prefix whose ament
   resource index lists the package (or whose ``share/NAME`` holds a ``package.xml``),
   as ``ament_index_python.get_package_share_directory`` does.

Only the folder is returned; which files of it a description reads is the caller's
business (they become the model's inputs). ``package.xml`` files are read through the
hostile-XML guard.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable, Mapping
from pathlib import Path

from ..errors import DescriptionError

Packages = tuple[tuple[str, str], ...]
"""ROS package name -> folder (POSIX, relative to the project root; ``..`` only from the
command line), sorted by name: hashable, so it can sit in a frozen Description."""

ROS_PACKAGE_PATH = "ROS_PACKAGE_PATH"
AMENT_PREFIX_PATH = "AMENT_PREFIX_PATH"
IGNORE_MARKERS = ("CATKIN_IGNORE", "COLCON_IGNORE", "AMENT_IGNORE")
MAX_CRAWL_DEPTH = 8
"""How deep below a ``ROS_PACKAGE_PATH`` entry packages are looked for."""

PACKAGE_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")
"""A ROS package name (REP 144 asks for ``[a-z][a-z0-9_]*``; older packages use more)."""


def merge_packages(*mappings: Iterable[tuple[str, str]] | Mapping[str, str]) -> Packages:
    """One mapping from several, the later ones winning; sorted by name."""
    out: dict[str, str] = {}
    for mapping in mappings:
        items = mapping.items() if isinstance(mapping, Mapping) else mapping
        out.update(items)
    return tuple(sorted(out.items()))


def search_path_text() -> str:
    """What the environment search looks at, for messages."""
    return f"{ROS_PACKAGE_PATH} and {AMENT_PREFIX_PATH}"


def find_package(name: str, packages: Packages, root: Path) -> Path | None:
    """The folder of ROS package ``name``: the mapping, then the environment; None if unknown.

    A mapped folder is returned as it is, existing or not: a description may only name
    it (``$(find NAME)/meshes/...``), and an sdist holds only the files a build read, so
    a file read from a folder that is not there is what gets reported.
    """
    mapped = dict(packages).get(name)
    if mapped is not None:
        return Path(os.path.normpath(root / mapped))
    return find_in_environment(name)


def find_in_environment(name: str) -> Path | None:
    """ROS package ``name`` on ``ROS_PACKAGE_PATH``, else ``AMENT_PREFIX_PATH``; None if absent."""
    for entry in _entries(ROS_PACKAGE_PATH):
        found = _crawl(Path(entry), name)
        if found is not None:
            return found
    for prefix in _entries(AMENT_PREFIX_PATH):
        share = Path(prefix) / "share"
        marker = share / "ament_index" / "resource_index" / "packages" / name
        folder = share / name
        if folder.is_dir() and (marker.is_file() or (folder / "package.xml").is_file()):
            return Path(os.path.normpath(folder.absolute()))
    return None


def _entries(variable: str) -> list[str]:
    return [e for e in os.environ.get(variable, "").split(os.pathsep) if e.strip()]


def _crawl(entry: Path, name: str) -> Path | None:
    """The package ``name`` at or below ``entry`` (breadth first, sorted), as rospack finds it."""
    level = [entry]
    for _ in range(MAX_CRAWL_DEPTH + 1):
        below: list[Path] = []
        for folder in level:
            if any((folder / marker).exists() for marker in IGNORE_MARKERS):
                continue
            manifest = folder / "package.xml"
            if manifest.is_file():
                if _package_name(manifest, folder.name) == name:
                    return Path(os.path.normpath(folder.absolute()))
                continue  # a package holds no other package
            try:
                children = sorted(p for p in folder.iterdir() if p.is_dir())
            except OSError:
                continue
            below.extend(p for p in children if not p.name.startswith("."))
        if not below:
            return None
        level = below
    return None


def _package_name(manifest: Path, fallback: str) -> str:
    """``<name>`` of a package.xml (read through the XML guard), else the folder's name."""
    from .xml import load_xml

    try:
        element = load_xml(manifest, str(manifest)).find("name")
    except DescriptionError:
        return fallback
    text = (element.text or "").strip() if element is not None else ""
    return text or fallback
