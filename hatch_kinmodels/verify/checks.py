"""Check generated modules against an independent reference before they ship.

URDF and MJCF robots are compared with MuJoCo's compiled model of the same description
(MuJoCo reads URDF too): the tool pose, the geometric Jacobian (``mj_jac`` at the tool
point, rotated into the base frame) and the gravity torques (``mj_rne`` at zero
velocity, i.e. MuJoCo's ``qfrc_bias``, with the spec's gravity vector rotated from the
base frame into the world), at
seeded random configurations. With dynamics: the mass matrix (``mj_crb``/``mj_fullM``,
armature included), the bias at a random velocity (``mj_rne``), the Jacobian's time
derivative (``mj_jacDot``), and the functions against each other (``C qd + g`` is the
bias, inverse dynamics is ``M qdd + bias``, forward dynamics inverts it). With
derivatives: each against fourth-order central differences of the module's own dynamics
and Jacobian (``DERIVATIVE_TOLERANCE`` of the values' scale; by q along ``integrate`` for a
floating base or ball joints, the tangent space). DH robots are
compared with a closed-form numpy product of the DH transforms (pose, Jacobian from the
joint axes, gravity from the link masses), their dynamics functions with each other.

Any difference above ``TOLERANCE`` raises a DescriptionError naming the robot, the
quantity, the joint (for Jacobian columns and torques) and the size of the error.

Which reference a robot gets is its format's answer, ``DescriptionFormat.reference()``:
MuJoCo's compiled model of the description (URDF, xacro, MJCF; see
``describe.urdf.urdf_for_mujoco`` for how a URDF is given to MuJoCo), the closed-form DH
product, or none with a one-line reason (the build says it and ships the module
unverified); ``CHECKS`` compares a module with each kind of reference.
"""

from __future__ import annotations

import math
import types
import warnings
import zlib
from collections.abc import Callable
from typing import Any

import numpy as np

from ..derive import ModelRequest
from ..derive.floating import dof_names
from ..derive.kinds import ordered
from ..describe import Reference
from ..emit.backends import DEFAULT_BACKEND, get_backend
from ..errors import DescriptionError, KinModelsWarning
from ..pipeline.generate import Generated
from ..spec import RobotSpec

TOLERANCE = 1e-9
SAMPLES = 5


def load_module_text(name: str, text: str) -> types.ModuleType:
    """Execute generated module text in a fresh module object (not put in sys.modules)."""
    module = types.ModuleType(f"_kinmodels_verify_{name}")
    exec(compile(text, f"<kinmodels {name}>", "exec"), module.__dict__)
    return module


def load_generated(result: Generated) -> types.ModuleType:
    """The generated module of ``result``, with its compiled extension when it has one
    (loaded from a temporary folder, then removed; not put in sys.modules)."""
    if result.extension is None:
        return load_module_text(result.name, result.text)
    import importlib.util
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory(prefix="hatch-kinmodels-verify-") as folder:
        path = Path(folder, f"{result.name}.py")
        path.write_text(result.text, encoding="utf-8")
        Path(folder, result.extension_file).write_bytes(result.extension)
        spec = importlib.util.spec_from_file_location(f"_kinmodels_verify_{result.name}", path)
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    return module


def sample_configurations(module: types.ModuleType, seed_name: str, count: int) -> np.ndarray:
    """``count`` seeded configurations inside the joint limits (or +-pi / +-0.5 when unlimited)."""
    rng = np.random.default_rng(zlib.crc32(seed_name.encode()))
    n = int(module.NJ)
    lo = np.array(getattr(module, "Q_MIN", [-math.inf] * n), dtype=float)
    hi = np.array(getattr(module, "Q_MAX", [math.inf] * n), dtype=float)
    lo = np.where(np.isfinite(lo), lo, -math.pi)
    hi = np.where(np.isfinite(hi), hi, math.pi)
    return rng.uniform(lo, hi, size=(count, n))


def _fail(
    spec: RobotSpec,
    what: str,
    error: float,
    q: np.ndarray,
    joint: str | None = None,
    label: str = "joint",
) -> None:
    where = f", {label} {joint!r}" if joint else ""
    raise DescriptionError(
        f"{spec.origin}: verify: robot {spec.name!r}: {what}{where} differs from the reference "
        f"by {error:.3g} (> {TOLERANCE:g}) at q = "
        f"{np.array2string(q, precision=6, max_line_width=1 << 20)}"
    )


def _check(
    spec: RobotSpec,
    names: list[str],
    what: str,
    ours: Any,
    reference: np.ndarray,
    q: np.ndarray,
    by: str | None = None,
    label: str = "joint",
) -> None:
    """Fail naming ``what`` (and the ``names`` entry, a joint or a frame, of the worst
    column when ``by`` is "column", of the worst row when "entry") if ``ours`` differs
    from ``reference``."""
    diff = np.abs(np.asarray(ours, dtype=float) - reference)
    if not diff.size or diff.max() <= TOLERANCE:
        return
    joint = None
    if by == "column":
        joint = names[int(np.argmax(diff.max(axis=0)))]
    elif by == "entry":
        joint = names[int(np.unravel_index(np.argmax(diff), diff.shape)[0])]
    _fail(spec, what, float(diff.max()), q, joint, label)


