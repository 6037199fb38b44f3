"""The pipeline's own warnings: a chain joint that carries no mass."""

from __future__ import annotations

from pathlib import Path

import pytest

from hatch_kinmodels.pipeline.generate import generate_one
from hatch_kinmodels.spec import load_spec_file
from tests.helpers.urdfs import TWO_LINK_URDF


def _generate(tmp_path: Path, m1: float):
    (tmp_path / "two.urdf").write_text(TWO_LINK_URDF.format(m1=m1))
    (tmp_path / "two.toml").write_text('urdf = "two.urdf"\ntip = "hand"\nmodels = ["gravity"]\n')
    return generate_one(load_spec_file(tmp_path / "two.toml"))


def test_a_joint_carrying_no_mass_is_warned_once(tmp_path: Path) -> None:
    result = _generate(tmp_path, 2.0)
    massless = [w for w in result.warnings if "carries no mass" in w]
    assert massless == [
        "two.urdf: joint 'wrist' carries no mass (link 'hand' and every link below it are "
        "massless); its gravity torque is always 0"
    ]


def test_every_joint_carrying_mass_gives_no_warning(tmp_path: Path) -> None:
    (tmp_path / "two.urdf").write_text(
        TWO_LINK_URDF.format(m1=2.0).replace(
            '<link name="hand"/>',
            (
                '<link name="hand"><inertial><mass value="0.5"/>'
                '<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>'
            ),
        )
    )
    (tmp_path / "two.toml").write_text('urdf = "two.urdf"\ntip = "hand"\n')
    assert generate_one(load_spec_file(tmp_path / "two.toml")).warnings == ()


def test_write_output_writes_all_files_or_none(tmp_path: Path) -> None:
    from hatch_kinmodels.pipeline.output import write_output

    out = tmp_path / "out"
    out.mkdir()
    (out / "a.py").write_text("old a\n")
    (out / "b.py").mkdir()  # b.py cannot be replaced by a file: the write fails
    with pytest.raises(OSError, match=r"b\.py exists and is not a file"):
        write_output(out, {"a.py": "new a\n", "b.py": "new b\n"})
    assert (out / "a.py").read_text() == "old a\n"  # untouched, and no temporary left
    assert sorted(p.name for p in out.iterdir()) == ["a.py", "b.py"]
    write_output(out, {"a.py": "new a\n", "c.py": "c\n"})
    assert (out / "a.py").read_text() == "new a\n" and (out / "c.py").read_text() == "c\n"
