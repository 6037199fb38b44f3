"""Benchmark: this project's generated models against the seed, Pinocchio and MuJoCo.

Run ``python benchmarks/bench.py`` (``--quick`` for a short run, ``--help`` for the
options). It prints one Markdown report: the machine, a side-by-side table for a
7-joint Franka Panda (panda_link0 -> panda_link8), per call and over a batch, with
this project's two backends as their own columns (``backend = "python"`` and ``"c"``,
generated from the same routines in the same run), the largest difference of each
competitor from this project's numbers (so a fast wrong answer shows), then
generation time and operation counts by number of joints.

Competitors that are not installed are shown as "not installed". The seed is
robotblockset's ``gen_models`` (``pip install robotblockset``).
Timings are the best of several repeats (``timeit``), in microseconds.
"""

from __future__ import annotations

import argparse
import ast
import contextlib
import importlib.util
import io
import math
import os
import platform
import sys
import tempfile
import time
import timeit
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from panda_dh import write_panda_urdf  # noqa: E402

from hatch_kinmodels.verify.checks import full_inertia  # noqa: E402

BASE, TIP = "panda_link0", "panda_link8"
JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
NA = "not installed"


# -- measuring ----------------------------------------------------------------------


def per_call(fn: Callable[[], object], repeat: int = 5) -> float:
    """Best time of one call of ``fn`` in seconds (timeit autorange, best of ``repeat``)."""
    timer = timeit.Timer(fn)
    number, _ = timer.autorange()
    return min(timer.repeat(repeat=repeat, number=number)) / number


def once(fn: Callable[[], object], repeat: int = 5) -> float:
    """Best time of ``fn`` in seconds over ``repeat`` runs (for long calls)."""
    best = math.inf
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def import_file(path: Path, name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


_MATH_CALLS = {"sin", "cos", "sqrt", "tan", "atan2", "exp", "pow"}


def count_ops(source: str, prefixes: tuple[str, ...]) -> int:
    """Arithmetic operations in the functions whose names start with ``prefixes``.

    Counts binary operators, unary minus and calls of math functions (sin, cos, ...);
    this is what one evaluation costs, whatever printer wrote the code.
    """
    total = 0
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.FunctionDef) and node.name.startswith(prefixes):
            for sub in ast.walk(node):
                if isinstance(sub, ast.BinOp) or (
                    isinstance(sub, ast.UnaryOp) and isinstance(sub.op, ast.USub)
                ):
                    total += 1
                elif isinstance(sub, ast.Call):
                    func = sub.func
                    name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
                    total += name in _MATH_CALLS
    return total


@dataclass
class Result:
    """One competitor's column: seconds (or a note) per row."""

    name: str
    fk_call: float | str = NA
    grav_call: float | str = NA
    mass_call: float | str = NA
    fk_batch: float | str = NA
    grav_batch: float | str = NA
    generation: float | str = "-"
    ops: str = "-"
    kin_diff: float | str = "-"
    grav_diff: float | str = "-"
    mass_diff: float | str = "-"


def warm_up_urdf(tmp: Path) -> Path:
    """A 2-joint chain to generate once before timing, so that imports are not timed."""
    path = tmp / "warm.urdf"
    path.write_text(random_chain_urdf(2, seed=99), encoding="utf-8")
    return path


def _clear_sympy_cache() -> None:
    """Empty sympy's expression cache so one generation does not reuse another's work."""
    from sympy.core.cache import clear_cache

    clear_cache()


# -- this project -------------------------------------------------------------------


def generate_ours(
    urdf: Path,
    name: str,
    base: str,
    tip: str,
    backend: str = "python",
    dynamics: bool = False,
    frames: bool = False,
    *,
    out: Path,
    derivatives: bool = False,
    coriolis: bool = False,
) -> tuple[str, Path]:
    """(module source, module path) for ``urdf`` from base to tip: kinematics and gravity
    (and dynamics; with ``frames``, every link below the base is a frame), for ``backend``,
    written below the scratch folder ``out``; the C backend's extension is compiled beside
    it."""
    from hatch_kinmodels.derive import ModelRequest
    from hatch_kinmodels.describe import get_format

    model = get_format("urdf").load_file(urdf, shown=urdf.name)
    links = tuple(model.subtree(base)[1:]) if frames else ()
    request = ModelRequest(
        name=name,
        model=model,
        base=base,
        tip=tip,
        kinds=frozenset(
            {
                "kinematics",
                "gravity",
                *(["dynamics"] if dynamics else []),
                *(["coriolis"] if coriolis else []),
                *(["derivatives"] if derivatives else []),
            }
        ),
        frames=links,
    )
    return write_module(request, backend, out)


def write_module(request: Any, backend: str, out: Path, derivation: Any = None) -> tuple[str, Path]:
    """(module source, module path) of ``request`` for ``backend`` in ``out/<name>-<backend>``
    (the C backend's extension compiled beside it)."""
    from hatch_kinmodels.emit import emit_sources

    name = request.name
    text, c_source = emit_sources(request, backend, derivation)
    folder = out / f"{name}-{backend}"
    folder.mkdir(exist_ok=True)
    if c_source is not None:
        from hatch_kinmodels.emit.backends import extension_name
        from hatch_kinmodels.pipeline.toolchain import compile_extension, find_toolchain

        toolchain = find_toolchain()
        binary = compile_extension(toolchain, extension_name(name), c_source)
        (folder / f"{extension_name(name)}{toolchain.suffix}").write_bytes(binary)
    path = folder / f"{name}.py"
    path.write_text(text, encoding="utf-8")
    return text, path


def timed_c_module(request: Any, tmp: Path, start: float) -> tuple[Any, float, float, float]:
    """(C module, generation, C emission, compilation: CPU seconds) of ``request``: the
    generation counts from ``start`` (process time) to the Python module's text, the
    compilation is the compiler's CPU; the module is written below ``tmp`` and imported."""
    from hatch_kinmodels.derive import derive
    from hatch_kinmodels.emit import emit_sources
    from hatch_kinmodels.emit.backends import extension_name
    from hatch_kinmodels.pipeline.toolchain import compile_extension, find_toolchain

    name = request.name
    derivation = derive(request)
    emit_sources(request, "python", derivation)
    generation = time.process_time() - start
    begin = time.process_time()
    text, c_source = emit_sources(request, "c", derivation)
    emit_c = time.process_time() - begin
    before = _child_cpu()
    toolchain = find_toolchain()
    binary = compile_extension(toolchain, extension_name(name), c_source)
    compiled = _child_cpu() - before
    folder = tmp / f"{name}-c"
    folder.mkdir(exist_ok=True)
    (folder / f"{extension_name(name)}{toolchain.suffix}").write_bytes(binary)
    (folder / f"{name}.py").write_text(text, encoding="utf-8")
    return import_file(folder / f"{name}.py", f"kin_{name}_c"), generation, emit_c, compiled


BACKEND_NAMES = {"python": "hatch-kinmodels (Python)", "c": "hatch-kinmodels (C)"}


def bench_ours(
    urdf: Path, tmp: Path, qs: np.ndarray, big: np.ndarray, backend: str = "python"
) -> tuple[Result, Any]:
    res = Result(BACKEND_NAMES[backend])
    warm = warm_up_urdf(tmp)
    generate_ours(warm, "warm", "l0", "l2", backend, out=tmp)  # imports (sympy, compiler) not timed
    _clear_sympy_cache()
    local = tmp / backend
    local.mkdir(exist_ok=True)
    copy = local / urdf.name
    copy.write_bytes(urdf.read_bytes())
    start = time.perf_counter()
    source, path = generate_ours(copy, "panda", BASE, TIP, backend, dynamics=True, out=local)
    res.generation = time.perf_counter() - start
    res.ops = (
        f"{count_ops(source, ('kinmodel_',))} + {count_ops(source, ('gravmodel_',))}"
        if backend == "python"
        else "(compiled)"
    )
    mod = import_file(path, f"kin_panda_{backend}")
    q = qs[0]
    res.fk_call = per_call(lambda: mod.kinmodel_panda(q, out="pR"))
    res.grav_call = per_call(lambda: mod.gravity(q))
    res.mass_call = per_call(lambda: mod.mass_matrix(q))
    res.fk_batch = once(lambda: mod.fk_jacobian(big)) / len(big)
    res.grav_batch = once(lambda: mod.gravity(big)) / len(big)

    def reference(q: np.ndarray) -> tuple[np.ndarray, ...]:
        p, r, j = mod.kinmodel_panda(q, out="pR")
        g, m = mod.gravmodel_panda(q), mod.mass_matrix(q)
        return np.asarray(p), np.asarray(r), np.asarray(j), np.asarray(g), np.asarray(m)

    # the batch must give the scalar path's numbers
    p_b, r_b, j_b = (np.asarray(x) for x in _fk_parts(mod.fk_jacobian(big[:5])))
    g_b, m_b = np.asarray(mod.gravity(big[:5])), np.asarray(mod.mass_matrix(big[:5]))
    kin, grav, mass = [], [], []
    for i in range(5):
        p, r, j, g, m = reference(big[i])
        kin += [np.abs(p_b[i] - p).max(), np.abs(r_b[i] - r).max(), np.abs(j_b[i] - j).max()]
        grav.append(np.abs(g_b[i] - g).max())
        mass.append(np.abs(m_b[i] - m).max())
    res.kin_diff, res.grav_diff, res.mass_diff = max(kin), max(grav), max(mass)
    return res, reference


def against(res: Result, ref: Any, other: Any, qs: np.ndarray) -> None:
    """The largest differences of ``other`` (a reference function) from ``ref``."""
    kin, grav, mass = [], [], []
    for q in qs:
        theirs, ours = other(q), ref(q)
        kin += [np.abs(a - b).max() for a, b in zip(theirs[:3], ours[:3], strict=True)]
        grav.append(np.abs(theirs[3] - ours[3]).max())
        mass.append(np.abs(theirs[4] - ours[4]).max())
    res.kin_diff, res.grav_diff, res.mass_diff = max(kin), max(grav), max(mass)