def _compare(
    spec: RobotSpec,
    module: types.ModuleType,
    q: np.ndarray,
    T_ref: np.ndarray,
    J_ref: np.ndarray | None,
    g_ref: np.ndarray | None,
    names: list[str] | None = None,
) -> None:
    """Pose, Jacobian and gravity; ``names`` of the velocity's entries (default: the
    joint variables)."""
    names = list(module.JOINT_NAMES) if names is None else names
    if hasattr(module, "fk"):
        _check(spec, names, "pose", module.fk(q), T_ref, q)
    if J_ref is not None and hasattr(module, "jacobian"):
        _check(spec, names, "Jacobian column", module.jacobian(q), J_ref, q, "column")
    if g_ref is not None and hasattr(module, "gravity"):
        _check(spec, names, "gravity torque", module.gravity(q), g_ref, q, "entry")


def _compare_dynamics(
    spec: RobotSpec,
    module: types.ModuleType,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    M_ref: np.ndarray | None,
    bias_ref: np.ndarray | None,
    Jdot_ref: np.ndarray | None,
    names: list[str] | None = None,
) -> None:
    """The dynamics functions against the reference, and against each other."""
    names = list(module.JOINT_NAMES) if names is None else names
    at = np.concatenate([q, qd])
    if Jdot_ref is not None and hasattr(module, "jacobian_dot"):
        ours = module.jacobian_dot(q, qd)
        _check(spec, names, "Jacobian derivative column", ours, Jdot_ref, at, "column")
    if not hasattr(module, "mass_matrix"):
        return
    M = np.asarray(module.mass_matrix(q))
    if M_ref is not None:
        _check(spec, names, "mass matrix row", M, M_ref, q, "entry")
    _check(spec, names, "mass matrix symmetry, row", M, M.T, q, "entry")
    g = np.asarray(module.gravity(q))
    bias = np.asarray(module.bias(q, qd))
    _check(spec, names, "bias at zero velocity", module.bias(q, 0.0 * qd), g, q, "entry")
    if bias_ref is not None:
        _check(spec, names, "bias torque", bias, bias_ref, at, "entry")
    if hasattr(module, "coriolis_matrix"):  # absent without the "coriolis" kind
        C = np.asarray(module.coriolis_matrix(q, qd))
        _check(spec, names, "Coriolis matrix times qd, row", C @ qd + g, bias, at, "entry")
    tau = np.asarray(module.inverse_dynamics(q, qd, qdd))
    _check(spec, names, "inverse dynamics torque", tau, M @ qdd + bias, at, "entry")
    _check(spec, names, "forward dynamics", module.forward_dynamics(q, qd, tau), qdd, at, "entry")


DERIVATIVE_TOLERANCE = 1e-7
"""Of ``max(1, |finite difference|)``: fourth-order central differences at ``STEP`` are good
to ~1e-10 of the value's scale, so a wrong derivative stands far above it."""
STEP = 1e-3


def _central(
    f: Callable[[np.ndarray], Any],
    x: np.ndarray,
    tangent: Callable[..., np.ndarray] | None = None,
    nv: int = 0,
) -> np.ndarray:
    """``d f / d x`` (direction last) by fourth-order central differences: along ``x + t
    e_k``, or, given ``tangent`` (a module's ``integrate``, for a configuration with a
    floating base or ball joints), along ``tangent(x, e_k, t)``, one direction per velocity
    entry (``nv``): the tangent-space derivative the module's derivatives give."""

    def at(t: float, e: np.ndarray) -> Any:
        return np.asarray(f(x + t * e if tangent is None else tangent(x, e, t)))

    columns = []
    for e in np.eye(len(x) if tangent is None else nv):
        near, far = at(STEP, e) - at(-STEP, e), at(2 * STEP, e) - at(-2 * STEP, e)
        columns.append((8 * near - far) / (12 * STEP))
    return np.stack(columns, axis=-1)


