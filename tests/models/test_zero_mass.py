"""Links with mass 0 but a rotational inertia: it counts, as in Pinocchio and MuJoCo.

A published Panda URDF gives its flange and grasp-target links mass 0 and inertia
diag(0.1, 0.1, 0.1); both references count that inertia in the mass matrix, and so must
the module (it was dropped whole, putting M off by 0.1 and forward dynamics by 1.9).
Each such link gets one warning naming it. Checked against Pinocchio and MuJoCo on a
hand-written arm (URDF and MJCF) and on random URDF robots.
"""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest

from tests.helpers import require, write
from tests.helpers.random_files import mujoco_urdf, random_urdf
from tests.helpers.robots import import_path, pinocchio_q

mujoco = require("mujoco")
pin = require("pinocchio")

ARM = """\
<robot name="zm">
<link name="base"/>
<link name="l1"><inertial><origin xyz="0.1 0 0.05" rpy="0 0 0"/><mass value="2.0"/>
 <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.04"/></inertial></link>
<link name="l2"><inertial><origin xyz="0.2 0.01 0" rpy="0.3 0.1 0"/><mass value="1.5"/>
 <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.015"/></inertial></link>
<link name="flange"><inertial><origin xyz="0 0 0.05" rpy="0 0.4 0"/><mass value="0"/>
 <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
<link name="hand_tcp"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0"/>
 <inertia ixx="0.05" ixy="0.01" ixz="0" iyy="0.04" iyz="0" izz="0.07"/></inertial></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
 <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
</joint>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
 <origin xyz="0.3 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
 <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<joint name="j3" type="revolute"><parent link="l2"/><child link="flange"/>
 <origin xyz="0.25 0 0" rpy="0 0 0.2"/><axis xyz="0 1 0"/>
 <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<joint name="t" type="fixed"><parent link="flange"/><child link="hand_tcp"/>
 <origin xyz="0 0 0.1"/></joint>
</robot>
"""
SPEC = 'urdf = "arm.urdf"\nbase = "base"\ntip = "hand_tcp"\nmodels = ["kinematics", "dynamics"]\n'


def _generate(tmp_path, description: str, spec: str, name: str = "arm", suffix: str = "urdf"):
    """Generate through the pipeline; (module, warning messages)."""
    from hatch_kinmodels.pipeline.generate import generate_all
    from hatch_kinmodels.spec import load_spec_file

    write(tmp_path / f"{name}.{suffix}", description)
    write(tmp_path / f"{name}.toml", spec)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        (result,) = generate_all([load_spec_file(tmp_path / f"{name}.toml", root=tmp_path)])
    path = write(tmp_path / "out" / f"{name}.py", result.text)
    messages = [*result.warnings, *(str(w.message) for w in caught)]
    return import_path(path, name), messages


def _mujoco_dynamics(m, q, qd, qdd):
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:], d.qacc[:] = q, qd, qdd
    mujoco.mj_inverse(m, d)
    full = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, full)
    return full, d.qfrc_inverse.copy()


def _states(n: int, seed: int, count: int = 4):
    rng = np.random.default_rng(seed)
    return rng.uniform(-2, 2, (count, 3, n))


def test_inertia_of_massless_links_counts_as_in_pinocchio_and_mujoco(tmp_path):
    mod, messages = _generate(tmp_path, ARM, SPEC)
    named = [m for m in messages if "has mass 0 but a nonzero rotational inertia" in m]
    assert len(named) == 2, messages
    assert "link 'flange'" in named[0] and "link 'hand_tcp'" in named[1]
    assert all(m.startswith("arm.urdf: ") for m in named)
    pm = pin.buildModelFromXML(ARM)
    pd = pm.createData()
    mj = mujoco_urdf(ARM)
    for q, qd, qdd in _states(3, 0):
        M = mod.mass_matrix(q)
        tau = mod.inverse_dynamics(q, qd, qdd)
        np.testing.assert_allclose(M, pin.crba(pm, pd, q), rtol=0, atol=1e-12)
        np.testing.assert_allclose(tau, pin.rnea(pm, pd, q, qd, qdd), rtol=0, atol=1e-12)
        np.testing.assert_allclose(
            mod.forward_dynamics(q, qd, tau), pin.aba(pm, pd, q, qd, tau), rtol=0, atol=1e-9
        )
        M_mj, tau_mj = _mujoco_dynamics(mj, q, qd, qdd)
        np.testing.assert_allclose(M, M_mj, rtol=0, atol=1e-12)
        np.testing.assert_allclose(tau, tau_mj, rtol=0, atol=1e-12)
        # the flange's inertia is most of the last joint's: without it M[2, 2] is far off
        assert M[2, 2] > 0.1