def _fk_parts(out: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(p, R, J) batches from ``fk_jacobian``'s result: (T, J) with T (N,4,4), or (p, R, J)."""
    if len(out) == 3:
        return out[0], out[1], out[2]
    t, j = out
    t = np.asarray(t)
    return t[:, :3, 3], t[:, :3, :3], j


# -- the seed (robotblockset gen_models) ---------------------------------------------


def bench_seed(urdf: Path, tmp: Path, qs: np.ndarray, big: np.ndarray, ref: Any) -> Result:
    res = Result("seed (robotblockset)")
    try:
        from robotblockset import gen_models
    except ImportError:
        return res

    def generate(path: Path, urdf: Path, base: str, tip: str) -> None:
        with contextlib.redirect_stdout(io.StringIO()):  # the seed prints what it wrote
            gen_models.gen_kinmodel_urdf(
                "panda", str(urdf), initial_link=base, final_link=tip, filename=str(path)
            )
            gen_models.gen_gravmodel_urdf(
                "panda", str(urdf), initial_link=base, final_link=tip, filename=str(path)
            )

    generate(tmp / "seed_warm.py", warm_up_urdf(tmp), "l0", "l2")  # imports not timed
    _clear_sympy_cache()
    path = tmp / "seed_panda.py"
    start = time.perf_counter()
    generate(path, urdf, BASE, TIP)
    res.generation = time.perf_counter() - start
    source = path.read_text(encoding="utf-8")
    res.ops = f"{count_ops(source, ('kinmodel_',))} + {count_ops(source, ('gravmodel_',))}"
    mod = import_file(path, "seed_panda")
    q = qs[0]
    res.fk_call = per_call(lambda: mod.kinmodel_panda(q, out="pR"))
    res.grav_call = per_call(lambda: mod.gravmodel_panda(q))
    some = big[: max(1, len(big) // 10)]  # the seed is slow: loop over a tenth

    def loop_fk() -> None:
        for qi in some:
            mod.kinmodel_panda(qi, out="pR")

    def loop_grav() -> None:
        for qi in some:
            mod.gravmodel_panda(qi)

    res.fk_batch = once(loop_fk, 1) / len(some)
    res.grav_batch = once(loop_grav, 1) / len(some)
    res.mass_call = "-"
    if ref is not None:
        kin, grav = [], []
        for qi in qs:
            p, r, j = mod.kinmodel_panda(qi, out="pR")
            p0, r0, j0, g0, _ = ref(qi)
            kin += [np.abs(np.asarray(x) - y).max() for x, y in ((p, p0), (r, r0), (j, j0))]
            grav.append(np.abs(np.asarray(mod.gravmodel_panda(qi)) - g0).max())
        res.kin_diff, res.grav_diff = max(kin), max(grav)
    return res


# -- Pinocchio ------------------------------------------------------------------------


def bench_pinocchio(urdf: Path, qs: np.ndarray, big: np.ndarray, ref: Any) -> Result:
    res = Result("Pinocchio")
    try:
        import pinocchio as pin
    except ImportError:
        return res
    full = pin.buildModelFromUrdf(str(urdf))
    # lock every joint off the chain (the hand's fingers) at zero: a 7-joint model
    locked = [i for i in range(1, full.njoints) if full.names[i] not in JOINTS]
    model = pin.buildReducedModel(full, locked, pin.neutral(full)) if locked else full
    data = model.createData()
    fid = model.getFrameId(TIP)
    frame = pin.LOCAL_WORLD_ALIGNED
    fk, upd, jac = pin.forwardKinematics, pin.updateFramePlacement, pin.computeFrameJacobian
    grav = pin.computeGeneralizedGravity

    def pose_jac(q: np.ndarray) -> Any:
        fk(model, data, q)
        upd(model, data, fid)
        return jac(model, data, q, fid, frame)

    crba = pin.crba
    q = qs[0]
    res.fk_call = per_call(lambda: pose_jac(q))
    res.grav_call = per_call(lambda: grav(model, data, q))
    res.mass_call = per_call(lambda: crba(model, data, q))

    def loop_fk() -> None:
        for qi in big:
            pose_jac(qi)

    def loop_grav() -> None:
        for qi in big:
            grav(model, data, qi)

    res.fk_batch = once(loop_fk) / len(big)
    res.grav_batch = once(loop_grav) / len(big)

    def theirs(qi: np.ndarray) -> tuple[np.ndarray, ...]:
        j = pose_jac(qi)
        m = data.oMf[fid]
        upper = np.triu(crba(model, data, qi))  # crba fills the upper triangle
        mass = upper + np.triu(upper, 1).T
        g = grav(model, data, qi)
        return m.translation.copy(), m.rotation.copy(), j.copy(), g.copy(), mass

    if ref is not None:
        against(res, ref, theirs, qs)
    return res


# -- MuJoCo ---------------------------------------------------------------------------


def bench_mujoco(urdf: Path, qs: np.ndarray, big: np.ndarray, ref: Any) -> Result:
    res = Result("MuJoCo")
    try:
        import mujoco
    except ImportError:
        return res
    text = urdf.read_text(encoding="utf-8")
    text = _with_compiler(text)  # keep panda_link8 as a body
    model = mujoco.MjModel.from_xml_string(text)
    data = mujoco.MjData(model)
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, TIP)
    # joints off the chain (the fingers) stay at zero; q fills the chain joints' qpos
    qadr = np.array([model.joint(name).qposadr[0] for name in JOINTS])
    dofs = np.array([model.joint(name).dofadr[0] for name in JOINTS])
    jacp = np.zeros((3, model.nv))
    jacr = np.zeros((3, model.nv))
    bias = np.zeros(model.nv)
    kin, jac, com, rne = mujoco.mj_kinematics, mujoco.mj_jacBody, mujoco.mj_comPos, mujoco.mj_rne

    def pose_jac(q: np.ndarray) -> None:
        data.qpos[qadr] = q
        kin(model, data)
        com(model, data)  # mj_jacBody needs cdof
        jac(model, data, jacp, jacr, body)

    def gravity(q: np.ndarray) -> None:  # qvel = 0: the bias force is gravity alone
        data.qpos[qadr] = q
        kin(model, data)
        com(model, data)
        rne(model, data, 0, bias)

    full = np.zeros((model.nv, model.nv))

    def mass_matrix(q: np.ndarray) -> None:
        data.qpos[qadr] = q
        kin(model, data)
        com(model, data)
        mujoco.mj_crb(model, data)

    q = qs[0]
    res.fk_call = per_call(lambda: pose_jac(q))
    res.grav_call = per_call(lambda: gravity(q))
    res.mass_call = per_call(lambda: mass_matrix(q))

    def loop_fk() -> None:
        for qi in big:
            pose_jac(qi)

    def loop_grav() -> None:
        for qi in big:
            gravity(qi)

    res.fk_batch = once(loop_fk) / len(big)
    res.grav_batch = once(loop_grav) / len(big)

    def theirs(qi: np.ndarray) -> tuple[np.ndarray, ...]:
        pose_jac(qi)
        p, r = data.xpos[body].copy(), data.xmat[body].reshape(3, 3).copy()
        j = np.vstack([jacp, jacr])[:, dofs]
        gravity(qi)
        g = bias[dofs].copy()
        mass_matrix(qi)
        full_inertia(mujoco, model, data, full)
        return p, r, j, g, full[np.ix_(dofs, dofs)].copy()

    if ref is not None:
        against(res, ref, theirs, qs)
    return res


def _with_compiler(urdf_text: str) -> str:
    """The URDF with MuJoCo's ``<mujoco><compiler fusestatic="false"/></mujoco>`` extension."""
    head, sep, tail = urdf_text.partition("<robot")
    close = tail.index(">") + 1
    extension = '<mujoco><compiler fusestatic="false" discardvisual="true"/></mujoco>'
    return head + sep + tail[:close] + extension + tail[close:]


# -- dynamics ---------------------------------------------------------------------------

DYNAMICS_ROWS = ("mass matrix", "inverse dynamics", "forward dynamics")


@dataclass
class DynamicsResult:
    """One competitor's dynamics column: (one call, batch per config) seconds per row."""

    name: str
    calls: dict[str, tuple[float | str, float | str]]
    diff: float | str = "-"


def _pinocchio_arm(urdf: Path) -> tuple[Any, Any] | None:
    """Pinocchio's model of the Panda reduced to its 7 arm joints, or None."""
    try:
        import pinocchio as pin
    except ImportError:
        return None
    full = pin.buildModelFromUrdf(str(urdf))
    locked = [i for i in range(1, full.njoints) if full.names[i] not in JOINTS]
    model = pin.buildReducedModel(full, locked, pin.neutral(full)) if locked else full
    return pin, model


def bench_dynamics(
    urdf: Path, tmp: Path, qs: np.ndarray, big: np.ndarray
) -> tuple[list[DynamicsResult], float | str, str]:
    """mass_matrix / inverse_dynamics / forward_dynamics against crba / rnea / aba and
    MuJoCo's mj_crb, mj_rne and the factorised solve; also generation time and op counts."""
    rng = np.random.default_rng(11)
    qds, qdds = rng.uniform(-1, 1, qs.shape), rng.uniform(-1, 1, qs.shape)
    big_qd, big_x = rng.uniform(-1, 1, big.shape), rng.uniform(-1, 1, big.shape)
    _clear_sympy_cache()
    start = time.perf_counter()
    source, path = generate_ours(urdf, "pandad", BASE, TIP, dynamics=True, out=tmp)
    generation = time.perf_counter() - start
    ops = ", ".join(
        f"{name} {count_ops(source, (name,))}"
        for name in ("mass_matrix", "bias", "inverse_dynamics", "forward_dynamics")
    )
    _clear_sympy_cache()
    start = time.perf_counter()
    with_c, _ = generate_ours(urdf, "pandacc", BASE, TIP, dynamics=True, coriolis=True, out=tmp)
    with_coriolis = time.perf_counter() - start
    ops += f"; with coriolis: {with_coriolis:.2f} s, coriolis_matrix "
    ops += str(count_ops(with_c, ("coriolis_matrix",)))
    mod = import_file(path, "dyn_panda")
    results = [_ours_dynamics(BACKEND_NAMES["python"], mod, qs, qds, qdds, big, big_qd, big_x)]
    try:
        _, c_path = generate_ours(urdf, "pandadc", BASE, TIP, "c", dynamics=True, out=tmp)
        c_mod = import_file(c_path, "dyn_panda_c")
        results.append(_ours_dynamics(BACKEND_NAMES["c"], c_mod, qs, qds, qdds, big, big_qd, big_x))
    except Exception as exc:  # no C compiler here: the row says so
        print(f"  C backend unavailable: {exc}", file=sys.stderr)
        results.append(DynamicsResult(BACKEND_NAMES["c"], {k: (NA, NA) for k in DYNAMICS_ROWS}))
    q, qd, x = qs[0], qds[0], qdds[0]
    arm = _pinocchio_arm(urdf)
    if arm is None:
        results.append(DynamicsResult("Pinocchio", {k: (NA, NA) for k in DYNAMICS_ROWS}))
    else:
        pin, model = arm
        data = model.createData()

        def loop(fn: Callable[[np.ndarray, np.ndarray, np.ndarray], Any]) -> float:
            def run() -> None:
                for k in range(len(big)):
                    fn(big[k], big_qd[k], big_x[k])

            return once(run) / len(big)

        crba = lambda a, b, c: pin.crba(model, data, a)  # noqa: E731
        rnea = lambda a, b, c: pin.rnea(model, data, a, b, c)  # noqa: E731
        aba = lambda a, b, c: pin.aba(model, data, a, b, c)  # noqa: E731
        pin_result = DynamicsResult(
            "Pinocchio",
            {
                "mass matrix": (per_call(lambda: crba(q, qd, x)), loop(crba)),
                "inverse dynamics": (per_call(lambda: rnea(q, qd, x)), loop(rnea)),
                "forward dynamics": (per_call(lambda: aba(q, qd, x)), loop(aba)),
            },
        )
        diffs = []
        for i in range(len(qs)):
            M = pin.crba(model, data, qs[i])
            M = np.triu(M) + np.triu(M, 1).T
            diffs.append(np.abs(M - mod.mass_matrix(qs[i])).max())
            tau = pin.rnea(model, data, qs[i], qds[i], qdds[i])
            diffs.append(np.abs(tau - mod.inverse_dynamics(qs[i], qds[i], qdds[i])).max())
            qdd = pin.aba(model, data, qs[i], qds[i], qdds[i])
            diffs.append(np.abs(qdd - mod.forward_dynamics(qs[i], qds[i], qdds[i])).max())
        pin_result.diff = float(max(diffs))
        results.append(pin_result)
    results.append(_mujoco_dynamics(urdf, mod, qs, qds, qdds, big, big_qd, big_x))
    return results, generation, ops


def _ours_dynamics(label, mod, qs, qds, qdds, big, big_qd, big_x) -> DynamicsResult:
    """One backend's dynamics timings, its batch checked against its own single calls."""
    q, qd, x = qs[0], qds[0], qdds[0]
    ours = DynamicsResult(
        label,
        {
            "mass matrix": (
                per_call(lambda: mod.mass_matrix(q)),
                once(lambda: mod.mass_matrix(big)) / len(big),
            ),
            "inverse dynamics": (
                per_call(lambda: mod.inverse_dynamics(q, qd, x)),
                once(lambda: mod.inverse_dynamics(big, big_qd, big_x)) / len(big),
            ),
            "forward dynamics": (
                per_call(lambda: mod.forward_dynamics(q, qd, x)),
                once(lambda: mod.forward_dynamics(big, big_qd, big_x)) / len(big),
            ),
        },
    )
    ours.diff = max(
        float(np.abs(mod.inverse_dynamics(big[:5], big_qd[:5], big_x[:5])[i]
                     - mod.inverse_dynamics(big[i], big_qd[i], big_x[i])).max())
        for i in range(5)
    )  # fmt: skip
    return ours


def _mujoco_dynamics(urdf, mod, qs, qds, qdds, big, big_qd, big_x) -> DynamicsResult:
    try:
        import mujoco
    except ImportError:
        return DynamicsResult("MuJoCo", {k: (NA, NA) for k in DYNAMICS_ROWS})
    model = mujoco.MjModel.from_xml_string(_with_compiler(urdf.read_text(encoding="utf-8")))
    data = mujoco.MjData(model)
    qadr = np.array([model.joint(name).qposadr[0] for name in JOINTS])
    dofs = np.array([model.joint(name).dofadr[0] for name in JOINTS])
    full = np.zeros((model.nv, model.nv))
    bias = np.zeros(model.nv)
    acc = np.zeros(model.nv)

    def set_state(q: np.ndarray, qd: np.ndarray) -> None:
        data.qpos[qadr] = q
        data.qvel[dofs] = qd
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)

    def mass(q: np.ndarray, qd: np.ndarray, x: np.ndarray) -> np.ndarray:
        set_state(q, qd)
        mujoco.mj_crb(model, data)
        full_inertia(mujoco, model, data, full)
        return full[np.ix_(dofs, dofs)]

    def inverse(q: np.ndarray, qd: np.ndarray, x: np.ndarray) -> np.ndarray:
        set_state(q, qd)
        mujoco.mj_comVel(model, data)
        data.qacc[:] = 0.0
        data.qacc[dofs] = x
        mujoco.mj_rne(model, data, 1, bias)
        return bias[dofs]

    def forward(q: np.ndarray, qd: np.ndarray, x: np.ndarray) -> np.ndarray:
        set_state(q, qd)
        mujoco.mj_comVel(model, data)
        mujoco.mj_crb(model, data)
        mujoco.mj_factorM(model, data)
        mujoco.mj_rne(model, data, 0, bias)
        rhs = -bias
        rhs[dofs] += x
        mujoco.mj_solveM(model, data, acc.reshape(1, -1), rhs.reshape(1, -1))
        return acc[dofs]

    def loop(fn: Callable[..., Any]) -> float:
        def run() -> None:
            for k in range(len(big)):
                fn(big[k], big_qd[k], big_x[k])

        return once(run) / len(big)

    q, qd, x = qs[0], qds[0], qdds[0]
    result = DynamicsResult(
        "MuJoCo",
        {
            "mass matrix": (per_call(lambda: mass(q, qd, x)), loop(mass)),
            "inverse dynamics": (per_call(lambda: inverse(q, qd, x)), loop(inverse)),
            "forward dynamics": (per_call(lambda: forward(q, qd, x)), loop(forward)),
        },
    )
    diffs = [
        np.abs(mass(q_, qd_, x_) - mod.mass_matrix(q_)).max()
        for q_, qd_, x_ in zip(qs, qds, qdds, strict=True)
    ]
    result.diff = float(max(diffs))  # the fingers' rotors are in MuJoCo's M, not ours
    return result


def dynamics_table(results: list[DynamicsResult], n_batch: int) -> str:
    head = "| | " + " | ".join(r.name for r in results) + " |"
    rule = "|---" * (len(results) + 1) + "|"
    rows = []
    for row in DYNAMICS_ROWS:
        rows.append((f"{row}, one call (us)", [us(r.calls[row][0]) for r in results]))
        rows.append(
            (f"{row}, batch of {n_batch} (us per config)", [us(r.calls[row][1]) for r in results])
        )
    rows.append(("max abs difference (M, tau, qdd)", [_sci(r.diff) for r in results]))
    return "\n".join([head, rule, *(f"| {k} | " + " | ".join(v) + " |" for k, v in rows)])


# -- frames ---------------------------------------------------------------------------


def bench_frames(urdf: Path, tmp: Path, big: np.ndarray) -> dict[str, Any]:
    """The Panda with every link below the base a frame: batched ``fk_frames`` against a
    Python loop over Pinocchio's forwardKinematics + updateFramePlacements (all frames)."""
    _clear_sympy_cache()
    start = time.perf_counter()
    _, path = generate_ours(urdf, "pandaf", BASE, TIP, frames=True, out=tmp)
    out: dict[str, Any] = {"generation": time.perf_counter() - start}
    mod = import_file(path, "frames_panda")
    out["frames"] = len(mod.FRAMES)
    out["joints"] = mod.NJ  # the arm and the gripper (its second finger mimics the first)
    rng = np.random.default_rng(5)
    qs = np.hstack([big, rng.uniform(0.0, 0.04, (len(big), mod.NJ - big.shape[1]))])
    out["ours_batch"] = once(lambda: mod.fk_frames(qs)) / len(qs)
    out["ours_call"] = per_call(lambda: mod.fk_frames(qs[0]))
    try:
        _, c_path = generate_ours(urdf, "pandafc", BASE, TIP, "c", frames=True, out=tmp)
        c_mod = import_file(c_path, "frames_panda_c")
        out["c_batch"] = once(lambda: c_mod.fk_frames(qs)) / len(qs)
        out["c_call"] = per_call(lambda: c_mod.fk_frames(qs[0]))
        out["c_diff"] = float(np.abs(c_mod.fk_frames(qs[:50]) - mod.fk_frames(qs[:50])).max())
    except Exception as exc:  # no C compiler here
        print(f"  C backend unavailable: {exc}", file=sys.stderr)
        out["c_batch"] = out["c_call"] = out["c_diff"] = NA
    try:
        import pinocchio as pin
    except ImportError:
        out["pin_loop"] = out["pin_call"] = out["diff"] = NA
        return out
    model = pin.buildModelFromUrdf(str(urdf))  # every joint: the fingers move too
    data = model.createData()
    names = [*list(mod.JOINT_NAMES), "panda_finger_joint2"]
    order = [model.joints[model.getJointId(n)].idx_q for n in names]
    full = np.zeros((len(qs), model.nq))
    full[:, order] = np.hstack([qs, qs[:, -1:]])  # the second finger mimics the first

    def placements(q: np.ndarray) -> None:
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)

    def loop() -> None:
        for q in full:
            placements(q)

    out["pin_loop"] = once(loop) / len(full)
    out["pin_call"] = per_call(lambda: placements(full[0]))
    placements(full[0])
    ids = [model.getFrameId(name) for name in mod.FRAMES]
    T = mod.fk_frames(qs[0])
    out["diff"] = float(
        max(np.abs(data.oMf[i].homogeneous - T[k]).max() for k, i in enumerate(ids))
    )
    return out


