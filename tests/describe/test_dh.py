"""load_dh: standard and modified DH against closed-form products and published robots."""

from __future__ import annotations

import math
import re
import sys

import numpy as np
import pytest

from tests.helpers import REPO

if sys.version_info >= (3, 11):
    pass
else:  # pragma: no cover
    pass

from hatch_kinmodels.errors import SpecError
from tests.helpers.robots import dh_robot


def standard(a, alpha, d, theta):
    """Closed form of Rz(theta) Tz(d) Tx(a) Rx(alpha)."""
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0, sa, ca, d],
            [0, 0, 0, 1],
        ]
    )


def modified(a, alpha, d, theta):
    """Closed form of Rx(alpha) Tx(a) Rz(theta) Tz(d) (Craig)."""
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array(
        [
            [ct, -st, 0, a],
            [st * ca, ct * ca, -sa, -sa * d],
            [st * sa, ct * sa, ca, ca * d],
            [0, 0, 0, 1],
        ]
    )


def random_rigid(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    t = np.eye(4)
    t[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    t[:3, 3] = rng.uniform(-1, 1, 3)
    return t


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("seed", range(6))
def test_random_tables_match_closed_form(convention, seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 8))
    a, d = rng.uniform(-1, 1, n), rng.uniform(-1, 1, n)
    alpha = rng.choice([0.0, math.pi / 2, -math.pi / 2, 1.3, -0.4], n)
    theta = rng.uniform(-3, 3, n)
    joints = "".join(rng.choice(["R", "P"], n))
    base, tool = random_rigid(rng), random_rigid(rng)
    masses = rng.uniform(0, 3, n)
    coms = rng.uniform(-0.2, 0.2, (n, 3))
    table = dict(
        a=list(a), alpha=list(alpha), d=list(d), theta=list(theta), joints=joints,
        convention=convention, base=base.tolist(), tool=tool.tolist(), masses=list(masses),
        coms=coms.tolist(),
    )  # fmt: skip
    model = dh_robot(table, name="arm")
    chain = model.chain("base", "tool")
    assert chain.variables == tuple(f"joint{i}" for i in range(1, n + 1))
    form = standard if convention == "standard" else modified
    for _ in range(4):
        q = rng.uniform(-3, 3, n)
        poses = model.link_poses({f"joint{i + 1}": q[i] for i in range(n)})
        t = base.copy()
        np.testing.assert_allclose(poses["link0"], t, rtol=0, atol=1e-12)
        for i in range(n):
            if joints[i] == "R":
                t = t @ form(a[i], alpha[i], d[i], theta[i] + q[i])
            else:
                t = t @ form(a[i], alpha[i], d[i] + q[i], theta[i])
            np.testing.assert_allclose(poses[f"link{i + 1}"], t, rtol=0, atol=1e-12)
        np.testing.assert_allclose(poses["tool"], t @ tool, rtol=0, atol=1e-12)
    for i in range(n):
        link = model.link(f"link{i + 1}")
        assert link.mass == masses[i] and link.com == tuple(coms[i])
    for joint in model.joints:
        if joint.movable:
            assert joint.type == (
                "revolute" if joints[int(joint.name[5:]) - 1] == "R" else "prismatic"
            )


PUMA560 = dict(  # Corke, Robotics Toolbox p560 (standard DH)
    a=[0, 0.4318, 0.0203, 0, 0, 0],
    alpha=[math.pi / 2, 0, -math.pi / 2, math.pi / 2, -math.pi / 2, 0],
    d=[0, 0, 0.15005, 0.4318, 0, 0],
)
UR5 = dict(  # Universal Robots published DH parameters
    a=[0, -0.425, -0.39225, 0, 0, 0],
    alpha=[math.pi / 2, 0, 0, math.pi / 2, -math.pi / 2, 0],
    d=[0.089159, 0, 0, 0.10915, 0.09465, 0.0823],
)


def test_puma560_zero_pose():
    t = dh_robot(PUMA560).link_poses()["tool"]
    np.testing.assert_allclose(t[:3, 3], [0.4521, -0.15005, 0.4318], rtol=0, atol=1e-12)
    assert np.array_equal(t[:3, :3], np.eye(3))  # quarter turns are exact


def test_ur5_zero_and_elbow_pose():
    model = dh_robot(UR5)
    t = model.link_poses()["tool"]
    np.testing.assert_allclose(t[:3, 3], [-0.81725, -0.19145, -0.005491], rtol=0, atol=1e-12)
    t = model.link_poses({"joint2": -math.pi / 2})["tool"]  # arm straight up
    np.testing.assert_allclose(
        t[:3, 3], [-0.09465, -0.19145, 0.089159 + 0.81725], rtol=0, atol=1e-12
    )


def test_modified_equals_shifted_standard():
    """Standard rows (a_i, alpha_i) are modified rows shifted by one, the last in the tool."""
    n = len(PUMA560["a"])
    last = standard(PUMA560["a"][-1], PUMA560["alpha"][-1], 0.0, 0.0)
    mod = dict(
        a=[0.0, *PUMA560["a"][:-1]],
        alpha=[0.0, *PUMA560["alpha"][:-1]],
        d=PUMA560["d"],
        convention="modified",
        tool=last.tolist(),
    )
    rng = np.random.default_rng(1)
    for _ in range(5):
        values = {f"joint{i + 1}": v for i, v in enumerate(rng.uniform(-3, 3, n))}
        np.testing.assert_allclose(
            dh_robot(mod).link_poses(values)["tool"],
            dh_robot(PUMA560).link_poses(values)["tool"],
            rtol=0,
            atol=1e-12,
        )


def test_link_names_and_synthetic_links():
    model = dh_robot(dict(a=[1, 2], alpha=[0, 0], d=[0, 0]))
    names = [link.name for link in model.links]
    assert names == ["base", "link0", "link0/joint1", "link1", "link1/joint2", "link2", "tool"]
    assert model.root == "base"
    model = dh_robot(dict(a=[1, 2], alpha=[0, 0], d=[0, 0], convention="modified"))
    assert [link.name for link in model.links] == ["base", "link0", "link1", "link2", "tool"]
    assert model.name == "dh" and model.source == "<dh>"


BAD = [
    (dict(a=[0] * 6, alpha=[0] * 5, d=[0] * 6), r"alpha` .* has 5 entries but `a` has 6"),
    (dict(a=[0] * 2, alpha=[0] * 2, d=[0] * 3), r"d` .* has 3 entries but `a` has 2"),
    (dict(a=[0] * 2, alpha=[0] * 2, d=[0] * 2, theta=[0]), r"theta` .* has 1 entries"),
    (dict(a=[0] * 2, alpha=[0] * 2, d=[0] * 2, joints="RX"), r"joints` .* letter\(s\) 'X'"),
    (dict(a=[0] * 2, alpha=[0] * 2, d=[0] * 2, joints="R"), r"joints` .* has 1 letters but"),
    (dict(a=[0, math.nan], alpha=[0] * 2, d=[0] * 2), r"a` .* item 1 must be a finite number"),
    (dict(a=[0, 1], alpha=[0, "x"], d=[0] * 2), r"alpha` .* item 1 must be a number, not a str"),
    (dict(a=[0, 1], alpha=[0, 0], d=[0, True]), r"d` .* item 1 must be a number, not a bool"),
    (dict(a=[], alpha=[], d=[]), r"a` .* is empty"),
    (dict(a=1, alpha=[0], d=[0]), r"a` .* must be an array of numbers, not an integer"),
    (dict(a=[1], alpha=[0], d=[0], convention="craig"), r"convention` .* is 'craig'; valid"),
    (dict(a=[1], alpha=[0], d=[0], masses=[-1.0]), r"masses` .* item 0 is negative"),
    (dict(a=[1], alpha=[0], d=[0], masses=[1, 2]), r"masses` .* has 2 entries"),
    (dict(a=[1], alpha=[0], d=[0], coms=[[0, 0]]), r"coms` .* item 0 must hold exactly 3"),
    (dict(a=[1], alpha=[0], d=[0], coms=[[0, 0, 0]]), r"coms` .* without `masses`"),
    (dict(a=[1], alpha=[0], d=[0], coms=[0, 0, 0]), r"coms` .* array of \[x, y, z\] arrays"),
    (dict(a=[1], alpha=[0], d=[0], masses=[1], coms=[]), r"coms` .* has 0 entries .* \[x, y, z\]"),
    (
        dict(a=[1], alpha=[0], d=[0], masses=[1], inertias=[[1, 1, 1]]),
        r"inertias` .* item 0 must hold exactly 6 numbers, not 3",
    ),
    (
        dict(a=[1], alpha=[0], d=[0], masses=[1], inertias=[[1, 1, -5, 0, 0, 0]]),
        r"inertias` .* item 0 is not a physical inertia",
    ),
    (
        dict(a=[1], alpha=[0], d=[0], inertias=[[1, 1, 1, 0, 0, 0]]),
        r"inertias` .* without `masses`",
    ),
    (dict(a=[1], alpha=[0], d=[0], base=[[1, 0, 0]]), r"base` .* must be a table with `xyz`"),
    (dict(a=[1], alpha=[0], d=[0], tool=(2 * np.eye(4)).tolist()), r"tool` .* 4x4 rigid"),
    (
        dict(
            a=[1],
            alpha=[0],
            d=[0],
            tool=[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, math.inf], [0, 0, 0, 1]],
        ),
        r"tool` .* item \[2\]\[3\] must be a finite number",
    ),
    (dict(a=[1], alpha=[0], d=[0], alhpa=[0]), r"unknown key `.*alhpa` .*did you mean `.*alpha`"),
]


