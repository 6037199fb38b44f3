"""RobotModel: validation errors, chains, mimic resolution and the numeric reference FK."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hatch_kinmodels.errors import DescriptionError
from hatch_kinmodels.model import Joint, Link, Mimic, RobotModel
from hatch_kinmodels.model.transforms import as_matrix4, translation


def planar_2r(l1: float = 0.7, l2: float = 0.4) -> RobotModel:
    """A planar RR arm in the x-y plane: closed form p = (l1 c1 + l2 c12, l1 s1 + l2 s12)."""
    links = (Link("base"), Link("upper", 2.0), Link("fore", 1.0), Link("hand"))
    joints = (
        Joint("shoulder", "revolute", "base", "upper", axis=(0.0, 0.0, 1.0)),
        Joint(
            "elbow",
            "revolute",
            "upper",
            "fore",
            as_matrix4(translation([l1, 0, 0])),
            (0.0, 0.0, 1.0),
        ),
        Joint("wrist", "fixed", "fore", "hand", as_matrix4(translation([l2, 0, 0]))),
    )
    return RobotModel("rr", "rr.urdf", links, joints)


@pytest.mark.parametrize("seed", range(5))
def test_planar_arm_matches_closed_form(seed: int) -> None:
    rng = np.random.default_rng(seed)
    q1, q2 = rng.uniform(-math.pi, math.pi, 2)
    pose = planar_2r().link_poses({"shoulder": q1, "elbow": q2})["hand"]
    expected = [
        0.7 * math.cos(q1) + 0.4 * math.cos(q1 + q2),
        0.7 * math.sin(q1) + 0.4 * math.sin(q1 + q2),
        0,
    ]
    np.testing.assert_allclose(pose[:3, 3], expected, atol=1e-15)
    np.testing.assert_allclose(pose[:2, 0], [math.cos(q1 + q2), math.sin(q1 + q2)], atol=1e-15)


def test_pivot_and_reference_follow_mujoco_convention() -> None:
    """A hinge at pivot p turning by q - ref keeps p fixed and is identity at q = ref."""
    joint = Joint(
        "j", "revolute", "a", "b", axis=(0.0, 0.0, 1.0), pivot=(1.0, 0.0, 0.0), reference=0.3
    )
    np.testing.assert_allclose(joint.transform(0.3), np.eye(4), atol=1e-15)
    t = joint.transform(0.3 + math.pi)
    np.testing.assert_allclose(t @ [1.0, 0, 0, 1], [1.0, 0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(t @ [0.0, 0, 0, 1], [2.0, 0, 0, 1], atol=1e-15)


def test_chain_and_root() -> None:
    model = planar_2r()
    assert model.root == "base"
    chain = model.chain("base", "hand")
    assert [j.name for j in chain.joints] == ["shoulder", "elbow", "wrist"]
    assert chain.variables == ("shoulder", "elbow")
    assert model.subtree("upper") == ("upper", "fore", "hand")


def test_tip_not_below_base_lists_links() -> None:
    with pytest.raises(
        DescriptionError,
        match=r"rr.urdf: link 'base' is not below link 'fore'; links below 'fore' are: hand",
    ):
        planar_2r().chain("fore", "base")


def test_unknown_link_lists_choices() -> None:
    with pytest.raises(
        DescriptionError,
        match=r"link 'tool9' is not in the description; links are: base, upper, fore, hand",
    ):
        planar_2r().chain("base", "tool9")


def test_mimic_follower_moves_with_leader_and_is_not_a_variable() -> None:
    base = planar_2r()
    follower = Joint(
        "elbow",
        "revolute",
        "upper",
        "fore",
        base.joints[1].origin,
        (0.0, 0.0, 1.0),
        mimic=Mimic("shoulder", -2.0, 0.25),
    )
    model = RobotModel("rr", "rr.urdf", base.links, (base.joints[0], follower, base.joints[2]))
    assert model.chain("base", "hand").variables == ("shoulder",)
    q1 = 0.4
    got = model.link_poses({"shoulder": q1})["hand"]
    want = base.link_poses({"shoulder": q1, "elbow": -2.0 * q1 + 0.25})["hand"]
    np.testing.assert_allclose(got, want, atol=1e-15)


def _model(links, joints):
    return RobotModel("bad", "bad.urdf", tuple(links), tuple(joints))


@pytest.mark.parametrize(
    ("links", "joints", "message"),
    [
        ([Link("a"), Link("a")], [], r"link 'a' is defined twice"),
        ([Link("a", -1.0)], [], r"link 'a' has a negative mass -1.0"),
        ([Link("a", math.nan)], [], r"link 'a' has a non-finite mass"),
        (
            [Link("a"), Link("b")],
            [Joint("j", "revolute", "a", "x")],
            r"joint 'j' names child link 'x'",
        ),
        (
            [Link("a"), Link("b")],
            [Joint("j", "floating", "a", "b")],
            r"joint 'j' has type 'floating'",
        ),  # type: ignore[arg-type]
        (
            [Link("a"), Link("b"), Link("c")],
            [Joint("j", "fixed", "a", "c"), Joint("k", "fixed", "b", "c")],
            r"link 'c' has two parents",
        ),
        (
            [Link("a"), Link("b")],
            [Joint("j", "fixed", "a", "b"), Joint("k", "fixed", "b", "a")],
            r"cycle",
        ),
        (
            [Link("a"), Link("b")],
            [Joint("j", "revolute", "a", "b", axis=(0.0, 0.0, 0.0))],
            r"joint 'j' has axis",
        ),
        (
            [Link("a"), Link("b")],
            [Joint("j", "revolute", "a", "b", as_matrix4(translation([math.inf, 0, 0])))],
            r"joint 'j' has a non-finite origin",
        ),
        (
            [Link("a"), Link("b")],
            [Joint("j", "revolute", "a", "b", mimic=Mimic("ghost"))],
            r"joint 'j' mimics joint 'ghost', which is not defined",
        ),
        (
            [Link("a"), Link("b"), Link("c")],
            [
                Joint("j", "revolute", "a", "b", mimic=Mimic("k")),
                Joint("k", "revolute", "b", "c", mimic=Mimic("j")),
            ],
            r"mimic joints form a loop",
        ),
        ([Link("a"), Link("b")], [], r"2 links have no parent"),
    ],
)
def test_invalid_models_are_refused_with_one_line(links, joints, message) -> None:
    with pytest.raises(DescriptionError, match=message) as info:
        _model(links, joints)
    assert str(info.value).startswith("bad.urdf: ")
    assert "\n" not in str(info.value)
