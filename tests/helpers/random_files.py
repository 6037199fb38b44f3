"""Seeded random robots as URDF and MJCF text, and MuJoCo helpers, shared by the tests.

Every generator returns a description with a chain ``base -> tip`` and more:
fixed joints on the chain, branches hanging off chain links (off-chain joints),
and links past the tip (URDF: a hand with two fingers, the second a mimic; MJCF: a
hand with a sliding finger).
Axes point anywhere; origins mix exact multiples of pi/2 with arbitrary angles;
some links are massless. Numbers are written with ``repr`` (exact round trip).

    random_urdf(seed, n_joints=6, *, branches=2, massless=0.3, mimic_on_chain=False,
                mujoco=True) -> (urdf_text, base, tip)
        ``mujoco=True`` adds ``<mujoco><compiler fusestatic="false" .../></mujoco>`` inside
        ``<robot>`` so MuJoCo keeps every link as a body (and accepts massless links,
        bounded to 1e-14).  Joint types: revolute, continuous, prismatic, fixed.

    random_mjcf(seed, n_bodies=5, *, branches=2, files=False)
        -> (mjcf_text, base, tip)            when files is False
        -> ({name: text, ...}, base, tip)    when files is True: "robot.xml" (first) includes
                                               "parts.xml" (defaults) and "side.xml" (a
                                               branch); write all with write_files(folder, ..)
        Exercises <default> classes, childclass, <frame>, eulerseq, angle="degree",
        quat/axisangle/euler/xyaxes/zaxis orientations, joint pos and ref, several
        joints per body (hinge and slide), bodies without <inertial> (inertia from geoms),
        massless static bodies, unnamed bodies and joints, off-chain ball joints, a free
        body and (files=True) <include>. Chain: "base" -> "tip"; past the tip a "hand"
        with a sliding "finger".

    write_files(folder, files) -> Path of the first file
    mujoco_values(mj_model, rng) -> {joint name: qpos value} for every hinge/slide joint
    mujoco_link_poses(mj_model, values) -> {body name: 4x4 T_world_body} after mj_kinematics
    mujoco_coms(mj_model, values) -> {body name: xipos}
    mujoco_urdf(urdf_text) -> MjModel of a URDF with every link kept as a body
    joint_names(mj_model), body_names(mj_model) -> names with the loader's rule for unnamed
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

HALF_PI_MULTIPLES = (0.0, math.pi / 2, math.pi, -math.pi / 2, -math.pi)


def _r(x: float) -> str:
    return repr(float(x))


def _vec(v) -> str:
    return " ".join(_r(x) for x in v)


def _unit(rng: np.random.Generator) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def _axis(rng: np.random.Generator) -> np.ndarray | None:
    """A random unit axis: principal (signed), arbitrary, or None (the default)."""
    u = rng.random()
    if u < 0.3:
        a = np.zeros(3)
        a[rng.integers(3)] = rng.choice((-1.0, 1.0))
        return a
    if u < 0.85:
        return _unit(rng)
    return None


def _angles(rng: np.random.Generator) -> list[float]:
    return [
        float(rng.choice(HALF_PI_MULTIPLES)) if rng.random() < 0.4 else float(rng.uniform(-3, 3))
        for _ in range(3)
    ]


def _rotation(rng: np.random.Generator) -> np.ndarray:
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _principal_moments(rng: np.random.Generator, mass: float) -> np.ndarray:
    """Moments of a random box: they satisfy the triangle inequality MuJoCo checks."""
    a, b, c = rng.uniform(0.05, 0.5, size=3)
    return mass / 12.0 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])


# -- URDF ------------------------------------------------------------------------
def _urdf_origin(rng: np.random.Generator) -> str:
    u = rng.random()
    if u < 0.1:
        return ""
    xyz = rng.uniform(-0.4, 0.4, size=3)
    if u < 0.25:
        return f'<origin xyz="{_vec(xyz)}"/>'
    return f'<origin xyz="{_vec(xyz)}" rpy="{_vec(_angles(rng))}"/>'


def _urdf_inertial(rng: np.random.Generator) -> str:
    mass = float(rng.uniform(0.1, 5.0))
    moments = _principal_moments(rng, mass)
    if rng.random() < 0.5:
        inertia = np.diag(moments)
    else:  # a full tensor in the inertial frame
        r = _rotation(rng)
        inertia = r @ np.diag(moments) @ r.T
    keys = {
        "ixx": (0, 0),
        "ixy": (0, 1),
        "ixz": (0, 2),
        "iyy": (1, 1),
        "iyz": (1, 2),
        "izz": (2, 2),
    }
    attrs = " ".join(f'{k}="{_r(inertia[i, j])}"' for k, (i, j) in keys.items())
    return f'<inertial>{_urdf_origin(rng)}<mass value="{_r(mass)}"/><inertia {attrs}/></inertial>'


def _urdf_joint(
    rng: np.random.Generator, name: str, jtype: str, parent: str, child: str, mimic: str = ""
) -> str:
    parts = [f'<joint name="{name}" type="{jtype}">', f'<parent link="{parent}"/>']
    parts.append(f'<child link="{child}"/>')
    parts.append(_urdf_origin(rng))
    if jtype != "fixed":
        axis = _axis(rng)
        if axis is not None:
            parts.append(f'<axis xyz="{_vec(axis)}"/>')
    if jtype == "revolute":
        lo, hi = rng.uniform(-3, -0.1), rng.uniform(0.1, 3)
        parts.append(f'<limit lower="{_r(lo)}" upper="{_r(hi)}" effort="10" velocity="1"/>')
    elif jtype == "prismatic":
        lo, hi = rng.uniform(-0.5, -0.01), rng.uniform(0.01, 0.5)
        parts.append(f'<limit lower="{_r(lo)}" upper="{_r(hi)}" effort="10" velocity="1"/>')
    if mimic:
        mult, off = rng.uniform(-2, 2), rng.uniform(-0.3, 0.3)
        parts.append(f'<mimic joint="{mimic}" multiplier="{_r(mult)}" offset="{_r(off)}"/>')
    parts.append("</joint>")
    return "".join(parts)


def random_urdf(
    seed: int,
    n_joints: int = 6,
    *,
    branches: int = 2,
    massless: float = 0.3,
    mimic_on_chain: bool = False,
    mujoco: bool = True,
) -> tuple[str, str, str]:
    """A random URDF robot: (text, base, tip); see the module docstring."""
    rng = np.random.default_rng(seed)
    links: list[str] = ["root", "base"]
    joints: list[str] = [_urdf_joint(rng, "root_to_base", "fixed", "root", "base")]
    chain_links = ["base"]
    movable: list[str] = []
    parent = "base"
    for i in range(1, n_joints + 1):
        if rng.random() < 0.3:  # a fixed joint on the chain
            link = f"fixed{i}"
            joints.append(_urdf_joint(rng, f"fix{i}", "fixed", parent, link))
            links.append(link)
            chain_links.append(link)
            parent = link
        link = f"link{i}"
        jtype = str(rng.choice(("revolute", "continuous", "prismatic"), p=(0.5, 0.25, 0.25)))
        mimic = movable[0] if (mimic_on_chain and i == n_joints and movable) else ""
        joints.append(_urdf_joint(rng, f"j{i}", jtype, parent, link, mimic))
        movable.append(f"j{i}")
        links.append(link)
        chain_links.append(link)
        parent = link
    links.append("tip")
    joints.append(_urdf_joint(rng, "tip_fixed", "fixed", parent, "tip"))
    # past the tip: a hand with two fingers, the second a mimic of the first
    links += ["hand", "finger_a", "finger_b"]
    joints.append(_urdf_joint(rng, "hand_joint", "fixed", "tip", "hand"))
    joints.append(_urdf_joint(rng, "finger_a_joint", "prismatic", "hand", "finger_a"))
    joints.append(
        _urdf_joint(rng, "finger_b_joint", "prismatic", "hand", "finger_b", "finger_a_joint")
    )
    # branches off the chain (and off the root)
    for b in range(branches):
        parent = str(rng.choice(["root", *chain_links]))
        for k in range(int(rng.integers(1, 4))):
            link = f"branch{b}_{k}"
            jtype = str(rng.choice(("revolute", "continuous", "prismatic", "fixed")))
            joints.append(_urdf_joint(rng, f"branch{b}_j{k}", jtype, parent, link))
            links.append(link)
            parent = link
    link_xml = []
    for name in links:
        body = "" if (name == "root" or rng.random() < massless) else _urdf_inertial(rng)
        link_xml.append(f'<link name="{name}">{body}</link>')
    order = rng.permutation(len(joints))
    parts = [f'<robot name="random{seed}">']
    if mujoco:
        parts.append(
            '<mujoco><compiler fusestatic="false" discardvisual="false" boundmass="1e-14" '
            'boundinertia="1e-14"/></mujoco>'
        )
    parts += link_xml
    parts += [joints[i] for i in order]
    parts.append("</robot>")
    return "\n".join(parts) + "\n", "base", "tip"


# -- MuJoCo helpers ----------------------------------------------------------------
def write_files(folder: Path, files: dict[str, str]) -> Path:
    """Write ``files`` (name -> text) into ``folder``; the path of the first one."""
    first = None
    for name, text in files.items():
        path = Path(folder) / name
        path.write_text(text, encoding="utf-8")
        first = first or path
    assert first is not None
    return first


def joint_names(mj_model) -> list[str]:
    """MuJoCo joint names, unnamed ones as ``joint<id>`` (the loader's rule)."""
    import mujoco

    obj = mujoco.mjtObj.mjOBJ_JOINT
    return [mujoco.mj_id2name(mj_model, obj, j) or f"joint{j}" for j in range(mj_model.njnt)]


def body_names(mj_model) -> list[str]:
    """MuJoCo body names, unnamed ones as ``body<id>`` (the loader's rule)."""
    import mujoco

    obj = mujoco.mjtObj.mjOBJ_BODY
    return [mujoco.mj_id2name(mj_model, obj, b) or f"body{b}" for b in range(mj_model.nbody)]


def mujoco_values(mj_model, rng: np.random.Generator) -> dict[str, float]:
    """Random qpos values of every hinge and slide joint, by joint name."""
    import mujoco

    out = {}
    for j, name in enumerate(joint_names(mj_model)):
        if int(mj_model.jnt_type[j]) in (
            int(mujoco.mjtJoint.mjJNT_HINGE),
            int(mujoco.mjtJoint.mjJNT_SLIDE),
        ):
            out[name] = float(mj_model.qpos0[mj_model.jnt_qposadr[j]] + rng.uniform(-3, 3))
    return out


def _mujoco_data(mj_model, values: dict[str, float]):
    import mujoco

    data = mujoco.MjData(mj_model)
    data.qpos[:] = mj_model.qpos0
    ids = {name: j for j, name in enumerate(joint_names(mj_model))}
    for name, value in values.items():
        data.qpos[mj_model.jnt_qposadr[ids[name]]] = value
    mujoco.mj_kinematics(mj_model, data)
    return data


def mujoco_link_poses(mj_model, values: dict[str, float]) -> dict[str, np.ndarray]:
    """``T_world_body`` of every named body after ``mj_kinematics`` at ``values`` (qpos)."""

    data = _mujoco_data(mj_model, values)
    out = {}
    for b, name in enumerate(body_names(mj_model)):
        t = np.eye(4)
        t[:3, :3] = data.xmat[b].reshape(3, 3)
        t[:3, 3] = data.xpos[b]
        out[name] = t
    return out


def mujoco_coms(mj_model, values: dict[str, float]) -> dict[str, np.ndarray]:
    """World position of every body's centre of mass (``xipos``) at ``values``."""

    data = _mujoco_data(mj_model, values)
    return {name: data.xipos[b].copy() for b, name in enumerate(body_names(mj_model))}


# -- MJCF ------------------------------------------------------------------------------
_EULERSEQS = ("xyz", "XYZ", "zyx", "ZYX", "xYz", "zxz", "YXZ")


class _Mjcf:
    """State of one random MJCF: angle unit, random source, counters."""

    def __init__(self, rng: np.random.Generator, degree: bool):
        self.rng = rng
        self.degree = degree

    def angle(self, radians: float) -> float:
        return math.degrees(radians) if self.degree else radians

    def angle_value(self) -> float:
        if self.rng.random() < 0.4:
            return self.angle(float(self.rng.choice(HALF_PI_MULTIPLES)))
        return self.angle(float(self.rng.uniform(-3, 3)))

    def pos(self, scale: float = 0.3) -> str:
        return _vec(self.rng.uniform(-scale, scale, 3))

    def orientation(self) -> str:
        rng = self.rng
        kind = rng.choice(("none", "quat", "axisangle", "euler", "xyaxes", "zaxis"))
        if kind == "quat":
            return f' quat="{_vec(rng.normal(size=4))}"'
        if kind == "axisangle":
            return f' axisangle="{_vec([*_unit(rng), self.angle_value()])}"'
        if kind == "euler":
            return f' euler="{_vec([self.angle_value() for _ in range(3)])}"'
        if kind == "xyaxes":
            x = _unit(rng)
            y = np.cross(x, _unit(rng))
            return f' xyaxes="{_vec(x)} {_vec(y / np.linalg.norm(y))}"'
        if kind == "zaxis":
            return f' zaxis="{_vec(_unit(rng))}"'
        return ""

    def mass(self, moving: bool) -> str:
        """Explicit inertial, or geoms MuJoCo computes inertia from; '' for massless."""
        rng = self.rng
        u = rng.random()
        if not moving and u < 0.2:
            return ""  # a massless static body
        if u < 0.5:
            mass = float(rng.uniform(0.2, 4.0))
            moments = _principal_moments(rng, mass)
            if rng.random() < 0.5:
                shape = f'diaginertia="{_vec(moments)}"{self.orientation()}'
            else:
                r = _rotation(rng)
                full = r @ np.diag(moments) @ r.T
                six = [full[0, 0], full[1, 1], full[2, 2], full[0, 1], full[0, 2], full[1, 2]]
                shape = f'fullinertia="{_vec(six)}"'
            return f'<inertial pos="{self.pos(0.1)}" mass="{_r(mass)}" {shape}/>'
        geoms = []
        for _ in range(int(rng.integers(1, 3))):
            kind = rng.choice(("sphere", "box", "capsule", "cylinder", "ellipsoid"))
            size = {"sphere": 1, "box": 3, "capsule": 2, "cylinder": 2, "ellipsoid": 3}[kind]
            sizes = _vec(rng.uniform(0.02, 0.1, size))
            geoms.append(
                f'<geom type="{kind}" size="{sizes}" pos="{self.pos(0.1)}"{self.orientation()}/>'
            )
        return "".join(geoms)

    def joint(
        self, name: str | None, *, slide: bool | None = None, cls: str = "", inherit: bool = False
    ) -> str:
        """A hinge or slide; with ``inherit`` (a class applies) type and axis may be left out."""
        rng = self.rng
        inherit = inherit or bool(cls)
        slide = bool(rng.random() < 0.3) if slide is None else slide
        attrs = [f'name="{name}"'] if name else []
        if cls:
            attrs.append(f'class="{cls}"')
        if slide:
            attrs.append('type="slide"')
        elif not inherit or rng.random() < 0.5:
            attrs.append('type="hinge"')
        if not inherit or rng.random() < 0.5:
            attrs.append(f'axis="{_vec(rng.normal(size=3))}"')
        if rng.random() < 0.7:
            attrs.append(f'pos="{self.pos(0.2)}"')
        if rng.random() < 0.6:
            ref = rng.uniform(-0.3, 0.3) if slide else self.angle(float(rng.uniform(-1, 1)))
            attrs.append(f'ref="{_r(ref)}"')
        if rng.random() < 0.5:
            lo, hi = (-0.5, 0.5) if slide else (self.angle(-2.5), self.angle(2.5))
            attrs.append(f'range="{_r(lo)} {_r(hi)}"')
        return f"<joint {' '.join(attrs)}/>"


def random_mjcf(
    seed: int, n_bodies: int = 5, *, branches: int = 2, files: bool = False
) -> tuple[str | dict[str, str], str, str]:
    """A random MJCF robot: (text or {file: text}, base, tip); see the module docstring."""
    rng = np.random.default_rng(seed)
    g = _Mjcf(rng, degree=bool(rng.random() < 0.5))
    eulerseq = str(rng.choice(_EULERSEQS))
    arm_axis = _vec(rng.normal(size=3))
    defaults = (
        "<default>"
        '<joint damping="0.1"/><geom density="800"/>'
        f'<default class="arm"><joint type="hinge" axis="{arm_axis}"/>'
        '<default class="slider"><joint type="slide" axis="0 0 1"/></default></default>'
        "</default>"
    )

    def body(name: str | None, inner: str, *, childclass: str = "") -> str:
        attrs = [f'name="{name}"'] if name else []
        if childclass:
            attrs.append(f'childclass="{childclass}"')
        attrs.append(f'pos="{g.pos()}"{g.orientation()}')
        return f"<body {' '.join(attrs)}>{inner}</body>"

    def branch(b: int, depth: int) -> str:
        inner = ""
        if rng.random() < 0.35:
            inner += f'<joint name="ball{b}_{depth}" type="ball" pos="{g.pos(0.1)}"/>'
        elif rng.random() < 0.8:
            inner += g.joint(None if rng.random() < 0.3 else f"branch{b}_j{depth}")
        inner += g.mass(moving=True)
        if depth < int(rng.integers(1, 3)):
            inner += branch(b, depth + 1)
        return body(None if rng.random() < 0.3 else f"branch{b}_{depth}", inner)

    branch_at = {int(rng.integers(0, n_bodies + 1)) for _ in range(branches)}
    # past the tip: a tool body and a hand with a sliding finger
    inner = body("tip", g.mass(moving=False) + body(
        "hand", g.joint("finger", slide=True) + g.mass(moving=True)
    ))  # fmt: skip
    for i in range(n_bodies, 0, -1):
        use_class = rng.random() < 0.5
        nj = int(rng.choice((1, 1, 2, 3)))
        joints = "".join(
            g.joint(
                f"j{i}_{k}" if k or rng.random() < 0.8 else None,
                slide=(True if (use_class and k == 1) else None),
                cls="slider" if (use_class and k == 1) else "",
                inherit=use_class,
            )
            for k in range(nj)
        )
        extra = branch(i, 0) if i in branch_at else ""
        content = joints + g.mass(moving=True) + extra + inner
        if rng.random() < 0.3:  # a child inside a <frame>
            content = joints + g.mass(moving=True) + extra
            content += f'<frame pos="{g.pos()}"{g.orientation()}>{inner}</frame>'
        inner = body(f"b{i}", content, childclass="arm" if use_class else "")
    base_inner = g.mass(moving=False) + inner + (branch(0, 0) if 0 in branch_at else "")
    world = body("base", base_inner)
    world += '<body name="floater" pos="1 2 3"><freejoint name="float"/><geom size="0.1"/></body>'
    compiler = (
        f'<compiler angle="{"degree" if g.degree else "radian"}" eulerseq="{eulerseq}" '
        'autolimits="true" boundmass="1e-14" boundinertia="1e-14"/>'
    )
    if not files:
        text = (
            f'<mujoco model="random{seed}">{compiler}{defaults}'
            f"<worldbody>{world}</worldbody></mujoco>\n"
        )
        return text, "base", "tip"
    side = branch(99, 0)
    main = (
        f'<mujoco model="random{seed}">{compiler}<include file="parts.xml"/>'
        f'<worldbody>{world}<include file="side.xml"/></worldbody></mujoco>\n'
    )
    return (
        {
            "robot.xml": main,
            "parts.xml": f"<mujoco>{defaults}</mujoco>\n",
            "side.xml": f"<mujoco>{side}</mujoco>\n",
        },
        "base",
        "tip",
    )


def mujoco_urdf(text: str):
    """MuJoCo's model of URDF ``text``, with every link kept as a body (no fusing)."""
    import re

    import mujoco

    compiler = (
        '<mujoco><compiler fusestatic="false" discardvisual="false" boundmass="1e-14" '
        'boundinertia="1e-14"/></mujoco>'
    )
    if "<mujoco>" not in text:
        text = re.sub(r"(<robot\b[^>]*>)", r"\1" + compiler, text, count=1)
    return mujoco.MjModel.from_xml_string(text)