def _compare_derivatives(
    spec: RobotSpec,
    module: types.ModuleType,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    names: list[str] | None = None,
) -> None:
    """The derivatives (``derivatives`` kind) against central differences of the module's
    own dynamics, by q along ``integrate`` when the module has it (a floating base, ball
    joints): the worst velocity entry (column, of ``names``) is named."""
    if not hasattr(module, "inverse_dynamics_derivatives"):
        return
    names = list(module.JOINT_NAMES) if names is None else names
    at = np.concatenate([q, qd])
    tau = np.asarray(module.inverse_dynamics(q, qd, qdd))
    fd = module.forward_dynamics
    tangent = getattr(module, "integrate", None)

    def by_q(f: Callable[[np.ndarray], Any]) -> np.ndarray:
        return _central(f, q, tangent, len(qd))

    pairs = [
        (
            "d tau / d q",
            module.inverse_dynamics_derivatives(q, qd, qdd)[0],
            by_q(lambda x: module.inverse_dynamics(x, qd, qdd)),
        ),
        (
            "d tau / d qd",
            module.inverse_dynamics_derivatives(q, qd, qdd)[1],
            _central(lambda x: module.inverse_dynamics(q, x, qdd), qd),
        ),
        ("d g / d q", module.gravity_derivative(q), by_q(module.gravity)),
    ]
    dq, dqd, minv = module.forward_dynamics_derivatives(q, qd, tau)
    pairs += [
        ("d qdd / d q", dq, by_q(lambda x: fd(x, qd, tau))),
        ("d qdd / d qd", dqd, _central(lambda x: fd(q, x, tau), qd)),
        ("inverse mass matrix", minv, _central(lambda x: fd(q, qd, x), tau)),
    ]
    if hasattr(module, "kinematic_hessian"):
        pairs.append(("kinematic Hessian", module.kinematic_hessian(q), by_q(module.jacobian)))
    for what, ours, reference in pairs:
        scale = max(1.0, float(np.abs(reference).max()))
        diff = np.abs(np.asarray(ours) - reference) / scale
        if diff.max() > DERIVATIVE_TOLERANCE:
            column = names[int(np.unravel_index(np.argmax(diff), diff.shape)[-1])]
            raise DescriptionError(
                f"{spec.origin}: verify: robot {spec.name!r}: {what}, variable {column!r}, "
                f"differs from central differences of the module's own functions by "
                f"{diff.max() * scale:.3g} (> {DERIVATIVE_TOLERANCE:g} of {scale:.3g}) at "
                f"(q, qd) = {np.array2string(at, precision=6)}"
            )


def _compare_centroidal(
    spec: RobotSpec,
    module: types.ModuleType,
    q: np.ndarray,
    qd: np.ndarray,
    com_ref: np.ndarray | None,
    h_ref: np.ndarray | None,
) -> None:
    """The centroidal functions (``centroidal`` kind) against the reference's centre of
    mass and centroidal momentum ``h = A_G qd`` (base frame), and against each other and
    central differences: ``com_jacobian`` is d com / dq, the linear rows of A_G are the mass
    times it, ``centroidal_bias`` is d/dt (A_G qd) at constant qd."""
    if not hasattr(module, "centroidal_momentum_matrix"):
        return
    names = list(module.JOINT_NAMES)
    at = np.concatenate([q, qd])
    A = np.asarray(module.centroidal_momentum_matrix(q))
    Jc = np.asarray(module.com_jacobian(q))
    if com_ref is not None:
        _check(spec, names, "centre of mass", module.com(q), com_ref, q)
    if h_ref is not None:
        _check(spec, names, "centroidal momentum", A @ qd, h_ref, at)
    linear = module.TOTAL_MASS * Jc
    _check(spec, names, "centroidal momentum matrix column", A[:3], linear, q, "column")
    pairs = [
        ("centre-of-mass Jacobian", Jc, _central(module.com, q)),
        (
            "centroidal bias",
            np.asarray(module.centroidal_bias(q, qd))[:, None],
            _central(lambda t: module.centroidal_momentum_matrix(q + t[0] * qd) @ qd, np.zeros(1)),
        ),
    ]
    for what, ours, reference in pairs:
        scale = max(1.0, float(np.abs(reference).max()))
        error = float(np.abs(np.asarray(ours) - reference).max() / scale)
        if error > DERIVATIVE_TOLERANCE:
            raise DescriptionError(
                f"{spec.origin}: verify: robot {spec.name!r}: {what} differs from central "
                f"differences of the module's own functions by {error * scale:.3g} (> "
                f"{DERIVATIVE_TOLERANCE:g} of {scale:.3g}) at (q, qd) = "
                f"{np.array2string(at, precision=6)}"
            )


def _subtree_momentum(mujoco: Any, m: Any, d: Any, roots: list[int], T_wb: np.ndarray):
    """MuJoCo's centre of mass and centroidal momentum of the subtrees ``roots`` (the moving
    bodies nearest the base), in the base frame, after ``mj_subtreeVel``."""
    mujoco.mj_subtreeVel(m, d)
    mass = np.array([m.body_subtreemass[b] for b in roots])
    coms = np.array([d.subtree_com[b] for b in roots])
    com = mass @ coms / mass.sum()
    p = np.array([mb * d.subtree_linvel[b] for mb, b in zip(mass, roots, strict=True)])
    L = sum(
        d.subtree_angmom[b] + np.cross(c - com, pb) for b, c, pb in zip(roots, coms, p, strict=True)
    )
    R = T_wb[:3, :3]
    return R.T @ (com - T_wb[:3, 3]), np.concatenate([R.T @ p.sum(axis=0), R.T @ L])


