"""MJCF tendons and equality constraints: warned, or (``couplings = "mimic"``) mimic joints.

A five-finger hand whose fingers' two distal joints are coupled by fixed tendons held at
constant length (tendon equalities; one with an offset, two with coefficients other than
1) and whose thumb's are coupled by a joint equality (``polycoef = 0.05 0.8 0 0 0``),
compared with MuJoCo at states that satisfy the constraints (MuJoCo's own equality
residual is checked to be zero there): every fingertip's pose and Jacobian (projected
through the coupling), gravity, and the mass matrix and bias projected ``G^T M G``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hatch_kinmodels.errors import DescriptionError, KinModelsWarning
from hatch_kinmodels.model import Mimic
from hatch_kinmodels.pipeline.generate import generate_one, load_model
from hatch_kinmodels.spec import load_spec_file
from hatch_kinmodels.verify.checks import load_module_text, verify_all
from tests.helpers import require, write
from tests.helpers.dynamics import MujocoDynamics, assert_frames_like_mujoco

mujoco = require("mujoco")
TOL = 1e-9

FINGERS = {  # name: (x on the palm, distal tendon coefficients (j2, j1), tendon equality a0)
    "ff": (0.033, (1.0, -1.0), 0.0),
    "mf": (0.011, (1.0, -1.0), 0.0),
    "rf": (-0.011, (1.0, -1.2), 0.05),
    "lf": (-0.033, (0.7, -1.0), 0.0),
}
TIPS = ("ff_distal", "mf_distal", "rf_distal", "lf_distal", "th_distal")


def _finger(name: str, pos: str, quat: str = "1 0 0 0") -> str:
    return f"""
      <body name="{name}_proximal" pos="{pos}" quat="{quat}">
        <joint name="{name}_j3" axis="0 1 0" range="-0.3 0.3"/>
        <geom fromto="0 0 0 0 0 0.045" mass="0.03"/>
        <body name="{name}_middle" pos="0 0 0.045">
          <joint name="{name}_j2" range="0 1.6"/>
          <geom fromto="0 0 0 0 0 0.025" mass="0.02"/>
          <body name="{name}_distal" pos="0 0 0.025">
            <joint name="{name}_j1" range="0 1.6" ref="0.1" pos="0 0 0.002"/>
            <geom fromto="0 0 0 0 0.003 0.022" mass="0.01"/>
          </body>
        </body>
      </body>"""


def hand_xml(extra_equalities: str = "", extra_tendons: str = "") -> str:
    """The hand: a wrist, four fingers and a thumb of three hinges each."""
    bodies = "".join(_finger(n, f"{x} 0 0.05") for n, (x, _, _) in FINGERS.items())
    bodies += _finger("th", "0.04 0.02 -0.02", "0.9 0 0.3 0.3")
    tendons = "".join(
        f'<fixed name="{n}_distal"><joint joint="{n}_j2" coef="{a}"/>'
        f'<joint joint="{n}_j1" coef="{b}"/></fixed>'
        for n, (_, (a, b), _) in FINGERS.items()
    )
    equalities = "".join(
        f'<tendon name="{n}_couple" tendon1="{n}_distal" polycoef="{c} 0 0 0 0"/>'
        for n, (_, _, c) in FINGERS.items()
    )
    equalities += (
        '<joint name="th_couple" joint1="th_j1" joint2="th_j2" polycoef="0.05 0.8 0 0 0"/>'
    )
    return f"""<mujoco model="hand">
  <compiler angle="radian"/>
  <option><flag contact="disable"/></option>
  <default><joint type="hinge" axis="1 0 0"/><geom type="capsule" size="0.008"/></default>
  <worldbody>
    <body name="palm" pos="0 0 0.2">
      <joint name="wrist" axis="0 1 0" range="-1 1"/>
      <geom type="box" size="0.045 0.012 0.05" mass="0.3"/>{bodies}
    </body>
  </worldbody>
  <tendon>{tendons}{extra_tendons}</tendon>
  <equality>{equalities}{extra_equalities}</equality>
</mujoco>
"""


def _spec(tmp_path: Path, xml: str, body: str):
    write(tmp_path / "hand.xml", xml)
    write(tmp_path / "hand.toml", 'mjcf = "hand.xml"\n' + body)
    return load_spec_file(tmp_path / "hand.toml")


MIMIC = (
    'tip = "ff_distal"\nframes = {frames}\nmodels = ["kinematics", "dynamics"]\n'
    'couplings = "mimic"\n'
)


def _equality_residual(m, d, names: tuple[str, ...] | None = None) -> np.ndarray:
    """MuJoCo's residual of its equality constraints (those named) at ``d.qpos``."""
    mujoco.mj_fwdPosition(m, d)
    rows = d.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    if names is not None:
        ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_EQUALITY, n) for n in names]
        rows &= np.isin(d.efc_id, ids)
    return d.efc_pos[rows]


