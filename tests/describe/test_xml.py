"""Hostile XML: entity expansion, external entities, huge files, bad includes."""

from __future__ import annotations

import pytest

from hatch_kinmodels.describe import xml as xml_safety
from hatch_kinmodels.describe.mjcf import load_mjcf
from hatch_kinmodels.describe.urdf import load_urdf
from hatch_kinmodels.errors import DescriptionError

LAUGHS = (
    '<?xml version="1.0"?>\n<!DOCTYPE robot [\n<!ENTITY lol "lol">\n'
    + "".join(
        f'<!ENTITY lol{i} "{("&lol" + (str(i - 1) if i > 1 else "") + ";") * 10}">\n'
        for i in range(1, 10)
    )
    + ']>\n<robot name="&lol9;"><link name="a"/></robot>\n'
)
XXE = (
    '<?xml version="1.0"?>\n<!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]>\n'
    '<robot name="&x;"/>'
)
EXTERNAL_DTD = '<!DOCTYPE robot SYSTEM "http://example.com/robot.dtd">\n<robot name="r"/>'
PARAMETER = '<!DOCTYPE r [<!ENTITY % p SYSTEM "http://example.com/x">%p;]><robot name="r"/>'
UTF16 = XXE.replace('<?xml version="1.0"?>', '<?xml version="1.0" encoding="UTF-16"?>')


@pytest.mark.parametrize("loader", [load_urdf, load_mjcf])
@pytest.mark.parametrize(
    ("text", "line"), [(LAUGHS, 2), (XXE, 2), (EXTERNAL_DTD, 1), (PARAMETER, 1)]
)
def test_entities_and_external_dtds_refused(loader, text, line, write):
    path = write(text)
    with pytest.raises(DescriptionError, match=rf"^{path}: line {line}: a DOCTYPE with entity"):
        loader(path)


def test_utf16_cannot_hide_entities(write):
    path = write(b"\xff\xfe" + UTF16.encode("utf-16-le"))
    with pytest.raises(DescriptionError, match="DOCTYPE with entity"):
        load_urdf(path)


def test_plain_doctype_allowed(write):
    path = write('<!DOCTYPE robot>\n<robot name="r"><link name="a"/></robot>')
    assert load_urdf(path).root == "a"


def test_parser_refuses_entities_even_without_the_scan(monkeypatch):
    """The parser is a second line of defence: any DOCTYPE subset or external id is refused."""
    monkeypatch.setattr(xml_safety, "check_xml_bytes", lambda data, source: None)
    attlist = '<!DOCTYPE robot [<!ATTLIST joint type CDATA "floating">]><robot name="r"/>'
    for text in (
        LAUGHS,
        XXE,
        PARAMETER,
        EXTERNAL_DTD,
        attlist,
        '<!DOCTYPE r [<!ENTITY x "y">]><robot name="&x;"/>',
    ):
        with pytest.raises(DescriptionError, match=r"^x.urdf: a DOCTYPE with entity declarations"):
            xml_safety.parse_xml(text.encode(), "x.urdf")


def test_large_file_refused_before_reading(monkeypatch, write):
    monkeypatch.setattr(xml_safety, "MAX_XML_BYTES", 1000)
    path = write('<robot name="r">' + " " * 2000 + "</robot>")
    with pytest.raises(
        DescriptionError, match=r"file is 2024 bytes; descriptions larger than 1000"
    ):
        load_urdf(path)


def test_default_limit_is_32_mib():
    assert xml_safety.MAX_XML_BYTES == 32 * 1024 * 1024


def test_syntax_error_names_line(write):
    path = write('<robot name="r">\n<link name="a">\n</robot>\n')
    with pytest.raises(DescriptionError, match=rf"^{path}: line 3: XML does not parse: "):
        load_urdf(path)


def test_empty_file(write):
    path = write("")
    with pytest.raises(DescriptionError, match="XML does not parse"):
        load_urdf(path)


def test_directory_refused(tmp_path):
    with pytest.raises(DescriptionError, match="is not a file"):
        load_urdf(tmp_path)


def test_mjcf_include_checked(write):
    write(XXE, "part.xml")
    main = write('<mujoco><worldbody><include file="part.xml"/></worldbody></mujoco>', "robot.xml")
    with pytest.raises(DescriptionError, match=r"robot.xml: include part.xml: line 2: a DOCTYPE"):
        load_mjcf(main)


def test_mjcf_include_cycle_terminates(write):
    write('<mujoco><include file="b.xml"/></mujoco>', "a.xml")
    write('<mujoco><include file="a.xml"/></mujoco>', "b.xml")
    main = write('<mujoco><include file="a.xml"/></mujoco>', "robot.xml")
    with pytest.raises(DescriptionError, match=r"^.*robot.xml: MuJoCo cannot compile"):
        load_mjcf(main)


def test_mjcf_asset_model_checked(write):
    write(LAUGHS, "other.xml")
    main = write(
        '<mujoco><asset><model name="o" file="other.xml"/></asset><worldbody/></mujoco>',
        "robot.xml",
    )
    with pytest.raises(DescriptionError, match=r"robot.xml: model other.xml: line 2: a DOCTYPE"):
        load_mjcf(main)


def test_doctype_in_comment_or_after_root_is_not_a_doctype(write):
    path = write(
        '<!-- an old <b>note</b>: <!DOCTYPE robot SYSTEM "x.dtd"> -->\n'
        '<robot name="r"><link name="a"/><!-- <!DOCTYPE x [<!ENTITY y "z">]> --></robot>'
    )
    assert load_urdf(path).root == "a"


def test_doctype_after_a_comment_is_still_found(write):
    path = write('<!-- see <a href="x"> -->\n' + XXE.split("\n", 1)[1])
    with pytest.raises(DescriptionError, match=rf"^{path}: line 2: a DOCTYPE with entity"):
        load_urdf(path)


def test_any_internal_subset_refused(write):
    path = write('<!DOCTYPE robot [<!ATTLIST joint type CDATA "floating">]>\n<robot name="r"/>')
    with pytest.raises(DescriptionError, match="a DOCTYPE with entity declarations"):
        load_urdf(path)
