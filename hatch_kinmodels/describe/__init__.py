"""Description formats: one home each, and the registry that dispatches on them.

``urdf``, ``mjcf`` and ``dh`` are the only modules that know their format (reading it
into a RobotModel, the files it is made from, its defaults); ``xacro`` is a variant of
URDF, read under the ``urdf`` key when the path ends in ``.xacro`` (expanded by xacro,
then read as URDF). Everything else asks the registry: :func:`get_format` by spec key
or registry name, :func:`format_for_path` for the file a spec key names,
:func:`format_of_file` for a loose file. Adding a format is a module here and one line
in ``FORMATS`` (or ``VARIANTS``).
"""

from __future__ import annotations

from pathlib import Path

from ..errors import DescriptionError
from .base import Description, DescriptionFormat, Reading, Reference
from .dh import DH
from .mjcf import MJCF
from .urdf import URDF
from .xacro import XACRO

FORMATS: dict[str, DescriptionFormat] = {f.key: f for f in (URDF, MJCF, DH)}
"""Every format by its spec key, in the order messages list them."""
VARIANTS: tuple[DescriptionFormat, ...] = (XACRO,)
"""Formats read under another format's spec key, chosen by the file's ending."""
_BY_NAME: dict[str, DescriptionFormat] = {f.name: f for f in (*FORMATS.values(), *VARIANTS)}

OPTION_KEYS: tuple[str, ...] = tuple(
    dict.fromkeys(k for f in _BY_NAME.values() for k in f.option_keys)
)
"""Spec keys that hold a format's options (``xacro``), in registry order."""

__all__ = [
    "FORMATS",
    "OPTION_KEYS",
    "VARIANTS",
    "Description",
    "DescriptionFormat",
    "Reading",
    "Reference",
    "format_for_path",
    "format_of_file",
    "get_format",
]


def get_format(name: str) -> DescriptionFormat:
    """The format of spec key or registry name ``name`` (KeyError for an unknown one: a
    bug, specs are checked)."""
    return _BY_NAME[name]


def format_for_path(key: str, path: str) -> DescriptionFormat:
    """The format that reads ``path`` given under spec key ``key``: a variant whose
    ending it has (``.xacro`` under ``urdf``), else the key's own format."""
    lower = path.lower()
    for variant in VARIANTS:
        if variant.key == key and lower.endswith(variant.suffixes):
            return variant
    return FORMATS[key]


def format_of_file(path: Path, shown: str) -> DescriptionFormat:
    """The format of a loose file: by its ending (``.urdf``, ``.xacro``, ``.mjcf``), else
    its root element (a ``<robot>`` declaring the xacro namespace is xacro)."""
    lower = path.name.lower()
    for fmt in (*VARIANTS, *FORMATS.values()):
        if fmt.suffixes and lower.endswith(fmt.suffixes):
            return fmt
    from .xml import load_xml

    root = load_xml(path, shown)
    tag = root.tag
    for fmt in FORMATS.values():
        if fmt.root_tag is not None and tag == fmt.root_tag:
            if fmt is URDF and "xacro" in (root.nsmap or {}):
                return XACRO
            return fmt
    files = " or ".join(f"{f.title} (<{f.root_tag}>)" for f in FORMATS.values() if f.root_tag)
    raise DescriptionError(f"{shown}: the root element is <{tag}>; a description is a {files} file")