@pytest.mark.parametrize(("table", "message"), BAD)
def test_bad_tables_same_message_from_spec_and_seed(tmp_path, table, message):
    """One reader, one message: a spec's [dh] table and the seed's dict fail alike."""
    from hatch_kinmodels import gen_models
    from hatch_kinmodels.spec import load_hook_config

    config = {"output": "pkg/models", "robots": [{"name": "r", "dh": table}]}
    with pytest.raises(SpecError, match=message) as from_spec:
        load_hook_config(config, tmp_path)
    with pytest.raises(SpecError, match=message) as from_seed:
        gen_models.gen_kinmodel_dh({**table, "name": "r"}, filename=str(tmp_path / "m.py"))
    spec_text, seed_text = str(from_spec.value), str(from_seed.value)
    assert "\n" not in spec_text and "robots[0].dh." in spec_text
    assert "gen_kinmodel_dh" in seed_text
    # the same words, but for where the table is
    where = (
        r"pyproject.toml: | of build hook `kinmodels`( in pyproject.toml)?"
        r"| in the robot dict of gen_kinmodel_dh"
    )
    same = lambda text: re.sub(where, "", text).replace("robots[0].dh.", "")  # noqa: E731
    assert same(spec_text) == same(seed_text)
    assert not (tmp_path / "m.py").exists()