def random_tree_urdf(n_links: int, seed: int) -> str:
    """A random tree of ``n_links`` links: each link hangs on a random earlier one by a
    revolute joint (axes along x, y or z, random positions, right angles)."""
    rng = np.random.default_rng(seed)
    lines = ['<?xml version="1.0"?>', f'<robot name="tree{n_links}">', '<link name="l0"/>']
    for i in range(1, n_links + 1):
        parent = int(rng.integers(max(0, i - 4), i))  # bushy but deep
        xyz = " ".join(f"{v:.4f}" for v in rng.uniform(-0.3, 0.3, 3))
        rpy = " ".join(repr(float(v)) for v in rng.choice([0.0, math.pi / 2, -math.pi / 2], 3))
        axis = ["1 0 0", "0 1 0", "0 0 1"][int(rng.integers(3))]
        com = " ".join(f"{v:.4f}" for v in rng.uniform(-0.1, 0.1, 3))
        lines += [
            f'<link name="l{i}"><inertial><origin xyz="{com}"/><mass value="'
            f'{rng.uniform(0.5, 3):.3f}"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" '
            'ixz="0" iyz="0"/></inertial></link>',
            f'<joint name="j{i}" type="revolute"><parent link="l{parent}"/><child link="l{i}"/>'
            f'<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
            '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>',
        ]
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def tree_generation(tmp: Path, n_links: int) -> tuple[float, int]:
    """Seconds to generate a random tree with every link a frame (kinematics + gravity)."""
    path = tmp / f"tree{n_links}.urdf"
    path.write_text(random_tree_urdf(n_links, seed=n_links), encoding="utf-8")
    _clear_sympy_cache()
    start = time.perf_counter()
    source, _ = generate_ours(path, f"tree{n_links}", "l0", f"l{n_links}", frames=True, out=tmp)
    return time.perf_counter() - start, count_ops(source, ("fk_jacobian_frames",))


