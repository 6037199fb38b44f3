"""Hostile XML guard: run on every description file before a parser sees it.

Robot descriptions come from strangers. Before yourdfpy or MuJoCo reads a file we
refuse, fast and with bounded memory:

- files larger than ``MAX_XML_BYTES`` (checked with ``stat`` before reading);
- any ``<!DOCTYPE`` with an internal subset (where entities are declared) or an
  external DTD (billion laughs, XXE): a byte scan first, then lxml with ``resolve_entities=False``,
  ``no_network=True``, ``load_dtd=False`` and ``huge_tree=False`` as a second line;
- XML that does not parse (the message names the line).

Every XML file a description reads goes through here: the MJCF walk
(``describe.mjcf.walk_mjcf``) checks each included file and sub-model the same way.
Meshes and other assets MuJoCo reads are not XML and are not checked here.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from ..errors import DescriptionError

MAX_XML_BYTES = 32 * 1024 * 1024
"""Largest description file accepted (32 MiB; real robot descriptions are far smaller)."""

_DOCTYPE = re.compile(rb"<!DOCTYPE", re.IGNORECASE)
_DANGER = re.compile(rb"<!ENTITY|\bSYSTEM\b|\bPUBLIC\b", re.IGNORECASE)
_COMMENT = re.compile(rb"<!--.*?-->", re.DOTALL)
_ELEMENT = re.compile(rb"<(?![?!])")
"""The start of the first element: a tag that is not ``<?...`` or ``<!...``."""


def read_xml_bytes(path: str | os.PathLike[str], source: str) -> bytes:
    """The bytes of ``path`` after the size and DOCTYPE checks; DescriptionError otherwise."""
    data = read_file_bytes(path, source)
    check_xml_bytes(data, source)
    return data


def read_file_bytes(path: str | os.PathLike[str], source: str) -> bytes:
    """The bytes of ``path``, at most ``MAX_XML_BYTES`` (checked with ``stat`` first, and
    while reading); DescriptionError naming ``source`` otherwise. Any file a description
    reads (XML, or the YAML files xacro loads) is read through here."""
    p = Path(path)
    try:
        size = p.stat().st_size
    except FileNotFoundError:
        raise DescriptionError(f"{source}: file not found") from None
    except OSError as exc:
        raise DescriptionError(f"{source}: cannot read the file ({exc.strerror})") from None
    if not p.is_file():
        raise DescriptionError(f"{source}: is not a file")
    if size > MAX_XML_BYTES:
        raise DescriptionError(
            f"{source}: file is {size} bytes; descriptions larger than {MAX_XML_BYTES} bytes "
            f"({MAX_XML_BYTES / 2**20:g} MiB) are refused"
        )
    try:
        with p.open("rb") as fh:
            data = fh.read(MAX_XML_BYTES + 1)
    except OSError as exc:
        raise DescriptionError(f"{source}: cannot read the file ({exc.strerror})") from None
    if len(data) > MAX_XML_BYTES:
        raise DescriptionError(f"{source}: file is larger than {MAX_XML_BYTES} bytes; refused")
    return data


def _as_utf8(data: bytes) -> bytes:
    """The bytes to scan: UTF-16/32 files (BOM) decoded, so a scan cannot be dodged."""
    for bom, codec in (
        (b"\xff\xfe\x00\x00", "utf-32-le"),
        (b"\x00\x00\xfe\xff", "utf-32-be"),
        (b"\xff\xfe", "utf-16-le"),
        (b"\xfe\xff", "utf-16-be"),
    ):
        if data.startswith(bom):
            return data.decode(codec, errors="replace").encode("utf-8")
    if data[:4] in (b"<\x00?\x00", b"\x00<\x00?"):  # UTF-16 without BOM
        codec = "utf-16-le" if data[0] == 0x3C else "utf-16-be"
        return data.decode(codec, errors="replace").encode("utf-8")
    return data


def check_xml_bytes(data: bytes, source: str) -> None:
    """Refuse entity declarations and external DTDs in ``data``; DescriptionError naming them."""
    if len(data) > MAX_XML_BYTES:
        raise DescriptionError(
            f"{source}: description is larger than {MAX_XML_BYTES} bytes; refused"
        )
    # A DOCTYPE can only stand in the prolog, before the root element. Comments (which
    # could mention a DOCTYPE or a tag) are blanked first, keeping the line numbers.
    text = _COMMENT.sub(lambda m: b"\n" * m.group().count(b"\n"), _as_utf8(data))
    root_start = _ELEMENT.search(text)
    match = _DOCTYPE.search(text, 0, root_start.start() if root_start else len(text))
    if match is None:
        return
    # The DOCTYPE ends at the first '>' outside an internal subset '[...]'.
    start = match.end()
    end = text.find(b">", start)
    bracket = text.find(b"[", start)
    if bracket != -1 and (end == -1 or bracket < end):
        close = text.find(b"]", bracket)
        end = text.find(b">", close) if close != -1 else -1
    decl = text[start : end if end != -1 else len(text)]
    if b"[" in decl or _DANGER.search(decl):  # any internal subset, any external id
        line = text.count(b"\n", 0, match.start()) + 1
        raise DescriptionError(
            f"{source}: line {line}: a DOCTYPE with entity declarations or an external DTD is "
            "refused (entity expansion and external entities are not allowed in descriptions)"
        )


def parse_xml(data: bytes, source: str):  # -> lxml.etree._Element
    """Parse checked bytes with a parser that expands nothing and fetches nothing."""
    from lxml import etree

    check_xml_bytes(data, source)
    parser = etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_comments=True,
        remove_pis=True,
    )
    try:
        root = etree.fromstring(data, parser=parser)
    except etree.XMLSyntaxError as exc:
        line = getattr(exc, "lineno", None)
        msg = str(exc.msg if getattr(exc, "msg", None) else exc).splitlines()[0]
        msg = re.sub(r",? line \d+, column \d+$", "", msg)
        where = f"line {line}: " if line else ""
        raise DescriptionError(f"{source}: {where}XML does not parse: {msg}") from None
    except ValueError as exc:  # e.g. an encoding declaration lxml cannot use
        raise DescriptionError(f"{source}: XML does not parse: {exc}") from None
    if root is None:
        raise DescriptionError(f"{source}: XML does not parse: the document is empty")
    docinfo = root.getroottree().docinfo
    dtd = docinfo.internalDTD
    if docinfo.system_url or docinfo.public_id or (dtd is not None and any(dtd.iterentities())):
        raise DescriptionError(
            f"{source}: a DOCTYPE with entity declarations or an external DTD is refused"
        )
    return root


def load_xml(path: str | os.PathLike[str], source: str):  # -> lxml.etree._Element
    """Read and parse ``path`` safely (see the module docstring)."""
    return parse_xml(read_xml_bytes(path, source), source)