# -- MuJoCo reference ---------------------------------------------------------------------


def _reference(spec: RobotSpec) -> Reference:
    """The reference the robot's format supplies (MuJoCo's model compiled here)."""
    from ..describe.mjcf import mujoco_warnings_as_python

    try:
        with mujoco_warnings_as_python():
            return spec.format.reference(spec.source)
    except ValueError as exc:
        message = " ".join(str(exc).split())
        raise DescriptionError(
            f"{spec.origin}: verify: MuJoCo cannot compile {spec.source.shown}: {message}"
        ) from None


def verify_mujoco(
    spec: RobotSpec,
    module: types.ModuleType,
    reference: Reference,
    request: ModelRequest,
    samples: int = SAMPLES,
) -> int:
    """Compare ``module`` (made from ``request``: its model and chain) with MuJoCo's model
    of the description (``reference.model``) at ``samples`` configurations; a floating
    module through :func:`verify_floating`."""
    if request.floating:
        return verify_floating(spec, module, reference, request, samples)
    return _verify_fixed(spec, module, reference, request, samples)


def _joint_view(module: types.ModuleType) -> types.SimpleNamespace:
    """A floating module seen as a fixed-base one: the base at the world origin, at rest,
    each function's joint rows and columns (what MuJoCo's model with the base held shows,
    whether it has a free joint or not); only the functions the module has."""
    base_q = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])

    def q_(q):
        return np.concatenate([base_q, q])

    def v_(v):
        return np.concatenate([np.zeros(6), v])

    m = module
    view = {name: getattr(m, name) for name in ("JOINT_NAMES", "NJ", "Q_MIN", "Q_MAX", "FRAMES")}
    functions: dict[str, Callable[..., Any]] = {
        "fk": lambda q: m.fk(q_(q)),
        "jacobian": lambda q: m.jacobian(q_(q))[:, 6:],
        "gravity": lambda q: m.gravity(q_(q))[6:],
        "jacobian_dot": lambda q, qd: m.jacobian_dot(q_(q), v_(qd))[:, 6:],
        "mass_matrix": lambda q: m.mass_matrix(q_(q))[6:, 6:],
        "bias": lambda q, qd: m.bias(q_(q), v_(qd))[6:],
        "coriolis_matrix": lambda q, qd: m.coriolis_matrix(q_(q), v_(qd))[6:, 6:],
        "inverse_dynamics": lambda q, qd, qdd: m.inverse_dynamics(q_(q), v_(qd), v_(qdd))[6:],
        # the joints' accelerations with the base held (the module's own forward dynamics
        # lets the base move; it is checked over the whole state in verify_floating)
        "forward_dynamics": lambda q, qd, tau: np.linalg.solve(
            m.mass_matrix(q_(q))[6:, 6:], tau - m.bias(q_(q), v_(qd))[6:]
        ),
    }
    if hasattr(m, "fk_jacobian_frames"):
        functions["fk_jacobian_frames"] = lambda q: (
            m.fk_jacobian_frames(q_(q))[0],
            m.fk_jacobian_frames(q_(q))[1][:, :, 6:],
        )
    view.update({k: f for k, f in functions.items() if hasattr(m, k)})
    return types.SimpleNamespace(**view)