# -- scaling --------------------------------------------------------------------------


def random_chain_urdf(n: int, seed: int) -> str:
    """A serial chain of ``n`` revolute joints: axes along x, y or z, origins at random
    positions and right angles, random masses and centres of mass."""
    rng = np.random.default_rng(seed)
    lines = ['<?xml version="1.0"?>', f'<robot name="chain{n}">', '<link name="l0"/>']
    for i in range(1, n + 1):
        xyz = " ".join(f"{v:.4f}" for v in rng.uniform(-0.3, 0.3, 3))
        # quarter turns written in full (as URDF exporters do), so they stay exact
        rpy = " ".join(
            repr(float(v)) for v in (rng.choice([0.0, math.pi / 2, -math.pi / 2]) for _ in range(3))
        )
        axis = ["1 0 0", "0 1 0", "0 0 1"][int(rng.integers(3))]
        com = " ".join(f"{v:.4f}" for v in rng.uniform(-0.1, 0.1, 3))
        lines += [
            f'<link name="l{i}"><inertial><origin xyz="{com}"/><mass value="'
            f'{rng.uniform(0.5, 3):.3f}"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" '
            'ixz="0" iyz="0"/></inertial></link>',
            f'<joint name="j{i}" type="revolute"><parent link="l{i - 1}"/><child link="l{i}"/>'
            f'<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
            '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>',
        ]
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def scaling(
    tmp: Path, sizes: list[int], dynamics: bool = False, derivatives: bool = False
) -> list[tuple[int, str, str]]:
    """(joints, seconds, operations) of this project's generation for random chains (with
    ``derivatives``: dynamics and derivatives, the derivatives' operations)."""
    rows = []
    for n in sizes:
        path = tmp / f"chain{n}.urdf"
        path.write_text(random_chain_urdf(n, seed=n), encoding="utf-8")
        _clear_sympy_cache()
        start = time.perf_counter()
        source, _ = generate_ours(
            path,
            f"chain{n}",
            "l0",
            f"l{n}",
            dynamics=dynamics or derivatives,
            out=tmp,
            derivatives=derivatives,
            coriolis=dynamics and not derivatives,
        )
        seconds = time.perf_counter() - start
        if derivatives:
            ops = " / ".join(str(count_ops(source, (name,))) for name in DERIVATIVE_ROWS)
        elif dynamics:
            ops = " / ".join(
                str(count_ops(source, (name,)))
                for name in (
                    "mass_matrix",
                    "coriolis_matrix",
                    "inverse_dynamics",
                    "forward_dynamics",
                )
            )
        else:
            ops = f"{count_ops(source, ('kinmodel_',))} + {count_ops(source, ('gravmodel_',))}"
        rows.append((n, f"{seconds:.2f}", ops))
        what = "with derivatives " if derivatives else "with dynamics " if dynamics else ""
        print(f"  generated {n} joints {what}in {seconds:.2f} s", file=sys.stderr)
    return rows


# -- growth by number of joints --------------------------------------------------------

GROWTH_FUNCTIONS = ("mass_matrix", "bias", "inverse_dynamics", "forward_dynamics")
"""The functions of ``"dynamics"`` whose operations the growth table counts (with the frames'
``fk_jacobian_frames`` for a family whose every link is a frame)."""


@dataclass(frozen=True)
class Family:
    """Random robots of one shape for the growth table: ``urdf(n, seed)`` writes one with
    ``n`` joints; ``frames``: every link a frame; ``compile``: the C backend's compilation
    is timed too. A floating-base family is one more entry of ``FAMILIES``."""

    name: str
    urdf: Callable[[int, int], str]
    frames: bool = False
    compile: bool = False
    floating: bool = False


FAMILIES = (
    Family("chain", random_chain_urdf),
    Family("tree", random_tree_urdf, frames=True, compile=True),
    Family("floating tree", random_tree_urdf, frames=True, compile=True, floating=True),
)
"""The columns of the growth table: serial chains (tip only), fixed-base trees with every
link a frame (``random_tree_urdf``) and the same trees on a floating base (NV = n + 6)."""


@dataclass
class GrowthCell:
    """One family at one size: generation seconds (CPU), operations, compile seconds (CPU)."""

    seconds: float
    ops: int
    compile: float | None = None


def _child_cpu() -> float:
    import resource

    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def growth_cell(tmp: Path, family: Family, n: int) -> GrowthCell:
    """Generate (and compile) one random robot of ``family`` with ``n`` joints, dynamics."""
    from hatch_kinmodels.derive import ModelRequest
    from hatch_kinmodels.describe import get_format
    from hatch_kinmodels.emit import emit_sources

    label = family.name.replace(" ", "_")
    path = tmp / f"{label}{n}.urdf"
    path.write_text(family.urdf(n, n), encoding="utf-8")
    _clear_sympy_cache()
    start = time.process_time()  # CPU: the machine is shared, the wall clock is not ours
    model = get_format("urdf").load_file(path, shown=path.name)
    request = ModelRequest(
        name=f"{label}{n}",
        model=model,
        base="l0",
        tip=f"l{n}",
        kinds=frozenset({"kinematics", "gravity", "dynamics"}),
        frames=tuple(model.subtree("l0")[1:]) if family.frames else (),
        floating=family.floating,
    )
    source, _ = emit_sources(request, "python")
    seconds = time.process_time() - start
    names = (*GROWTH_FUNCTIONS, *(("fk_jacobian_frames",) if family.frames else ()))
    ops = sum(count_ops(source, (name,)) for name in names)
    compiled = None
    if family.compile:
        from hatch_kinmodels.emit.backends import extension_name
        from hatch_kinmodels.pipeline.toolchain import compile_extension, find_toolchain

        _, c_source = emit_sources(request, "c")
        before = _child_cpu()
        compile_extension(find_toolchain(), extension_name(request.name), c_source)
        compiled = _child_cpu() - before
    print(f"  {family.name} {n} joints: {seconds:.2f} s, {ops} operations", file=sys.stderr)
    return GrowthCell(seconds, ops, compiled)


def growth_exponent(sizes: list[int], values: list[float]) -> float:
    """The k of ``value ~ n^k``: the least-squares slope of log(value) over log(n)."""
    xs = [math.log(n) for n in sizes]
    ys = [math.log(max(v, 1e-9)) for v in values]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sxx


def growth(tmp: Path, sizes: list[int], families: tuple[Family, ...] = FAMILIES) -> str:
    """The growth table: per number of joints, each family's generation time (CPU), its
    operations and (where timed) its compilation, then how each grows (``n^k``)."""
    generate_ours(warm_up_urdf(tmp), "warm", "l0", "l2", "c", out=tmp)  # imports not timed
    cells = {f.name: [growth_cell(tmp, f, n) for n in sizes] for f in families}
    head, rule = ["joints"], ["---"]
    for f in families:
        head += [f"{f.name}: generation (s)", f"{f.name}: operations"]
        head += [f"{f.name}: C compile (s)"] if f.compile else []
    rule = ["---"] * len(head)
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join(rule) + "|"]
    for k, n in enumerate(sizes):
        row = [str(n)]
        for f in families:
            cell = cells[f.name][k]
            row += [f"{cell.seconds:.2f}", str(cell.ops)]
            row += [f"{cell.compile:.2f}"] if f.compile and cell.compile is not None else []
        lines.append("| " + " | ".join(row) + " |")
    big = [n for n in sizes if n >= 7]  # the small sizes are mostly overheads
    big = big if len(big) >= 2 else sizes
    if len(big) < 2:
        return "\n".join(lines)
    notes = []
    for f in families:
        chosen = [cells[f.name][sizes.index(n)] for n in big]
        parts = [
            f"generation ~ n^{growth_exponent(big, [c.seconds for c in chosen]):.2f}",
            f"operations ~ n^{growth_exponent(big, [float(c.ops) for c in chosen]):.2f}",
        ]
        if f.compile:
            parts.append(
                f"compilation ~ n^{growth_exponent(big, [c.compile or 0.0 for c in chosen]):.2f}"
            )
        fitted = f" (fitted over {big[0]}-{big[-1]} joints)"
        notes.append(f"- {f.name}: " + ", ".join(parts) + fitted)
    return "\n".join(lines) + "\n\nHow each grows:\n\n" + "\n".join(notes)