def test_hand_with_coupled_distal_joints_against_mujoco(tmp_path: Path) -> None:
    xml = hand_xml()
    spec = _spec(tmp_path, xml, MIMIC.format(frames=list(TIPS)).replace("'", '"'))
    result = generate_one(spec)
    assert result.warnings == ()  # every coupling is modelled, nothing is left out
    mod = load_module_text("hand", result.text)
    assert mod.JOINT_NAMES == (
        "wrist", "ff_j3", "ff_j2", "mf_j3", "mf_j2", "rf_j3", "rf_j2", "lf_j3", "lf_j2",
        "th_j3", "th_j2",
    )  # fmt: skip
    model = load_model(spec)
    ref = MujocoDynamics(model, xml, "world", "ff_distal", mod.JOINT_NAMES)
    m, d = ref.m, ref.d
    assert m.neq == 5
    rng = np.random.default_rng(18)
    for _ in range(4):
        q, qd, qdd = (rng.uniform(-1.2, 1.2, mod.NJ) for _ in range(3))
        r = ref(q, qd, qdd)
        residual = _equality_residual(m, d)
        assert residual.shape == (5,)
        np.testing.assert_allclose(residual, 0.0, rtol=0, atol=1e-12)
        np.testing.assert_allclose(mod.mass_matrix(q), r["M"], rtol=0, atol=TOL)
        np.testing.assert_allclose(mod.bias(q, qd), r["bias"], rtol=0, atol=TOL)
        assert mod.FRAMES == TIPS
        assert_frames_like_mujoco(mod, ref, q, TOL)
        g = ref(q, np.zeros(mod.NJ), np.zeros(mod.NJ))["bias"]
        np.testing.assert_allclose(mod.gravity(q), g, rtol=0, atol=TOL)
    # the rule, in numbers: the later joint follows, with MuJoCo's qpos0 (ref 0.1) and a0
    rf = model.joint("rf_j1").mimic
    assert (rf.leader, rf.multiplier) == ("rf_j2", 1.0 / 1.2)
    assert rf.offset == pytest.approx(0.1 - 0.05 / 1.2, abs=1e-15)
    th = model.joint("th_j1").mimic
    assert (th.leader, th.multiplier, th.offset) == ("th_j2", 0.8, 0.1 + 0.05)


def test_default_warns_once_per_kind_and_models_no_coupling(tmp_path: Path) -> None:
    extra = (
        '<weld name="lock" body1="ff_distal" body2="mf_distal"/>'
        '<connect name="pin" body1="th_distal" anchor="0 0 0"/>'
        '<joint name="off" joint1="lf_j3" joint2="rf_j3" active="false"/>'
    )
    spec = _spec(tmp_path, hand_xml(extra), 'tip = "rf_distal"\n')
    result = generate_one(spec)
    tendons = ", ".join(
        f"'{n}_distal' (joints '{n}_j2', '{n}_j1')" for n in ("ff", "mf", "rf", "lf")
    )
    couples = ", ".join(
        f"'{n}_couple' (tendon '{n}_distal': joints '{n}_j2', '{n}_j1')"
        for n in ("ff", "mf", "rf", "lf")
    )
    hint = '; couplings = "mimic" models a linear coupling of two joints as a mimic joint'
    assert list(result.warnings) == [
        f"hand.xml: fixed tendons {tendons} couple joints; the module leaves out their passive "
        "forces (stiffness, damping, limits) and the actuators on them",
        f"hand.xml: tendon equalities {couples} couple joints; the module leaves out the "
        f"constraint{hint}",
        "hand.xml: joint equalities 'th_couple' (joints 'th_j1', 'th_j2'), 'off' (joints "
        f"'lf_j3', 'rf_j3'; inactive) couple joints; the module leaves out the constraint{hint}",
        "hand.xml: weld equality 'lock' (bodies 'ff_distal', 'mf_distal') couples joints; the "
        "module leaves out the constraint",
        "hand.xml: connect equality 'pin' (bodies 'th_distal', 'world') couples joints; the "
        "module leaves out the constraint",
    ]
    mod = load_module_text("plain", result.text)
    assert mod.JOINT_NAMES == ("wrist", "rf_j3", "rf_j2", "rf_j1")  # no coupling modelled
    with pytest.warns(KinModelsWarning) as record:
        model = load_model(spec)
    assert [str(w.message) for w in record] == list(result.warnings)
    assert all(j.mimic is None for j in model.joints)


def test_mimic_leaves_an_inactive_equality_and_a_free_tendon_warned(tmp_path: Path) -> None:
    extra = '<joint name="off" joint1="lf_j3" joint2="rf_j3" active="false"/>'
    free = (
        '<fixed name="spread"><joint joint="ff_j3" coef="1"/>'
        '<joint joint="lf_j3" coef="1"/></fixed>'
    )
    spec = _spec(tmp_path, hand_xml(extra, free), 'tip = "ff_distal"\ncouplings = "mimic"\n')
    assert generate_one(spec).warnings == (
        "hand.xml: fixed tendon 'spread' (joints 'ff_j3', 'lf_j3') couples joints; the module "
        "leaves out its passive forces (stiffness, damping, limits) and the actuators on it",
        "hand.xml: joint equality 'off' (joints 'lf_j3', 'rf_j3'; inactive) couples joints; the "
        "module leaves out the constraint",
    )