def verify_floating(
    spec: RobotSpec,
    module: types.ModuleType,
    reference: Reference,
    request: ModelRequest,
    samples: int = SAMPLES,
) -> int:
    """A floating module against MuJoCo: its joint rows and columns with the base held at
    the world origin (``_JointView``, against the model as a fixed base), its own functions
    against each other over the whole state, and, when MuJoCo's model has a free joint on
    the base, every function over the whole state (MuJoCo's quaternion w first, its linear
    velocity in the world frame: ``qvel = T v``, ``T = blockdiag(R, 1, G)``)."""
    import mujoco

    _verify_fixed(spec, _joint_view(module), reference, request, samples)  # type: ignore[arg-type]
    m = reference.model
    from ..describe.mjcf import mujoco_names

    bodies, _ = mujoco_names(m)
    base = bodies.index(request.base) if request.base in bodies else -1
    free = base >= 0 and m.body_jntnum[base] >= 1
    free = free and m.jnt_type[m.body_jntadr[base]] == mujoco.mjtJoint.mjJNT_FREE
    names = list(dof_names(request.model, tuple(module.JOINT_NAMES), True))
    rng = np.random.default_rng(zlib.crc32(f"{spec.name}/floating".encode()))
    d = mujoco.MjData(m)
    nv = int(module.NV)
    lines = [i for i, v in enumerate(module.JOINT_NAMES) if not request.model.joint(v).ball]
    for sample in sample_configurations(module, spec.name, samples):
        q = np.asarray(module.neutral(), dtype=float)  # (unnormalised quaternions: normalised)
        q[:3], q[3:7] = rng.uniform(-1.0, 1.0, 3), rng.normal(size=4)
        q[list(module._LINEAR_Q)] = sample[lines]
        for qi, _ in module._BALLS:
            q[qi : qi + 4] = rng.normal(size=4)
        v, a = rng.uniform(-1.0, 1.0, nv), rng.uniform(-1.0, 1.0, nv)
        at = np.concatenate([q, v])
        if hasattr(module, "mass_matrix"):
            M, bias = np.asarray(module.mass_matrix(q)), np.asarray(module.bias(q, v))
            if hasattr(module, "coriolis_matrix"):  # absent without the "coriolis" kind
                C, g = np.asarray(module.coriolis_matrix(q, v)), np.asarray(module.gravity(q))
                _check(spec, names, "Coriolis matrix times v, row", C @ v + g, bias, at, "entry")
            tau = np.asarray(module.inverse_dynamics(q, v, a))
            _check(spec, names, "inverse dynamics torque", tau, M @ a + bias, at, "entry")
            fd = module.forward_dynamics(q, v, tau)
            _check(spec, names, "forward dynamics", fd, a, at, "entry")
            _compare_derivatives(spec, module, q, v, a, names)  # along integrate
        if free:
            _compare_free(spec, module, m, d, base, names, q, v)
    return samples


def _compare_free(spec, module, m, d, base: int, names, q, v) -> None:
    """Every function of a floating module over the whole state against MuJoCo's model with
    a free joint on the base (the description's own joint order after it)."""
    import mujoco

    if m.nv != module.NV or m.nq != module.NQ:
        raise DescriptionError(
            f"{spec.origin}: verify: robot {spec.name!r}: MuJoCo's model has {m.nq} qpos and "
            f"{m.nv} qvel, the module NQ = {module.NQ} and NV = {module.NV}; a floating module "
            "is compared with a model of exactly its joints"
        )
    qpos, qvel = module.to_mujoco(q, v)
    d.qpos[:], d.qvel[:] = qpos, 0.0
    m.opt.gravity[:] = np.asarray(module.GRAVITY, dtype=float)
    bias = np.zeros(m.nv)
    mujoco.mj_kinematics(m, d)  # not mj_forward: see _verify_fixed
    mujoco.mj_comPos(m, d)
    mujoco.mj_comVel(m, d)
    mujoco.mj_rne(m, d, 0, bias)  # at rest: gravity
    R = d.xmat[base].reshape(3, 3).copy()
    T = np.eye(module.NV)
    T[:3, :3] = R
    if hasattr(module, "fk_jacobian_frames") and module.FRAMES:
        jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        Ts, Js = module.fk_jacobian_frames(q)
        for k, name in enumerate(module.FRAMES):
            b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
            mujoco.mj_jac(m, d, jacp, jacr, d.xpos[b], b)
            ref = np.eye(4)
            ref[:3, :3], ref[:3, 3] = d.xmat[b].reshape(3, 3), d.xpos[b]
            _check(spec, list(module.FRAMES), "pose in the world", Ts[k], ref, q)
            _check(spec, names, f"Jacobian of frame {name!r}", Js[k], np.vstack([jacp, jacr]) @ T,
                   q, "column")  # fmt: skip
    if hasattr(module, "gravity"):
        _check(spec, names, "gravity", module.gravity(q), T.T @ bias, q, "entry")
    if hasattr(module, "mass_matrix"):
        d.qvel[:] = qvel
        mujoco.mj_comVel(m, d)
        mujoco.mj_crb(m, d)
        M_mj = full_inertia(mujoco, m, d)
        mujoco.mj_rne(m, d, 0, bias)
        turn = np.zeros(module.NV)  # d(T v)/dt - T dv/dt: the world velocity turns
        turn[:3] = R @ np.cross(v[3:6], v[:3])
        at = np.concatenate([q, v])
        _check(spec, names, "mass matrix row", module.mass_matrix(q), T.T @ M_mj @ T, q, "entry")
        ref = T.T @ (M_mj @ turn + bias)
        _check(spec, names, "bias", module.bias(q, v), ref, at, "entry")