# -- a floating humanoid -----------------------------------------------------------------

HUMANOID_LIMBS = (  # (name, parent link, joints): 30 joints in all
    ("waist", "pelvis", 2),
    ("neck", "waist2", 2),
    ("left_arm", "waist2", 7),
    ("right_arm", "waist2", 7),
    ("left_leg", "pelvis", 6),
    ("right_leg", "pelvis", 6),
)


def humanoid_urdf() -> str:
    """A 30-joint humanoid (pelvis, a 2-joint waist, a 2-joint neck, 7-joint arms, 6-joint
    legs; axes turning z, x, y; masses and offsets from one seeded generator)."""
    rng = np.random.default_rng(30)
    axes = ("0 0 1", "1 0 0", "0 1 0")

    def link(name: str, mass: float) -> str:
        com = " ".join(f"{v:.4f}" for v in rng.uniform(-0.05, 0.05, 3))
        return (
            f'<link name="{name}"><inertial><origin xyz="{com}"/><mass value="{mass:.3f}"/>'
            '<inertia ixx="0.02" iyy="0.03" izz="0.01" ixy="0.001" ixz="0" iyz="0"/>'
            "</inertial></link>"
        )

    lines = ['<?xml version="1.0"?>', '<robot name="humanoid">', link("pelvis", 8.0)]
    for limb, parent, count in HUMANOID_LIMBS:
        for k in range(1, count + 1):
            child = f"{limb}{k}"
            xyz = " ".join(f"{v:.4f}" for v in rng.uniform(-0.2, 0.2, 3))
            lines += [
                link(child, float(rng.uniform(0.5, 4.0))),
                f'<joint name="{child}_joint" type="revolute"><parent link="{parent}"/>'
                f'<child link="{child}"/><origin xyz="{xyz}"/><axis xyz="{axes[k % 3]}"/>'
                '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>',
            ]
            parent = child
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def bench_humanoid(tmp: Path, n_batch: int) -> str:
    """The floating humanoid with "dynamics" and every link a frame: generation and
    compilation (CPU seconds), then the C backend's mass_matrix, inverse_dynamics and
    forward_dynamics against Pinocchio's crba, rnea and aba (free-flyer) per call, and a
    batch per row against a Python loop over the C module's single calls."""
    import pinocchio as pin

    from hatch_kinmodels.derive import ModelRequest
    from hatch_kinmodels.describe import get_format

    generate_ours(warm_up_urdf(tmp), "warm", "l0", "l2", "c", out=tmp)  # imports not timed
    path = tmp / "humanoid.urdf"
    path.write_text(humanoid_urdf(), encoding="utf-8")
    _clear_sympy_cache()
    start = time.process_time()
    model = get_format("urdf").load_file(path, shown=path.name)
    request = ModelRequest(
        name="humanoid",
        model=model,
        base="pelvis",
        tip="left_leg6",
        kinds=frozenset({"kinematics", "gravity", "dynamics"}),
        frames=tuple(model.subtree("pelvis")[1:]),
        floating=True,
    )
    mod, generation, emit_c, compiled = timed_c_module(request, tmp, start)

    pm = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    pd = pm.createData()
    order = [pm.joints[pm.getJointId(name)].idx_v for name in mod.JOINT_NAMES]
    P = np.zeros((pm.nv, mod.NV))  # Pinocchio's v = P @ ours
    P[:6, :6] = np.eye(6)
    for k, at in enumerate(order):
        P[at, 6 + k] = 1.0
    rng = np.random.default_rng(5)
    q = np.concatenate([rng.normal(size=3), rng.normal(size=4), rng.uniform(-1, 1, mod.NJ)])
    q[3:7] /= np.linalg.norm(q[3:7])
    v, a = rng.normal(size=mod.NV), rng.normal(size=mod.NV)
    pq = np.concatenate([q[:7], np.zeros(pm.nq - 7)])
    for k, name in enumerate(mod.JOINT_NAMES):
        pq[pm.joints[pm.getJointId(name)].idx_q] = q[7 + k]
    pv, pa = P @ v, P @ a
    tau = mod.inverse_dynamics(q, v, a)
    M = pin.crba(pm, pd, pq)
    M = np.triu(M) + np.triu(M, 1).T
    worst = max(
        float(np.abs(mod.mass_matrix(q) - P.T @ M @ P).max()),
        float(np.abs(tau - P.T @ pin.rnea(pm, pd, pq, pv, pa)).max()),
        float(np.abs(mod.forward_dynamics(q, v, tau) - a).max()),
    )
    Q = np.concatenate(
        [rng.normal(size=(n_batch, 7)), rng.uniform(-1, 1, (n_batch, mod.NJ))], axis=1
    )
    Q[:, 3:7] /= np.linalg.norm(Q[:, 3:7], axis=1, keepdims=True)
    V, A = rng.normal(size=(n_batch, mod.NV)), rng.normal(size=(n_batch, mod.NV))
    T = mod.inverse_dynamics(Q, V, A)
    PQ = np.zeros((n_batch, pm.nq))  # the same configurations in Pinocchio's order
    PQ[:, :7] = Q[:, :7]
    for k, name in enumerate(mod.JOINT_NAMES):
        PQ[:, pm.joints[pm.getJointId(name)].idx_q] = Q[:, 7 + k]
    PV, PA, PT = V @ P.T, A @ P.T, T @ P.T
    out_m, out_v = np.empty((n_batch, mod.NV, mod.NV)), np.empty((n_batch, mod.NV))
    cases = (
        (
            "mass_matrix",
            "crba",
            lambda: mod.mass_matrix(q),
            lambda: pin.crba(pm, pd, pq),
            lambda: mod.mass_matrix(Q),
            lambda: mod.mass_matrix(Q, out=out_m),
            lambda: [mod.mass_matrix(x) for x in Q],
            lambda: [pin.crba(pm, pd, x) for x in PQ],
        ),
        (
            "inverse_dynamics",
            "rnea",
            lambda: mod.inverse_dynamics(q, v, a),
            lambda: pin.rnea(pm, pd, pq, pv, pa),
            lambda: mod.inverse_dynamics(Q, V, A),
            lambda: mod.inverse_dynamics(Q, V, A, out=out_v),
            lambda: [mod.inverse_dynamics(x, y, z) for x, y, z in zip(Q, V, A, strict=True)],
            lambda: [pin.rnea(pm, pd, x, y, z) for x, y, z in zip(PQ, PV, PA, strict=True)],
        ),
        (
            "forward_dynamics",
            "aba",
            lambda: mod.forward_dynamics(q, v, tau),
            lambda: pin.aba(pm, pd, pq, pv, P @ tau),
            lambda: mod.forward_dynamics(Q, V, T),
            lambda: mod.forward_dynamics(Q, V, T, out=out_v),
            lambda: [mod.forward_dynamics(x, y, z) for x, y, z in zip(Q, V, T, strict=True)],
            lambda: [pin.aba(pm, pd, x, y, z) for x, y, z in zip(PQ, PV, PT, strict=True)],
        ),
    )
    # every candidate of a function timed in turn in each round, the best of the rounds
    rows = []
    for ours, theirs, single, ref, batch, batch_out, loop, pin_loop in cases:
        best = [math.inf] * 6
        for _ in range(5):
            times = (
                per_call(single, repeat=1),
                per_call(ref, repeat=1),
                once(batch, repeat=1) / n_batch,
                once(batch_out, repeat=1) / n_batch,
                once(loop, repeat=1) / n_batch,
                once(pin_loop, repeat=1) / n_batch,
            )
            best = [min(b, t) for b, t in zip(best, times, strict=True)]
        t_ours, t_pin, t_batch, t_out, t_loop, t_pin_loop = best
        rows.append(
            f"| {ours} vs {theirs} | {us(t_ours)} | {us(t_pin)} | {t_ours / t_pin:.2f} | "
            f"{us(t_batch)} | {us(t_out)} | {us(t_loop)} | {t_loop / t_batch:.1f} | "
            f"{us(t_pin_loop)} | {t_pin_loop / t_batch:.1f} | {t_pin_loop / t_out:.1f} |"
        )
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    head = (
        f"Floating humanoid, {mod.NJ} joints (NV = {mod.NV}), every link a frame, "
        f'"dynamics": generation {generation:.1f} s of CPU (Python backend: load, derive, '
        f"emit), C emission {emit_c:.1f} s and compilation {compiled:.1f} s of CPU more; "
        f"largest difference from Pinocchio {worst:.1e}; best of 5 interleaved rounds, us "
        f"per call (batch of {n_batch} distinct configurations: per row; threads: "
        f"{os.environ.get('HATCH_KINMODELS_THREADS', 'default')}; load average "
        f"{load:.1f}):\n\n"
        "| function | C, one call | Pinocchio, one call | C / Pinocchio | C batch, per row "
        "| C batch with out=, per row | Python loop over C calls, per call | C loop / batch "
        "| Python loop over Pinocchio, per call | Pinocchio loop / C batch "
        "| Pinocchio loop / C batch with out= |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n"
    )
    return head + "\n".join(rows)


# -- derivatives ----------------------------------------------------------------------

DERIVATIVE_ROWS = ("inverse_dynamics_derivatives", "forward_dynamics_derivatives")
"""Ours, against Pinocchio's computeRNEADerivatives and computeABADerivatives."""