def test_spec_and_seed_accept_the_same_tables(tmp_path):
    """What either path accepted before is accepted by both, with the same table."""
    from hatch_kinmodels import gen_models
    from hatch_kinmodels.spec import load_hook_config

    tables = [
        dict(a=[0.1, 0.2], alpha=[0.5, 0], d=[0.3, 0], joints="rp"),
        dict(a=[0.1, 0.2], alpha=[0.5, 0], d=[0.3, 0], joints=["R", "P"], theta=[0.1, 0.2]),
        dict(a=(0.1, 0.2), alpha=np.array([0.5, 0.0]), d=[0.3, 0], convention="modified"),
        dict(a=[0.1], alpha=[0.5], d=[0.3], base={"xyz": [0, 0, 1]}, tool=np.eye(4).tolist()),
        dict(a=[0.1], alpha=[0.5], d=[0.3], masses=[2.0], coms=[[0.1, 0, 0]]),
    ]
    for i, table in enumerate(tables):
        config = {"output": "pkg/models", "robots": [{"name": f"r{i}", "dh": table}]}
        (robot,) = load_hook_config(config, tmp_path).robots
        out = tmp_path / f"m{i}.py"
        gen_models.gen_kinmodel_dh({**table, "name": f"r{i}", "nj": len(table["a"])}, str(out))
        seed = load_module(out)
        q = np.linspace(0.1, 0.7, len(table["a"]))
        from hatch_kinmodels.verify.checks import dh_reference

        T, J, _ = dh_reference(robot, q)
        x, J_seed = getattr(seed, f"kinmodel_r{i}")(q, out="T")
        np.testing.assert_allclose(x, T, rtol=0, atol=1e-12)
        np.testing.assert_allclose(J_seed, J, rtol=0, atol=1e-12)


def load_module(path):
    import importlib.util

    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_spec_puma560_toml():
    """The repository's Puma 560 spec (its table in a TOML file of its own), read as users do."""
    from hatch_kinmodels.pipeline.generate import load_model
    from hatch_kinmodels.spec import load_spec_file

    root = REPO
    spec = load_spec_file(root / "robot_specs" / "puma560.toml", root=root)
    dh = spec.source.table
    assert dh is not None
    assert list(dh.a) == PUMA560["a"] and list(dh.d) == PUMA560["d"]
    np.testing.assert_allclose(dh.alpha, PUMA560["alpha"], rtol=0, atol=0)
    model = load_model(spec)
    np.testing.assert_allclose(
        model.link_poses()["tool"][:3, 3], [0.4521, -0.15005, 0.4318], rtol=0, atol=1e-12
    )
    assert model.link("link2").mass == 17.4 and model.link("link2").com == (-0.3638, 0.006, 0.2275)
