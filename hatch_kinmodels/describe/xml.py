"""Hostile XML guard and the one XML parser: every description file passes here first.

Robot descriptions come from strangers. Before anything reads a file we refuse, fast
and with bounded memory:

- files larger than ``MAX_XML_BYTES`` (checked with ``stat`` before reading);
- any ``<!DOCTYPE`` with an internal subset (where entities are declared) or an
  external DTD (billion laughs, XXE): a byte scan first, then the parser itself as a
  second line (it refuses every DOCTYPE with a subset or an external id, every entity
  declaration and every external entity reference, and never reads a DTD);
- XML that does not parse (the message names the line).

The parser is the standard library's expat (``xml.parsers.expat``), building
``xml.etree.ElementTree`` elements (:class:`XmlElement`) that carry ``sourceline``,
the line their start tag begins on, for messages. Comments and processing
instructions are dropped; namespaced names read ``{uri}local`` as in ElementTree.
No third-party XML library is needed.

Every XML file a description reads goes through here: the URDF reader
(``describe.urdf``), and the MJCF walk (``describe.mjcf.walk_mjcf``) for each included
file and sub-model. Meshes and other assets MuJoCo reads are not XML and are not
checked here.
"""

from __future__ import annotations

import os
import re
import xml.etree.ElementTree as ET
from pathlib import Path
from xml.parsers import expat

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


class XmlElement(ET.Element):
    """An ElementTree element that knows where it is: ``sourceline`` is the line its
    start tag begins on (None for an element made in code); ``nsmap`` maps the namespace
    prefixes in scope at it to their URIs (the default namespace under ``None``), as lxml's
    does."""

    sourceline: int | None = None
    nsmap: dict[str | None, str] | None = None


class _Refused(Exception):
    """Raised from inside the parser on a DOCTYPE subset, an external id or an entity."""


def _name(raw: str) -> str:
    """expat's ``uri}local`` (namespace separator ``}``) as ElementTree's ``{uri}local``."""
    return "{" + raw if "}" in raw else raw


def parse_xml(data: bytes, source: str) -> XmlElement:
    """Parse checked bytes with a parser that expands nothing and fetches nothing."""
    check_xml_bytes(data, source)
    parser = expat.ParserCreate(namespace_separator="}")
    parser.buffer_text = True
    parser.specified_attributes = True  # nothing defaulted from a DTD
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    stack: list[XmlElement] = []
    roots: list[XmlElement] = []
    declared: dict[str | None, str] = {}

    def namespace(prefix: str | None, uri: str) -> None:
        declared[prefix or None] = uri

    def start(tag: str, attrs: dict[str, str]) -> None:
        element = XmlElement(_name(tag), {_name(k): v for k, v in attrs.items()})
        element.sourceline = parser.CurrentLineNumber
        inherited = stack[-1].nsmap if stack else {}
        element.nsmap = {**inherited, **declared} if declared else inherited
        declared.clear()
        if stack:
            stack[-1].append(element)
        else:
            roots.append(element)
        stack.append(element)

    def end(tag: str) -> None:
        stack.pop()

    def text(data: str) -> None:
        if not stack:
            return
        current = stack[-1]
        if len(current):  # after a child: that child's tail
            last = current[-1]
            last.tail = (last.tail or "") + data
        else:
            current.text = (current.text or "") + data

    def doctype(name: str, system_id: str | None, public_id: str | None, subset: int) -> None:
        if system_id or public_id or subset:
            raise _Refused

    def refuse(*args: object) -> None:
        raise _Refused

    parser.StartNamespaceDeclHandler = namespace
    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = text
    parser.StartDoctypeDeclHandler = doctype
    parser.EntityDeclHandler = refuse
    parser.UnparsedEntityDeclHandler = refuse
    parser.ExternalEntityRefHandler = refuse
    try:
        parser.Parse(data, True)
    except _Refused:
        raise DescriptionError(
            f"{source}: a DOCTYPE with entity declarations or an external DTD is refused"
        ) from None
    except expat.ExpatError as exc:
        message = expat.errors.messages.get(exc.code, str(exc).split(":")[0])
        raise DescriptionError(
            f"{source}: line {exc.lineno}: XML does not parse: {message}"
        ) from None
    except (ValueError, LookupError) as exc:  # e.g. an encoding expat cannot use
        raise DescriptionError(f"{source}: XML does not parse: {exc}") from None
    if not roots:  # pragma: no cover - expat reports a document without an element
        raise DescriptionError(f"{source}: XML does not parse: the document is empty")
    return roots[0]


def load_xml(path: str | os.PathLike[str], source: str) -> XmlElement:
    """Read and parse ``path`` safely (see the module docstring)."""
    return parse_xml(read_xml_bytes(path, source), source)