def bench_derivatives(urdf: Path, tmp: Path, qs: np.ndarray, big: np.ndarray) -> dict[str, Any]:
    """One call and a batch of each derivative function (Python and C backends) against
    Pinocchio's analytical derivatives, one call and a Python loop over the batch; the
    generation times; the largest difference from Pinocchio."""
    rng = np.random.default_rng(13)
    qds, xs = rng.uniform(-1, 1, qs.shape), rng.uniform(-1, 1, qs.shape)
    big_qd, big_x = rng.uniform(-1, 1, big.shape), rng.uniform(-1, 1, big.shape)
    out: dict[str, Any] = {"times": {}, "generation": {}}
    mods = {}
    for backend in ("python", "c"):
        _clear_sympy_cache()
        start = time.perf_counter()
        try:
            _, path = generate_ours(
                urdf, f"pandader{backend}", BASE, TIP, backend, True, out=tmp, derivatives=True
            )
        except Exception as exc:  # no C compiler here: the column says so
            print(f"  {backend} backend unavailable: {exc}", file=sys.stderr)
            continue
        out["generation"][backend] = time.perf_counter() - start
        mods[backend] = import_file(path, f"der_panda_{backend}")
    q, qd, x = qs[0], qds[0], xs[0]
    for backend, mod in mods.items():
        for name in DERIVATIVE_ROWS:
            fn = getattr(mod, name)
            call = per_call(lambda fn=fn: fn(q, qd, x))
            batch = once(lambda fn=fn: fn(big, big_qd, big_x)) / len(big)
            out["times"][(backend, name)] = (call, batch)
    arm = _pinocchio_arm(urdf)
    if arm is not None:
        pin, model = arm
        data = model.createData()
        refs = {
            "inverse_dynamics_derivatives": lambda a, b, c: pin.computeRNEADerivatives(
                model, data, a, b, c
            ),
            "forward_dynamics_derivatives": lambda a, b, c: pin.computeABADerivatives(
                model, data, a, b, c
            ),
        }
        for name, fn in refs.items():

            def loop(fn: Callable[..., Any] = fn) -> None:
                for k in range(len(big)):
                    fn(big[k], big_qd[k], big_x[k])

            out["times"][("pinocchio", name)] = (
                per_call(lambda fn=fn: fn(q, qd, x)),
                once(loop) / len(big),
            )
        if "python" in mods:
            mod, diffs = mods["python"], []
            for i in range(len(qs)):
                dq, dv, _ = pin.computeRNEADerivatives(model, data, qs[i], qds[i], xs[i])
                ours = mod.inverse_dynamics_derivatives(qs[i], qds[i], xs[i])
                diffs += [np.abs(ours[0] - dq).max(), np.abs(ours[1] - dv).max()]
                pin.computeABADerivatives(model, data, qs[i], qds[i], xs[i])
                ours = mod.forward_dynamics_derivatives(qs[i], qds[i], xs[i])
                diffs += [np.abs(ours[0] - data.ddq_dq).max(), np.abs(ours[1] - data.ddq_dv).max()]
            out["diff"] = float(max(diffs))
    if "c" in mods and "python" in mods:
        out["c_diff"] = float(
            max(
                np.abs(a - b).max()
                for name in DERIVATIVE_ROWS
                for a, b in zip(
                    getattr(mods["c"], name)(big[:50], big_qd[:50], big_x[:50]),
                    getattr(mods["python"], name)(big[:50], big_qd[:50], big_x[:50]),
                    strict=True,
                )
            )
        )
    return out