def _verify_fixed(
    spec: RobotSpec,
    module: types.ModuleType,
    reference: Reference,
    request: ModelRequest,
    samples: int = SAMPLES,
) -> int:
    """``verify_mujoco`` of a fixed-base module."""
    m = reference.model
    import mujoco

    from ..describe.mjcf import mujoco_names

    robot = request.model
    d = mujoco.MjData(m)
    bodies, joints = mujoco_names(m)
    body_ids = {name: i for i, name in enumerate(bodies)}
    joint_ids = {name: i for i, name in enumerate(joints)}

    def body(name: str) -> int:
        bid = body_ids.get(name, -1)
        if bid < 0 and name == robot.root:
            return 0
        if bid < 0:
            raise DescriptionError(
                f"{spec.origin}: verify: robot {spec.name!r}: body {name!r} is not in MuJoCo's "
                "model of the description"
            )
        return bid

    def joint(name: str) -> int:
        jid = joint_ids.get(name, -1)
        if jid < 0:
            raise DescriptionError(
                f"{spec.origin}: verify: robot {spec.name!r}: joint {name!r} is not in MuJoCo's "
                "model of the description"
            )
        return jid

    base, tip = request.base, request.tip
    base_id, tip_id = body(base), body(tip)
    frame_ids = [body(name) for name in getattr(module, "FRAMES", ())]
    variables = list(module.JOINT_NAMES)
    # every movable joint of the description: (mujoco qpos adr, dof adr, leader, mult, offset)
    coupled: list[tuple[int, int, str, float, float]] = []
    moved: set[int] = set()  # the bodies they move
    for j in robot.joints:
        if not j.movable:
            continue
        leader, mult, off = robot.mimic_root(j) if j.mimic else (j.name, 1.0, 0.0)
        if leader in variables:
            jid = joint(j.name)
            coupled.append((int(m.jnt_qposadr[jid]), int(m.jnt_dofadr[jid]), leader, mult, off))
            moved.add(int(m.jnt_bodyid[jid]))
    tcp = np.eye(4) if spec.tcp is None else np.array(spec.tcp.matrix())
    g_base = np.array(spec.gravity)
    jacp = np.zeros((3, m.nv))
    jacr = np.zeros((3, m.nv))
    bias = np.zeros(m.nv)
    # where each variable is in q and in a velocity (a ball joint: 4 and 3 entries)
    q_at, v_at, balls, nq, n = {}, {}, set(), 0, 0
    for name in variables:
        q_at[name], v_at[name] = nq, n
        nq, n = nq + robot.joint(name).nq, n + robot.joint(name).nv
        if robot.joint(name).ball:
            balls.add(name)
    G = np.zeros((m.nv, n))  # dof rates from the variables' rates (mimic multipliers)
    for _, dof, leader, mult, _ in coupled:
        for k in range(3 if leader in balls else 1):
            G[dof + k, v_at[leader] + k] += mult
    armature = np.zeros((n, n))
    for name, value in zip(variables, spec.armature or (), strict=False):
        armature[v_at[name], v_at[name]] = value
    names = list(dof_names(robot, tuple(variables), False))

    def under_moved(b: int) -> bool:
        b = int(m.body_parentid[b])
        while b > 0 and b not in moved:
            b = int(m.body_parentid[b])
        return b > 0

    roots = sorted(b for b in moved if not under_moved(b))  # the moving bodies nearest the base
    rng = np.random.default_rng(zlib.crc32(f"{spec.name}/rates".encode()))
    for sample in sample_configurations(module, spec.name, samples):
        values: dict[str, Any] = dict(zip(variables, sample, strict=True))
        q = sample
        if balls:  # a random unit quaternion (x, y, z, w) for each ball joint
            q = np.zeros(nq)
            for name in variables:
                if name in balls:
                    quat = rng.normal(size=4)
                    values[name] = quat / math.sqrt(float(quat @ quat))
                    q[q_at[name] : q_at[name] + 4] = values[name]
                else:
                    q[q_at[name]] = values[name]
        d.qpos[:] = m.qpos0
        d.qvel[:] = 0.0
        for qadr, _, leader, mult, off in coupled:
            if leader in balls:  # MuJoCo's w first
                x, y, z, w = values[leader]
                d.qpos[qadr : qadr + 4] = (w, x, y, z)
            else:
                d.qpos[qadr] = mult * values[leader] + off
        mujoco.mj_kinematics(m, d)
        R_wb = d.xmat[base_id].reshape(3, 3).copy()
        T_wb = np.eye(4)
        T_wb[:3, :3], T_wb[:3, 3] = R_wb, d.xpos[base_id]
        T_wt = np.eye(4)
        T_wt[:3, :3], T_wt[:3, 3] = d.xmat[tip_id].reshape(3, 3), d.xpos[tip_id]
        T_w_tool = T_wt @ tcp
        T_ref = np.linalg.inv(T_wb) @ T_w_tool
        m.opt.gravity[:] = R_wb @ g_base
        # kinematics, com quantities and RNE at zero velocity: the bias force is gravity.
        # (Not mj_forward: factorising a near-singular mass matrix makes MuJoCo write
        # MUJOCO_LOG.TXT into the working folder, the project root during a build.)
        mujoco.mj_comPos(m, d)
        mujoco.mj_comVel(m, d)  # zero velocity: no velocity left over from the last sample
        mujoco.mj_rne(m, d, 0, bias)
        mujoco.mj_jac(m, d, jacp, jacr, T_w_tool[:3, 3], tip_id)
        J_ref = np.vstack([R_wb.T @ jacp, R_wb.T @ jacr]) @ G
        g_ref = G.T @ bias
        _compare(spec, module, q, T_ref, J_ref, g_ref, names)
        if frame_ids and hasattr(module, "fk_jacobian_frames"):
            Ts, Js = [], []
            for fid in frame_ids:
                T_wf = np.eye(4)
                T_wf[:3, :3], T_wf[:3, 3] = d.xmat[fid].reshape(3, 3), d.xpos[fid]
                Ts.append(np.linalg.inv(T_wb) @ T_wf)
                mujoco.mj_jac(m, d, jacp, jacr, d.xpos[fid], fid)
                Js.append(np.vstack([R_wb.T @ jacp, R_wb.T @ jacr]) @ G)
            T_frames, J_frames = module.fk_jacobian_frames(q)
            frames = list(module.FRAMES)
            _check(spec, frames, "pose", T_frames, np.array(Ts), q, "entry", "frame")
            _check(spec, frames, "Jacobian", J_frames, np.array(Js), q, "entry", "frame")
        qd, qdd = rng.uniform(-1.0, 1.0, n), rng.uniform(-1.0, 1.0, n)
        d.qvel[:] = G @ qd
        mujoco.mj_comVel(m, d)
        Jdot_ref = None
        if hasattr(mujoco, "mj_jacDot"):
            mujoco.mj_jacDot(m, d, jacp, jacr, T_w_tool[:3, 3], tip_id)
            Jdot_ref = np.vstack([R_wb.T @ jacp, R_wb.T @ jacr]) @ G
        mujoco.mj_crb(m, d)  # the joint-space inertia, armature included
        full = full_inertia(mujoco, m, d)
        mujoco.mj_rne(m, d, 0, bias)  # qfrc_bias at this velocity
        M_ref = G.T @ full @ G + armature
        _compare_dynamics(spec, module, q, qd, qdd, M_ref, G.T @ bias, Jdot_ref, names)
        _compare_derivatives(spec, module, q, qd, qdd, names)
        if hasattr(module, "com") and module.NQ == module.NV:  # ball joints: not yet
            com_ref, h_ref = _subtree_momentum(mujoco, m, d, roots, T_wb)
            _compare_centroidal(spec, module, q, qd, com_ref, h_ref)
    return samples


