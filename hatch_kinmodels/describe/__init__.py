"""Description formats: one home each, and the registry that dispatches on them.

``urdf``, ``mjcf`` and ``dh`` are the only modules that know their format (reading it
into a RobotModel, the files it is made from, its defaults); everything else asks the
registry: :func:`get_format` by spec key, :func:`format_of_file` for a loose file.
Adding a format is a module here and one line in ``FORMATS``.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import DescriptionError
from .base import Description, DescriptionFormat
from .dh import DH
from .mjcf import MJCF
from .urdf import URDF

FORMATS: dict[str, DescriptionFormat] = {f.key: f for f in (URDF, MJCF, DH)}
"""Every format by its spec key, in the order messages list them."""

__all__ = ["FORMATS", "Description", "DescriptionFormat", "format_of_file", "get_format"]


def get_format(key: str) -> DescriptionFormat:
    """The format of spec key ``key`` (KeyError for an unknown one: a bug, specs are checked)."""
    return FORMATS[key]


def format_of_file(path: Path, shown: str) -> DescriptionFormat:
    """The format of a loose file: by its ending (``.urdf``, ``.mjcf``), else its root element."""
    suffix = path.suffix.lower()
    for fmt in FORMATS.values():
        if suffix in fmt.suffixes:
            return fmt
    from .xml import load_xml

    tag = load_xml(path, shown).tag
    for fmt in FORMATS.values():
        if fmt.root_tag is not None and tag == fmt.root_tag:
            return fmt
    files = " or ".join(f"{f.title} (<{f.root_tag}>)" for f in FORMATS.values() if f.root_tag)
    raise DescriptionError(f"{shown}: the root element is <{tag}>; a description is a {files} file")