def bench_floating_derivatives(tmp: Path, n_batch: int) -> str:
    """The example project's quadruped (MJCF, floating, 12 joints, NV = 18) with
    derivatives: generation (CPU: derive and emit the Python module, then the C source, then
    the compiler's CPU), the C backend's inverse and forward dynamics derivatives (one call,
    a batch of ``n_batch``) against Pinocchio's computeRNEADerivatives and
    computeABADerivatives on its model of the same MJCF (the same q and v), one call and a
    Python loop; the largest difference from Pinocchio."""
    import pinocchio as pin

    from hatch_kinmodels.pipeline.generate import build_request
    from hatch_kinmodels.spec import load_spec_file

    example = ROOT / "example_project"
    spec = load_spec_file(example / "robot_specs" / "quadruped.toml", root=example)
    request = build_request(spec)
    request = replace(request, name="quadder", kinds=frozenset(request.kinds | {"derivatives"}))
    _clear_sympy_cache()
    mod, generation, emit_c, compiled = timed_c_module(request, tmp, time.process_time())

    pm = pin.buildModelFromMJCF(str(example / "descriptions" / "quadruped.xml"))
    pm.gravity.linear = np.asarray(mod.GRAVITY, dtype=float)
    pd = pm.createData()
    rng = np.random.default_rng(5)

    def state(count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        q = np.concatenate(
            [rng.normal(size=(count, 7)), rng.uniform(-1, 1, (count, mod.NJ))], axis=1
        )
        q[:, 3:7] /= np.linalg.norm(q[:, 3:7], axis=1, keepdims=True)
        return q, rng.normal(size=(count, mod.NV)), rng.normal(size=(count, mod.NV))

    Q, V, A = state(n_batch)
    T = mod.inverse_dynamics(Q, V, A)
    q, v, a, tau = Q[0], V[0], A[0], T[0]
    worst = 0.0
    for i in range(5):
        dq, dv, _ = pin.computeRNEADerivatives(pm, pd, Q[i], V[i], A[i])
        ours = mod.inverse_dynamics_derivatives(Q[i], V[i], A[i])
        worst = max(worst, float(np.abs(ours[0] - dq).max()), float(np.abs(ours[1] - dv).max()))
        pin.computeABADerivatives(pm, pd, Q[i], V[i], T[i])
        ours = mod.forward_dynamics_derivatives(Q[i], V[i], T[i])
        worst = max(worst, float(np.abs(ours[0] - pd.ddq_dq).max()))
        worst = max(worst, float(np.abs(ours[1] - pd.ddq_dv).max()))
    rows = []
    square = (n_batch, mod.NV, mod.NV)
    two = (np.empty(square), np.empty(square))
    three = (*two, np.empty(square))
    inverse, forward = mod.inverse_dynamics_derivatives, mod.forward_dynamics_derivatives
    for ours, theirs, single, batch, into, ref, loop in (
        (
            "inverse_dynamics_derivatives",
            "computeRNEADerivatives",
            lambda: inverse(q, v, a),
            lambda: inverse(Q, V, A),
            lambda: inverse(Q, V, A, out=two),
            lambda: pin.computeRNEADerivatives(pm, pd, q, v, a),
            lambda: [pin.computeRNEADerivatives(pm, pd, *x) for x in zip(Q, V, A, strict=True)],
        ),
        (
            "forward_dynamics_derivatives",
            "computeABADerivatives",
            lambda: forward(q, v, tau),
            lambda: forward(Q, V, T),
            lambda: forward(Q, V, T, out=three),
            lambda: pin.computeABADerivatives(pm, pd, q, v, tau),
            lambda: [pin.computeABADerivatives(pm, pd, *x) for x in zip(Q, V, T, strict=True)],
        ),
    ):
        t_ours, t_pin = per_call(single), per_call(ref)
        t_batch, t_into = once(batch) / n_batch, once(into) / n_batch
        t_loop = once(loop, repeat=3) / n_batch
        rows.append(
            f"| {ours} vs {theirs} | {us(t_ours)} | {us(t_pin)} | {t_pin / t_ours:.2f} | "
            f"{us(t_batch)} | {us(t_into)} | {us(t_loop)} | {t_loop / t_batch:.1f} | "
            f"{t_loop / t_into:.1f} |"
        )
    head = (
        f"Floating quadruped (example project), {mod.NJ} joints (NV = {mod.NV}), "
        f'"derivatives": generation {generation:.1f} s of CPU (derive, emit Python), C '
        f"emission {emit_c:.1f} s and compilation {compiled:.1f} s of CPU more; largest "
        f"difference from Pinocchio {worst:.1e}; best of repeated runs, us per call (batch "
        f"of {n_batch}: per row; C batch on the default threads):\n\n"
        "| function | C, one call | Pinocchio, one call | Pinocchio / C | C batch, per row "
        "| C batch with out=, per row | Python loop over Pinocchio, per call | loop / batch "
        "| loop / batch with out= |\n|---|---|---|---|---|---|---|---|---|\n"
    )
    return head + "\n".join(rows)


def kind_table(
    result: dict[str, Any], rows: Sequence[str], n_batch: int, generation: str, goals: bool = False
) -> str:
    """A kind's table against Pinocchio, one call and a batch per row of ``rows`` (Python,
    C, Pinocchio columns), its generation row (labelled ``generation``) and the ratios of C
    to Pinocchio (with ``goals``, the derivatives issue's goals beside them)."""
    times = result["times"]
    columns = [
        ("python", BACKEND_NAMES["python"]),
        ("c", BACKEND_NAMES["c"]),
        ("pinocchio", "Pinocchio"),
    ]
    lines = ["| | " + " | ".join(label for _, label in columns) + " |", "|---" * 4 + "|"]
    for name in rows:
        for i, what in ((0, "one call"), (1, f"batch of {n_batch} (Pinocchio: Python loop)")):
            cells = [us(times[(k, name)][i]) if (k, name) in times else NA for k, _ in columns]
            lines.append(f"| {name}, {what} (us per config) | " + " | ".join(cells) + " |")
    gen = result["generation"]
    lines.append(
        f"| {generation} (+ compilation) (s) | "
        + " | ".join(f"{gen[k]:.2f}" if k in gen else "-" for k, _ in columns)
        + " |"
    )
    text = "\n".join(lines) + "\n"
    one, batch = (" (goal >= 2x)", " (goal >= 10x)") if goals else ("", "")
    for name in rows:
        pin, c = times.get(("pinocchio", name)), times.get(("c", name))
        if pin and c:
            text += (
                f"\n- {name}: Pinocchio / C {pin[0] / c[0]:.2f}x one call{one}, "
                f"Pinocchio loop / C batch {pin[1] / c[1]:.1f}x{batch}"
            )
    return text


def differences(result: dict[str, Any]) -> str:
    """The largest differences from Pinocchio and of C from Python, when measured."""
    text = ""
    if "diff" in result:
        text += f"Max abs difference from Pinocchio (5 configurations): {_sci(result['diff'])}"
    if "c_diff" in result:
        text += f"; C from Python: {_sci(result['c_diff'])}"
    return text


def derivatives_report(result: dict[str, Any], n_batch: int) -> str:
    """The derivatives table and its ratios against the goals (C at most half Pinocchio's
    time per call, a batch at least 10x a Python loop over Pinocchio)."""
    text = kind_table(result, DERIVATIVE_ROWS, n_batch, "generation with derivatives", goals=True)
    return text + ("\n\n" + differences(result) if "diff" in result else "") + "\n"


# -- centroidal ------------------------------------------------------------------------

CENTROIDAL_ROWS = ("com", "com_jacobian", "centroidal_momentum_matrix", "centroidal_bias")
"""Ours, against Pinocchio's centerOfMass, jacobianCenterOfMass, ccrba and
computeCentroidalMomentumTimeVariation (a = 0)."""


def bench_centroidal(urdf: Path, tmp: Path, qs: np.ndarray, big: np.ndarray) -> dict[str, Any]:
    """One call and a batch of each centroidal function (the ``centroidal`` kind alone,
    Python and C backends) against Pinocchio's, one call and a Python loop over the batch;
    generation times, operation counts and the largest difference from Pinocchio."""
    from hatch_kinmodels.derive import ModelRequest
    from hatch_kinmodels.describe import get_format

    rng = np.random.default_rng(17)
    qds, big_qd = rng.uniform(-1, 1, qs.shape), rng.uniform(-1, 1, big.shape)
    model = get_format("urdf").load_file(urdf, shown=urdf.name)
    out: dict[str, Any] = {"times": {}, "generation": {}}
    mods = {}
    for backend in ("python", "c"):
        request = ModelRequest(
            f"pandacen{backend}", model, BASE, TIP, kinds=frozenset({"centroidal"})
        )
        _clear_sympy_cache()
        start = time.perf_counter()
        try:
            source, path = write_module(request, backend, tmp)
        except Exception as exc:  # no C compiler here: the column says so
            print(f"  {backend} backend unavailable: {exc}", file=sys.stderr)
            continue
        out["generation"][backend] = time.perf_counter() - start
        mods[backend] = import_file(path, f"cen_panda_{backend}")
        if backend == "python":
            counts = {n: count_ops(source, (n,)) for n in CENTROIDAL_ROWS}
            counts["com"] -= counts["com_jacobian"]  # the prefix "com" counts both
            out["ops"] = counts
    q, qd = qs[0], qds[0]

    def args(name: str, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, ...]:
        return (q, qd) if name == "centroidal_bias" else (q,)

    for backend, mod in mods.items():
        for name in CENTROIDAL_ROWS:
            fn, one, many = getattr(mod, name), args(name, q, qd), args(name, big, big_qd)
            call = per_call(lambda fn=fn, one=one: fn(*one))
            batch = once(lambda fn=fn, many=many: fn(*many)) / len(big)
            out["times"][(backend, name)] = (call, batch)
    arm = _pinocchio_arm(urdf)
    if arm is not None:
        pin, pm = arm
        data = pm.createData()
        zero = np.zeros(pm.nv)

        def dhg(a: np.ndarray, b: np.ndarray) -> Any:
            pin.computeCentroidalMomentumTimeVariation(pm, data, a, b, zero)
            return data.dhg.vector

        refs = {
            "com": lambda a, b: pin.centerOfMass(pm, data, a),
            "com_jacobian": lambda a, b: pin.jacobianCenterOfMass(pm, data, a),
            "centroidal_momentum_matrix": lambda a, b: pin.ccrba(pm, data, a, b),
            "centroidal_bias": dhg,
        }
        for name, fn in refs.items():

            def loop(fn: Callable[..., Any] = fn) -> None:
                for k in range(len(big)):
                    fn(big[k], big_qd[k])

            out["times"][("pinocchio", name)] = (
                per_call(lambda fn=fn: fn(q, qd)),
                once(loop) / len(big),
            )
        if "python" in mods:
            mod = mods["python"]
            out["diff"] = float(
                max(
                    np.abs(
                        getattr(mod, name)(*args(name, qs[i], qds[i])) - refs[name](qs[i], qds[i])
                    ).max()
                    for name in CENTROIDAL_ROWS
                    for i in range(len(qs))
                )
            )
    if "c" in mods and "python" in mods:
        out["c_diff"] = float(
            max(
                np.abs(
                    getattr(mods["c"], name)(*args(name, big[:50], big_qd[:50]))
                    - getattr(mods["python"], name)(*args(name, big[:50], big_qd[:50]))
                ).max()
                for name in CENTROIDAL_ROWS
            )
        )
    return out


def centroidal_report(result: dict[str, Any], n_batch: int) -> str:
    """The centroidal table: per call and per configuration of a batch, with the ratios."""
    text = kind_table(result, CENTROIDAL_ROWS, n_batch, "generation, centroidal kind alone")
    if "ops" in result:
        ops = ", ".join(f"{name} {n}" for name, n in result["ops"].items())
        text += (
            f"\n\nOperations in the one-configuration functions: {ops} (``com`` and "
            "``com_jacobian`` hold a payload-free variant too, counted with the other)."
        )
    if "diff" in result:
        text += "\n" + differences(result)
    return text + "\n"


# -- report ---------------------------------------------------------------------------


def machine() -> str:
    cpu = platform.processor() or "unknown CPU"
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    versions = [f"Python {platform.python_version()}", f"numpy {np.__version__}"]
    for mod in ("sympy", "pinocchio", "mujoco", "robotblockset"):
        with contextlib.suppress(Exception):
            versions.append(f"{mod} {__import__(mod).__version__}")
    blas = {k: v for k, v in os.environ.items() if k.startswith("OPENBLAS")}
    extra = f", env {blas}" if blas else ""
    return f"{os.cpu_count()} cores ({cpu}), {platform.system()}; {', '.join(versions)}{extra}"


def us(value: float | str) -> str:
    if isinstance(value, str):
        return value
    return f"{value * 1e6:.2f}" if value < 1e-4 else f"{value * 1e6:.0f}"


def _sci(value: float | str) -> str:
    return value if isinstance(value, str) else f"{value:.1e}"


def table(results: list[Result], n_batch: int) -> str:
    head = "| | " + " | ".join(r.name for r in results) + " |"
    rule = "|---" * (len(results) + 1) + "|"
    rows = [
        ("pose + Jacobian, one call (us)", [us(r.fk_call) for r in results]),
        ("gravity, one call (us)", [us(r.grav_call) for r in results]),
        ("mass matrix, one call (us)", [us(r.mass_call) for r in results]),
        (f"pose + Jacobian, batch of {n_batch} (us per config)", [us(r.fk_batch) for r in results]),
        (f"gravity, batch of {n_batch} (us per config)", [us(r.grav_batch) for r in results]),
        (
            "generation (+ compilation), pose + Jacobian + gravity + dynamics (s)",
            [
                r.generation if isinstance(r.generation, str) else f"{r.generation:.2f}"
                for r in results
            ],
        ),
        ("operations in generated code (FK+J + gravity)", [r.ops for r in results]),
        ("max abs difference, pose + Jacobian", [_sci(r.kin_diff) for r in results]),
        ("max abs difference, gravity (N m)", [_sci(r.grav_diff) for r in results]),
        ("max abs difference, mass matrix", [_sci(r.mass_diff) for r in results]),
    ]
    return "\n".join([head, rule, *(f"| {k} | " + " | ".join(v) + " |" for k, v in rows)])


def ratios(results: list[Result]) -> str:
    """Each competitor's time divided by each backend's (above 1: the backend is faster)."""
    lines = []

    def ratio(a: float | str, b: float | str) -> str:
        return f"{a / b:.1f}x" if isinstance(a, float) and isinstance(b, float) else "-"

    ours = [r for r in results if r.name in BACKEND_NAMES.values()]
    for mine in ours:
        for other in results:
            if other is mine or (other in ours and mine.name == BACKEND_NAMES["python"]):
                continue
            lines.append(
                f"- {other.name} / {mine.name}: pose + Jacobian "
                f"{ratio(other.fk_call, mine.fk_call)}, gravity "
                f"{ratio(other.grav_call, mine.grav_call)}, mass matrix "
                f"{ratio(other.mass_call, mine.mass_call)}, batch "
                f"{ratio(other.fk_batch, mine.fk_batch)}, generation "
                f"{ratio(other.generation, mine.generation)}"
            )
    return "\n".join(lines)


def _control_section(n_batch: int) -> str:
    """The control-loop table (``benchmarks/control.py``): out=, threads, both backends."""
    from control import control_report

    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder)
        urdf, _, _ = panda_inputs(tmp, n_batch)
        return control_report(urdf, tmp, n_batch)