MJCF = """\
<mujoco model="zm">
  <worldbody>
    <body name="l1" pos="0 0 0.1">
      <inertial pos="0.1 0 0.05" mass="2" diaginertia="0.02 0.03 0.04"/>
      <joint name="j1" axis="0 0 1"/>
      <body name="l2" pos="0.3 0 0" euler="1.5707963267948966 0 0">
        <inertial pos="0.2 0.01 0" mass="1.5" fullinertia="0.01 0.02 0.015 0.001 0 0"/>
        <joint name="j2" axis="0 0 1"/>
        <body name="flange" pos="0.25 0 0" euler="0 0 0.2">
          <inertial pos="0 0 0.05" euler="0 0.4 0" mass="0.5" diaginertia="0.1 0.1 0.1"/>
          <joint name="j3" axis="0 1 0"/>
          <body name="hand_tcp" pos="0 0 0.1">
            <inertial pos="0 0 0" mass="0" fullinertia="0.05 0.04 0.07 0.01 0 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


def test_mjcf_body_with_mass_0_and_an_inertia(tmp_path):
    """MJCF: a static body with mass 0 and a full inertia (MuJoCo refuses mass 0 on a
    moving body, not on one fixed to it)."""
    spec = (
        'mjcf = "zm.xml"\nbase = "world"\ntip = "hand_tcp"\nmodels = ["kinematics", "dynamics"]\n'
    )
    mod, messages = _generate(tmp_path, MJCF, spec, name="zm", suffix="xml")
    named = [m for m in messages if "has mass 0 but a nonzero rotational inertia" in m]
    assert len(named) == 1 and "link 'hand_tcp'" in named[0], messages
    mj = mujoco.MjModel.from_xml_string(MJCF)
    assert mj.body_mass[-1] == 0.0 and mj.body_inertia[-1].min() > 0.0
    for q, qd, qdd in _states(3, 1):
        M_mj, tau_mj = _mujoco_dynamics(mj, q, qd, qdd)
        np.testing.assert_allclose(mod.mass_matrix(q), M_mj, rtol=0, atol=1e-12)
        np.testing.assert_allclose(mod.inverse_dynamics(q, qd, qdd), tau_mj, rtol=0, atol=1e-12)


def _with_massless_inertias(text: str, rng: np.random.Generator) -> tuple[str, list[str]]:
    """Give some links mass 0 and a random (physical) inertia; their names."""
    changed = []

    def replace(match: re.Match) -> str:
        name = match.group(1)
        if name in ("root", "base") or rng.random() < 0.5:
            return match.group(0)
        changed.append(name)
        a, b, c = (float(v) for v in rng.uniform(0.01, 0.2, 3))
        ixx, iyy, izz = a + b, b + c, a + c  # the triangle rule of principal moments
        return (
            f'<link name="{name}"><inertial><origin xyz="0.01 0.02 0.03" rpy="0.3 0.2 0.1"/>'
            f'<mass value="0"/><inertia ixx="{ixx!r}" ixy="0" ixz="0" iyy="{iyy!r}" iyz="0" '
            f'izz="{izz!r}"/></inertial></link>'
        )

    return re.sub(r'<link name="([^"]+)">.*?</link>', replace, text), changed


@pytest.mark.parametrize("seed", [2, pytest.param(3, marks=pytest.mark.seeds)])
def test_random_robots_with_massless_inertias_against_pinocchio(tmp_path, seed):
    rng = np.random.default_rng(seed)
    text, base, tip = random_urdf(seed, 4, massless=0.0, branches=1, mujoco=False)
    text, changed = _with_massless_inertias(text, rng)
    assert changed
    spec = (
        f'urdf = "arm.urdf"\nbase = "{base}"\ntip = "{tip}"\nmodels = ["kinematics", "dynamics"]\n'
    )
    mod, _ = _generate(tmp_path, text, spec)
    pm = pin.buildModelFromXML(text)
    pd = pm.createData()
    index = [pm.joints[pm.getJointId(n)].idx_v for n in mod.JOINT_NAMES]
    for q, _, _ in _states(mod.NJ, seed):
        full = pinocchio_q(pin, pm, dict(zip(mod.JOINT_NAMES, q, strict=True)))
        M_ref = pin.crba(pm, pd, full)[np.ix_(index, index)]
        np.testing.assert_allclose(mod.mass_matrix(q), M_ref, rtol=0, atol=1e-9)


SLIDER = """\
<robot name="slider">
<link name="base"/>
<link name="arm"><inertial><origin xyz="0.1 0 0"/><mass value="1.0"/>
 <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
<link name="carriage"/>
<joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>
 <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<joint name="rail" type="prismatic"><parent link="arm"/><child link="carriage"/>
 <origin xyz="0.3 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="1" effort="1" velocity="1"/>
</joint>
</robot>
"""


def test_a_joint_that_moves_nothing_is_one_line(tmp_path, run_cli):
    """A prismatic joint carrying only a massless frame (no payload rides on it): M is
    singular for every q, so forward dynamics cannot be generated; one line names the
    joint, no traceback, nothing written. An armature on it makes M invertible again."""
    write(tmp_path / "slider.urdf", SLIDER)
    spec = SPEC.replace("arm.urdf", "slider.urdf").replace('tip = "hand_tcp"', 'tip = "arm"')
    write(tmp_path / "slider.toml", spec + 'frames = ["carriage"]\n')
    result = run_cli("generate", "slider.toml", "-o", tmp_path / "out", cwd=tmp_path)
    line = result.error_line()
    assert "slider.urdf: joint 'rail' moves no mass and no inertia" in line, line
    assert "[dynamics] armature" in line
    assert not (tmp_path / "out").exists()
    write(
        tmp_path / "slider.toml",
        spec + 'frames = ["carriage"]\n[dynamics]\narmature = [0.0, 0.5]\n',
    )
    assert run_cli("generate", "slider.toml", "-o", tmp_path / "out", cwd=tmp_path).status == 0