def full_inertia(mujoco: Any, m: Any, d: Any, full: np.ndarray | None = None) -> np.ndarray:
    """MuJoCo's joint-space inertia as a dense matrix, written into ``full`` when given
    (``mj_fullM`` changed its arguments in MuJoCo 4)."""
    if full is None:
        full = np.zeros((m.nv, m.nv))
    try:
        mujoco.mj_fullM(m, d, full)  # MuJoCo >= 4
    except TypeError:
        mujoco.mj_fullM(m, full, d.qM)
    return full


# -- DH reference ----------------------------------------------------------------------------


def dh_reference(spec: RobotSpec, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Closed-form (T_base_tool, J (6 x n), gravity torques) of a DH robot at ``q``."""
    from ..describe.dh import frame_matrix
    from ..model.transforms import rot_x, rot_z

    dh = spec.source.table
    assert dh is not None
    n = len(dh.a)

    def tr(x: float, y: float, z: float) -> np.ndarray:
        t = np.eye(4)
        t[:3, 3] = (x, y, z)
        return t

    def rot(r: np.ndarray) -> np.ndarray:
        t = np.eye(4)
        t[:3, :3] = r
        return t

    T = frame_matrix(dh.base)
    axes: list[tuple[np.ndarray, np.ndarray]] = []  # (z axis, origin) of each joint, base frame
    frames: list[np.ndarray] = []  # T_base_link<i> for i = 1..n
    for i in range(n):
        theta = dh.theta[i] + (q[i] if dh.joints[i] == "R" else 0.0)
        d = dh.d[i] + (q[i] if dh.joints[i] == "P" else 0.0)
        if dh.convention == "standard":
            axes.append((T[:3, 2].copy(), T[:3, 3].copy()))
            T = T @ rot(rot_z(theta)) @ tr(0, 0, d) @ tr(dh.a[i], 0, 0) @ rot(rot_x(dh.alpha[i]))
        else:
            T = T @ rot(rot_x(dh.alpha[i])) @ tr(dh.a[i], 0, 0)
            axes.append((T[:3, 2].copy(), T[:3, 3].copy()))
            T = T @ rot(rot_z(theta)) @ tr(0, 0, d)
        frames.append(T.copy())
    T_tool = T @ frame_matrix(dh.tool)
    if spec.tcp is not None:
        T_tool = T_tool @ np.array(spec.tcp.matrix())

    def point_jacobian(point: np.ndarray, upto: int) -> np.ndarray:
        J = np.zeros((6, n))
        for k in range(upto):
            z, o = axes[k]
            if dh.joints[k] == "R":
                J[:3, k] = np.cross(z, point - o)
                J[3:, k] = z
            else:
                J[:3, k] = z
        return J

    J = point_jacobian(T_tool[:3, 3], n)
    g = np.zeros(n)
    if dh.masses is not None:
        coms = dh.coms or ((0.0, 0.0, 0.0),) * n
        for i in range(n):
            p = frames[i][:3, :3] @ np.array(coms[i]) + frames[i][:3, 3]
            g -= dh.masses[i] * point_jacobian(p, i + 1)[:3].T @ np.array(spec.gravity)
    return T_tool, J, g


def verify_dh(
    spec: RobotSpec,
    module: types.ModuleType,
    reference: Reference,
    request: ModelRequest,
    samples: int = SAMPLES,
) -> int:
    """Compare a DH robot's module with the closed-form DH product (and its dynamics with
    each other: no closed form of the DH table's C or bias is at hand)."""
    rng = np.random.default_rng(zlib.crc32(f"{spec.name}/rates".encode()))
    for q in sample_configurations(module, spec.name, samples):
        T_ref, J_ref, g_ref = dh_reference(spec, q)
        _compare(spec, module, q, T_ref, J_ref, g_ref)
        n = len(q)
        qd, qdd = rng.uniform(-1.0, 1.0, n), rng.uniform(-1.0, 1.0, n)
        _compare_dynamics(spec, module, q, qd, qdd, None, None, None)
        _compare_derivatives(spec, module, q, qd, qdd)
        _compare_centroidal(spec, module, q, qd, None, None)
    return samples


def verify_ik(spec: RobotSpec, module: types.ModuleType, samples: int = SAMPLES) -> None:
    """``ik`` against the module's ``fk`` (itself just compared with the reference): at
    each sampled configuration every solution reproduces the pose (the position, for a
    3-joint chain) and the configuration is among the solutions (revolute angles modulo
    2 pi)."""
    held = [j[0] for j in getattr(module, "_IK_FREE", ())]
    for q in sample_configurations(module, f"{spec.name}/ik", samples):
        T = module.fk(q)
        free = {"free": q[held]} if held else {}  # held joints ([ik] free) at q's values
        solutions = module.ik(T, q_near=q, limits=False, **free)
        part = (slice(0, 3), 3) if module.IK_CLASS.startswith("position") else ...
        errors = [float(np.abs((module.fk(s) - T)[part]).max()) for s in solutions]
        if errors and max(errors) > TOLERANCE:
            _fail(spec, "the pose of an ik solution", max(errors), q)
        gaps = np.abs((solutions - q + math.pi) % (2 * math.pi) - math.pi)
        nearest = float(gaps.max(axis=1).min()) if len(solutions) else math.inf
        if nearest > 1e-8:
            _fail(spec, "the nearest ik solution", nearest, q)


CHECKS: dict[str, Callable[[RobotSpec, types.ModuleType, Reference, ModelRequest], int]] = {
    "mujoco": verify_mujoco,
    "closed-form": verify_dh,
}
"""How a module is compared with each kind of reference a format supplies (``Reference``);
a format with none (``"none"``) is not verified, and the build says why."""


def verify_all(
    spec: RobotSpec, generated: str | Generated, display: Callable[[str], None] | None = None
) -> None:
    """Verify one generated module: its text, or a pipeline result (whose compiled
    functions are checked for a backend that compiles, and whose model and chain, as the
    pipeline resolved them, are used as they are). DescriptionError when it differs from
    the reference."""
    from ..pipeline.generate import build_request

    if isinstance(generated, str):
        module, request = load_module_text(spec.name, generated), None
    else:
        module, request = load_generated(generated), generated.request
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", KinModelsWarning)  # said when it was generated
        reference = _reference(spec)
        if reference.kind == "none":
            if display is not None:
                display(f"kinmodels: {spec.name} not verified: {reference.reason}")
            return
        if request is None:  # module text alone: resolve what the pipeline resolved
            request = build_request(spec)
        count = CHECKS[reference.kind](spec, module, reference, request)
        if "ik" in request.kinds:
            verify_ik(spec, module)
    if display is not None:
        checks = [c for kind in ordered(request.kinds) for c in kind.checks]
        if getattr(module, "FRAMES", ()) and "kinematics" in request.kinds:
            checks.insert(checks.index("Jacobian") + 1, "frames")
        checked = ", ".join(checks)  # what the module's kinds hold (derive.kinds)
        backend = get_backend(getattr(module, "BACKEND", DEFAULT_BACKEND))
        compiled = "" if backend.name == DEFAULT_BACKEND else f", {backend.title}"
        display(
            f"kinmodels: verified {spec.name}{compiled} against {reference.title} at {count} "
            f"configurations ({checked} within {TOLERANCE:g})"
        )