REFUSED = {
    "nonlinear": (
        '<joint name="bad" joint1="lf_j3" joint2="rf_j3" polycoef="0 1 0.5 0 0"/>',
        "",
        "joint equality 'bad' (joints 'lf_j3', 'rf_j3'): its polycoef 0.0 1.0 0.5 0.0 0.0 is "
        "not linear (a2, a3, a4 must be 0)",
    ),
    "three_joints": (
        '<tendon name="bad" tendon1="three"/>',
        '<fixed name="three"><joint joint="ff_j3" coef="1"/><joint joint="mf_j3" coef="1"/>'
        '<joint joint="rf_j3" coef="1"/></fixed>',
        "tendon equality 'bad' (tendon 'three': joints 'ff_j3', 'mf_j3', 'rf_j3'): it couples "
        "3 joints; a mimic joint couples exactly two",
    ),
    "one_joint": (
        '<joint name="bad" joint1="lf_j3"/>',
        "",
        "joint equality 'bad' (joint 'lf_j3'): it holds joint 'lf_j3' at a constant, not to "
        "another joint",
    ),
    "coupled_twice": (
        '<joint name="bad" joint1="th_j1" joint2="th_j3"/>',
        "",
        "joint equality 'bad' (joints 'th_j1', 'th_j3'): joint 'th_j1' is coupled by "
        "'th_couple' too, and a mimic joint follows one joint",
    ),
    "weld": (
        '<weld name="bad" body1="ff_distal" body2="mf_distal"/>',
        "",
        "weld equality 'bad' (bodies 'ff_distal', 'mf_distal'): it closes a kinematic loop, "
        "which a mimic joint cannot model",
    ),
}


@pytest.mark.parametrize("case", sorted(REFUSED))
def test_mimic_refuses_what_it_cannot_model(tmp_path: Path, case: str) -> None:
    equality, tendon, reason = REFUSED[case]
    spec = _spec(tmp_path, hand_xml(equality, tendon), 'tip = "ff_distal"\ncouplings = "mimic"\n')
    with pytest.raises(DescriptionError) as caught:
        generate_one(spec)
    assert str(caught.value) == (
        f"hand.toml: robot 'hand': hand.xml: couplings = \"mimic\" cannot model {reason}"
    )


def test_tendon_equality_between_two_tendons_against_mujoco(tmp_path: Path) -> None:
    """``tendon1`` tied to ``tendon2`` by ``polycoef = a0 a1``: lf_j3 = 0.01 + 0.5 * 2 rf_j3,
    a coupling of the ring and little fingers' spread."""
    tendons = (
        '<fixed name="lf_spread"><joint joint="lf_j3" coef="1"/></fixed>'
        '<fixed name="rf_spread"><joint joint="rf_j3" coef="2"/></fixed>'
    )
    tie = (
        '<tendon name="spread" tendon1="lf_spread" tendon2="rf_spread" polycoef="0.01 0.5 0 0 0"/>'
    )
    xml = hand_xml(tie, tendons)
    spec = _spec(tmp_path, xml, 'tip = "lf_distal"\nframes = ["rf_distal"]\ncouplings = "mimic"\n')
    result = generate_one(spec)
    assert result.warnings == ()
    mod = load_module_text("spread", result.text)
    assert mod.JOINT_NAMES == ("wrist", "rf_j3", "rf_j2", "lf_j2")
    assert mod.FRAMES == ("rf_distal",)
    verify_all(spec, result.text)  # the build's own check against MuJoCo passes too
    model = load_model(spec)
    assert model.joint("lf_j3").mimic == Mimic("rf_j3", 1.0, 0.01)
    ref = MujocoDynamics(model, xml, "world", "lf_distal", mod.JOINT_NAMES)
    m, d = ref.m, ref.d
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    for q in np.random.default_rng(6).uniform(-1.0, 1.0, (4, mod.NJ)):
        ref(q, q, q)  # the thumb is held at qpos0, off its coupling: only the tie counts
        residual = _equality_residual(m, d, ("spread",))
        assert residual.shape == (1,)
        np.testing.assert_allclose(residual, 0.0, rtol=0, atol=1e-12)
        assert_frames_like_mujoco(mod, ref, q, TOL)
        b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "lf_distal")  # the tip
        np.testing.assert_allclose(mod.fk(q)[:3, 3], d.xpos[b], rtol=0, atol=TOL)
        mujoco.mj_jac(m, d, jacp, jacr, d.xpos[b], b)
        np.testing.assert_allclose(mod.jacobian(q), np.vstack([jacp, jacr]) @ ref.G, atol=TOL)