def _ik_section(n_batch: int) -> str:
    """The inverse-kinematics table (``benchmarks/ik.py``): both backends next to EAIK."""
    from ik import ik_report

    with tempfile.TemporaryDirectory() as folder:
        table = ik_report(Path(folder), n_batch)
    return (
        f"Inverse kinematics, every solution of a pose (us; a batch of {n_batch} random "
        "poses, the same poses for EAIK; pose errors through the module's fk):\n\n" + table
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batch", type=int, default=10_000, help="batch size (default 10000)")
    parser.add_argument(
        "--joints",
        default="2,4,7,10,15,20,30",
        help="comma-separated chain sizes for the scaling table (default 2,4,7,10,15,20,30)",
    )
    parser.add_argument(
        "--dynamics-joints",
        default="2,4,7,10,15,20,30",
        help="chain sizes for the dynamics generation table (default 2,4,7,10,15,20,30)",
    )
    parser.add_argument(
        "--growth-joints",
        default="2,4,7,10,15,20,30",
        help="sizes of the growth table, chains and trees (default 2,4,7,10,15,20,30)",
    )
    parser.add_argument("--only-growth", action="store_true", help="only the growth table")
    parser.add_argument(
        "--only-humanoid", action="store_true", help="only the floating humanoid's table"
    )
    parser.add_argument(
        "--derivatives-joints",
        default="2,4,7,10",
        help="chain sizes for the generation-with-derivatives table (default 2,4,7,10)",
    )
    parser.add_argument(
        "--only-derivatives", action="store_true", help="only the derivatives' rows"
    )
    parser.add_argument(
        "--only-floating-derivatives",
        action="store_true",
        help="only the floating quadruped's derivatives table",
    )
    parser.add_argument("--only-centroidal", action="store_true", help="only the centroidal rows")
    parser.add_argument("--quick", action="store_true", help="batch 1000, chains 2,7")
    parser.add_argument("--ik", action="store_true", help="only the inverse-kinematics table")
    parser.add_argument(
        "--control", action="store_true", help="only the control-loop table (out=, threads)"
    )
    args = parser.parse_args(argv)
    if args.only_derivatives:
        return main_derivatives(args)
    if args.only_centroidal:
        return main_centroidal(args)
    if args.only_floating_derivatives:
        print(f"Machine: {machine()}\n")
        with tempfile.TemporaryDirectory() as folder:
            print(bench_floating_derivatives(Path(folder), 1000 if args.quick else args.batch))
        return 0
    if args.only_humanoid:
        print(f"Machine: {machine()}\n")
        with tempfile.TemporaryDirectory() as folder:
            print(bench_humanoid(Path(folder), 1000 if args.quick else args.batch))
        return 0
    growth_sizes = [2, 7] if args.quick else [int(s) for s in args.growth_joints.split(",")]
    if args.only_growth:
        print(f"Machine: {machine()}\n")
        with tempfile.TemporaryDirectory() as folder:
            print(growth_section(Path(folder), growth_sizes))
        return 0
    n_batch = 1000 if args.quick else args.batch
    if args.ik:
        print(f"Machine: {machine()}\n")
        print(_ik_section(n_batch))
        return 0
    if args.control:
        print(f"Machine: {machine()}\n")
        print(_control_section(n_batch))
        return 0
    sizes = [2, 7] if args.quick else [int(s) for s in args.joints.split(",")]
    dyn_sizes = [2, 7] if args.quick else [int(s) for s in args.dynamics_joints.split(",")]

    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder)
        urdf, qs, big = panda_inputs(tmp, n_batch)
        print(f"benchmarking {urdf.name} ...", file=sys.stderr)
        ours, ref = bench_ours(urdf, tmp, qs, big, "python")
        try:
            compiled, _ = bench_ours(urdf, tmp, qs, big, "c")
        except Exception as exc:  # no C compiler here: the column says why
            compiled = Result(BACKEND_NAMES["c"], generation=f"unavailable ({exc})")
        results = [
            ours,
            compiled,
            bench_seed(urdf, tmp, qs, big, ref),
            bench_pinocchio(urdf, qs, big, ref),
            bench_mujoco(urdf, qs, big, ref),
        ]
        dynamics, dyn_generation, dyn_ops = bench_dynamics(urdf, tmp, qs, big)
        frames = bench_frames(urdf, tmp, big)
        tree_links = 10 if args.quick else 30
        tree_seconds, tree_ops = tree_generation(tmp, tree_links)
        rows = scaling(tmp, sizes)
        dyn_rows = scaling(tmp, dyn_sizes, dynamics=True)
        growth_text = growth_section(tmp, growth_sizes)
        derivatives = bench_derivatives(urdf, tmp, qs, big)
        centroidal = bench_centroidal(urdf, tmp, qs, big)
        der_rows = scaling(tmp, [2, 7] if args.quick else [2, 4, 7, 10], derivatives=True)
        floating_der = bench_floating_derivatives(tmp, n_batch)
    print(f"Machine: {machine()}\n")
    print(f"Franka Panda, {BASE} -> {TIP}, 7 joints ({urdf.name}); best of repeated runs.\n")
    print(table(results, n_batch))
    print()
    print("Each competitor's time divided by a backend's (above 1: the backend is faster):\n")
    print(ratios(results))
    print(
        "\nDifferences are from this project's scalar functions on 5 random configurations (its "
        "own column: its batched functions against its scalar ones)."
    )
    seed = results[2]
    if isinstance(seed.grav_diff, float) and seed.grav_diff > 1e-9:
        print(
            "The seed's gravity model leaves out the bodies past the tip link (here the hand and "
            "its fingers), which Pinocchio, MuJoCo and this project count."
        )
    print("\nDynamics, the same Panda; best of repeated runs:\n")
    print(dynamics_table(dynamics, n_batch))
    for ours_dyn in dynamics[:2]:  # the Python and the C backend
        for other in dynamics[2:]:
            parts = []
            for row in DYNAMICS_ROWS:
                (a1, a2), (b1, b2) = other.calls[row], ours_dyn.calls[row]
                if all(isinstance(v, float) for v in (a1, a2, b1, b2)):
                    parts.append(f"{row} {a1 / b1:.2f}x one call, {a2 / b2:.1f}x batch")
            if parts:
                print(f"- {other.name} / {ours_dyn.name}: " + "; ".join(parts))
    print(
        f'\nGeneration with "dynamics": {dyn_generation:.2f} s; operations in the '
        f"one-configuration functions: {dyn_ops}."
    )
    print(
        f'\nEvery link a frame (frames = "all", {frames["frames"]} frames of the Panda): '
        f"fk_frames one call {us(frames['ours_call'])} us, batch of {n_batch} "
        f"{us(frames['ours_batch'])} us per config; Pinocchio forwardKinematics + "
        f"updateFramePlacements one call {us(frames['pin_call'])} us, Python loop "
        f"{us(frames['pin_loop'])} us per config"
        + (
            f" ({frames['pin_loop'] / frames['ours_batch']:.1f}x); "
            if isinstance(frames["pin_loop"], float)
            else "; "
        )
        + f"max abs difference {_sci(frames['diff'])}; generation {frames['generation']:.2f} s."
    )
    print(
        f"The same with the C backend: fk_frames one call {us(frames['c_call'])} us, batch "
        f"{us(frames['c_batch'])} us per config"
        + (
            f" ({frames['pin_loop'] / frames['c_batch']:.1f}x the Pinocchio loop, "
            f"{frames['pin_call'] / frames['c_call']:.1f}x its one call); "
            if all(isinstance(frames[k], float) for k in ("pin_loop", "c_batch"))
            else "; "
        )
        + f"max abs difference from the Python backend {_sci(frames['c_diff'])}."
    )
    print(
        f"A random {tree_links}-link tree, every link a frame (kinematics + gravity): "
        f"generation {tree_seconds:.2f} s, {tree_ops} operations in fk_jacobian_frames."
    )
    print("\nGeneration (load + derive + emit, pose + Jacobian + gravity) by chain length:\n")
    print("| joints | generation (s) | operations (FK+J + gravity) |")
    print("|---|---|---|")
    for n, seconds, ops in rows:
        print(f"| {n} | {seconds} | {ops} |")
    print("\nGeneration with dynamics by chain length (wall clock):\n")
    print("| joints | generation (s) | operations (M / C / inverse / forward dynamics) |")
    print("|---|---|---|")
    for n, seconds, ops in dyn_rows:
        print(f"| {n} | {seconds} | {ops} |")
    print()
    print(growth_text)
    print("\nDerivatives, the same Panda; best of repeated runs:\n")
    print_derivatives(derivatives, der_rows, n_batch)
    print(floating_der)
    print("\nCentroidal quantities, the same Panda; best of repeated runs:\n")
    print(centroidal_report(centroidal, n_batch))
    print(_ik_section(n_batch))
    print()
    print(_control_section(n_batch))
    return 0


def growth_section(tmp: Path, sizes: list[int]) -> str:
    """The growth table with its heading."""
    return (
        'Generation with "dynamics" (M, bias, inverse and forward dynamics, J-dot; no '
        "Coriolis matrix) by number of joints, random chains (tip only), random fixed-base "
        "trees (every link a frame) and the same trees on a floating base; seconds of CPU "
        "(load + derive + emit, Python backend; compilation: the C compiler's CPU), "
        "operations in M, bias, ID and FD (and fk_jacobian_frames for the trees):\n\n"
        + growth(tmp, sizes)
    )


def main_derivatives(args: argparse.Namespace) -> int:
    """The derivatives' report alone (``--only-derivatives``)."""
    n_batch = 1000 if args.quick else args.batch
    sizes = [2, 7] if args.quick else [int(s) for s in args.derivatives_joints.split(",")]
    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder)
        urdf, qs, big = panda_inputs(tmp, n_batch)
        result = bench_derivatives(urdf, tmp, qs, big)
        rows = scaling(tmp, sizes, derivatives=True)
        floating = bench_floating_derivatives(tmp, n_batch)
    print(f"Machine: {machine()}\n")
    print(f"Derivatives, Franka Panda {BASE} -> {TIP} ({urdf.name}); best of repeated runs:\n")
    print_derivatives(result, rows, n_batch)
    print(floating)
    return 0


def main_centroidal(args: argparse.Namespace) -> int:
    """The centroidal report alone (``--only-centroidal``)."""
    n_batch = 1000 if args.quick else args.batch
    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder)
        urdf, qs, big = panda_inputs(tmp, n_batch)
        warm = warm_up_urdf(tmp)
        generate_ours(warm, "warm", "l0", "l2", "c", out=tmp)  # imports, compiler: not timed
        result = bench_centroidal(urdf, tmp, qs, big)
    print(f"Machine: {machine()}\n")
    print(f"Centroidal quantities, Franka Panda {BASE} -> {TIP} ({urdf.name}); best of runs:\n")
    print(centroidal_report(result, n_batch))
    return 0


def panda_inputs(tmp: Path, n_batch: int) -> tuple[Path, np.ndarray, np.ndarray]:
    """The Panda's URDF (the repository's, or one written into ``tmp``), 5 configurations
    and a batch of ``n_batch``, from one seeded generator."""
    rng = np.random.default_rng(7)
    panda_files = sorted((ROOT / "robot_specs").glob("panda*/*.urdf"))
    urdf = panda_files[0] if panda_files else write_panda_urdf(tmp)
    return urdf, rng.uniform(-1.5, 1.5, (5, 7)), rng.uniform(-1.5, 1.5, (n_batch, 7))


def print_derivatives(
    result: dict[str, Any], rows: list[tuple[int, str, str]], n_batch: int
) -> None:
    print(derivatives_report(result, n_batch))
    print("Generation with derivatives (every function, Python backend) by chain length:\n")
    print("| joints | generation (s) | operations (inverse / forward dynamics derivatives) |")
    print("|---|---|---|")
    for n, seconds, ops in rows:
        print(f"| {n} | {seconds} | {ops} |")


if __name__ == "__main__":
    raise SystemExit(main())
