"""The routines of one robot's model module, from its request and derivation.

``model_module(request) -> ModelModule`` is the target-independent description of a
generated module: its constants, its docstring and its functions, each function a
routine (or two: one configuration and a batch) with the passes already applied:
dead bindings pruned, the payload-free variant specialised, and single-use values
inlined into the one-configuration form (a plain-Python saving: one store and load
less each; a batch keeps them, so numpy can free each temporary after its last use).
"""

from __future__ import annotations

import keyword
import re
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

from .. import __version__
from ..derive import Derivation, ModelRequest, derive
from ..derive.kinds import KINDS, ordered
from ..derive.passes import prune
from .passes import inline_single_use, specialize
from .routine import Argument, ArgumentKind, Doc, DocEntry, Output, Routine

__all__ = [
    "Constant",
    "IkFunction",
    "ModelFunction",
    "ModelModule",
    "SeedGravity",
    "SeedPose",
    "function_names",
    "gravity_routines",
    "model_module",
    "pose_routines",
    "source_digests",
]

_SHA256 = re.compile(r"[0-9a-f]{64}")
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


@dataclass(frozen=True)
class Constant:
    """A public module constant: an UPPERCASE name and a str/int/float/tuple value."""

    name: str
    value: Any


@dataclass(frozen=True)
class ModelFunction:
    """A public function for one configuration or a batch (leading axis N).

    ``single`` computes one configuration (single-use values inlined), ``batch`` the
    same outputs for every row of a batch. ``wide``: compiled backends may run the
    batch several configurations at a time, one in each lane of a vector (for the
    largest routines, where arithmetic is all the cost; the same operations in each
    lane, so the same numbers); ``fast`` (a wide function's): on x86 one configuration
    runs a copy of the kernel compiled for AVX (a third copy to compile: worth it where
    one configuration's arithmetic dominates a control loop, the derivatives).
    """

    single: Routine
    batch: Routine
    wide: bool = False
    fast: bool = True

    @property
    def doc(self) -> Doc:
        """The routine's docstring with the ``out`` parameter every model function takes."""
        doc = self.single.doc or Doc((self.single.name,))
        return replace(doc, parameters=(*doc.parameters, out_entry(self.single.outputs)))


def out_entry(outputs: tuple[Output, ...]) -> DocEntry:
    """The docstring entry of ``out=``: one array, or a tuple of them, to write into."""
    names = ", ".join(o.name for o in outputs)
    kind = "ndarray" if len(outputs) == 1 else f"tuple of {len(outputs)} ndarray ({names})"
    return DocEntry(
        "out",
        f"{kind}, optional",
        (
            "Arrays of the result's exact shapes (float64, C-contiguous, writeable, sharing",
            "no memory, a batch's not with an input either) that the result is written into",
            "and returned as; default new ones.",
        ),
    )


@dataclass(frozen=True)
class SeedPose:
    """``kinmodel_<name>(q, tcp=None, out="x")``: outputs ``p``, ``R``, ``J`` of the tip,
    then a tool point and an output form (``emit/runtime/tool.py``)."""

    routine: Routine


@dataclass(frozen=True)
class SeedGravity:
    """``gravmodel_<name>(q, load=None, COM=None)``: the gravity torques, seed-style."""

    routine: Routine


@dataclass(frozen=True)
class IkFunction:
    """``ik(T, q_near=None, limits=True)``: every solution of a pose, from the chain's class
    and constants (``derive.ik.IkGeometry``): ``program`` is its class's solver with them
    folded in (``routines.ik``), printed for each backend."""

    geometry: Any
    program: Any
    doc: Doc


@dataclass(frozen=True)
class ModelModule:
    """Everything a printer needs to write one robot's module.

    ``digests`` are the sha256 of the inputs (the header); ``exports`` the sorted
    ``__all__``; ``functions`` in the order they appear.
    """

    name: str
    nj: int
    doc: str
    digests: tuple[str, ...]
    constants: tuple[Constant, ...]
    exports: tuple[str, ...]
    functions: tuple[ModelFunction | SeedPose | SeedGravity | IkFunction, ...]
    kinds: frozenset[str] = frozenset()
    """The model kinds it holds (``derive.kinds``)."""
    absent: tuple[tuple[str, str], ...] = ()
    """(function, message) of the functions a kind it holds used to give and no longer
    does (``ModelKind.split_from``): asking for one raises AttributeError with the message."""
    nq: int = 0
    """Entries of a configuration ``q`` (``NQ``: ``nj``, or ``nj + 7`` when floating)."""
    nv: int = 0
    """Entries of a velocity (``NV``: ``nj``, or ``nj + 6`` when floating)."""
    floating: bool = False
    """The base floats (its configuration helpers, ``emit/runtime/floating.py``, are pasted)."""
    balls: tuple[tuple[int, int], ...] = ()
    """Where each ball joint's quaternion starts in ``q`` and its angular velocity in a
    velocity (the configuration helpers are pasted for these too)."""

    @property
    def helpers(self) -> bool:
        """Whether the configuration helpers are pasted: a floating base or ball joints."""
        return self.floating or bool(self.balls)


# -- names and inputs ------------------------------------------------------------------


def _check_identifier(text: str, what: str) -> None:
    if not _IDENT.fullmatch(text) or keyword.iskeyword(text):
        raise ValueError(
            f"{what} {text!r} cannot name a Python function; use ASCII letters, digits and "
            "underscores, not starting with a digit, and not a Python keyword"
        )


def function_names(request: ModelRequest) -> tuple[str, str]:
    """The seed-compatible names ``kinmodel_<prefix><name>``, ``gravmodel_<prefix><name>``."""
    _check_identifier(request.prefix + request.name, "robot name")
    return f"kinmodel_{request.prefix}{request.name}", f"gravmodel_{request.prefix}{request.name}"


def source_digests(request: ModelRequest) -> tuple[str, ...]:
    """The sha256 of every input, checked to be 64 lowercase hex digits."""
    out = []
    for _, digest in request.sources:
        if not _SHA256.fullmatch(digest):
            raise ValueError(f"source sha256 {digest!r} is not 64 lowercase hex digits")
        out.append(digest)
    return tuple(out)


# -- docstrings ----------------------------------------------------------------------------

_DOC_HEAD = """Robot model generated by hatch-kinmodels; ``__all__`` lists what this one holds.

The robot, its description and the chain are named by ``NAME``, ``DESCRIPTION``,
``BASE``, ``TIP`` and ``JOINT_NAMES``; ``SOURCES`` lists the input files with
their sha256.

Conventions
-----------
"""
_DOC_BULLETS: tuple[tuple[int, str], ...] = (
    (
        10,
        """\
- ``q`` holds the ``NJ`` joint variables in ``JOINT_NAMES`` order: radians for
  revolute joints, metres for prismatic ones (MuJoCo's qpos; mimic joints follow
  their leader). A batch ``q`` of shape (N, NJ) gives N results at once. The
  variables are the movable joints on the paths from ``BASE`` to ``TIP`` and to
  every frame of ``FRAMES``, depth first in the description's order; a variable
  moves every joint it drives (its mimic followers, on a path or not).
""",
    ),
    (
        15,
        """\
- With ``FLOATING`` the base moves freely in the world (Pinocchio's free-flyer):
  ``q`` = (base position in the world (3), base quaternion x, y, z, w (4,
  normalised here), joint variables), ``NQ = NJ + 7``; velocities = (linear
  velocity of the base origin in the base frame (3), angular velocity in the base
  frame (3), joint rates), ``NV = NJ + 6``; accelerations and torques likewise,
  the first six torques the wrench on the base in the base frame. Poses and
  Jacobians are then in the world frame (6 x NV), gravity ``GRAVITY`` too;
  ``integrate``, ``difference``, ``neutral``, ``from_mujoco`` and ``to_mujoco``
  convert. A shape written with NJ below is then NQ for a configuration and NV
  for the rest (a fixed base has ``NQ = NV = NJ``).
- A ball joint's variable (Pinocchio's spherical joint) takes 4 entries of ``q``
  (a quaternion x, y, z, w, normalised here) and 3 of a velocity (the child's
  angular velocity in the child frame); ``NQ`` and ``NV`` count them, and the
  configuration helpers are there too.
- Every function of ``q`` takes ``out=``: the array (a tuple of arrays for several
  outputs) to write its result into, of the result's exact shape, float64,
  C-contiguous, aligned and writeable, sharing no memory (a batch's not with an
  input either); it returns ``out``.
""",
    ),
    (20, "- Lengths in metres, masses in kilograms, torques in N m (forces in N).\n"),
    (
        90,
        """\
- Quaternions are (w, x, y, z) with w >= 0; roll-pitch-yaw is URDF's
  R = Rz(yaw) Ry(pitch) Rx(roll).
""",
    ),
)
"""The conventions every module shares, each at its place among the kinds' bullets."""


def module_doc() -> str:
    """The module docstring: the shared conventions and every kind's bullets, in their
    places (every module states every convention, whatever kinds it holds)."""
    bullets = [*_DOC_BULLETS, *(doc for kind in KINDS.values() for doc in kind.docs)]
    return _DOC_HEAD + "".join(text for _, text in sorted(bullets))


def _q_entry(nj: int) -> DocEntry:
    return DocEntry(
        "q", "array_like", (f"Joint variables, shape ({nj},), or (N, {nj}) for a batch.",)
    )


def _pose_docs(nj: int) -> dict[str, Doc]:
    t = DocEntry("T", "ndarray", ("Shape (4, 4), or (N, 4, 4) for a batch.",))
    j = DocEntry("J", "ndarray", (f"Shape (6, {nj}), or (N, 6, {nj}) for a batch.",))
    return {
        "fk": Doc(
            ("Pose ``T_base_tip`` of the tip frame in the base frame.",), (_q_entry(nj),), (t,)
        ),
        "jacobian": Doc(
            (
                "Geometric Jacobian in the base frame: rows 0-2 the linear velocity of the tip",
                "origin, rows 3-5 the angular velocity.",
            ),
            (_q_entry(nj),),
            (j,),
        ),
        "fk_jacobian": Doc(
            ("Pose and Jacobian computed together (cheaper than ``fk`` then ``jacobian``).",),
            (_q_entry(nj),),
            (t, j),
        ),
    }


def seed_pose_doc(nj: int, *, dh_table: bool = False) -> Doc:
    """The docstring of ``kinmodel_<name>`` (and of ``kinmodel_dh_<n>dof`` with its DH table)."""
    params = [DocEntry("q", "array_like", (f"Joint variables, shape ({nj},).",))]
    if dh_table:
        params.append(
            DocEntry(
                "DH",
                "dict",
                (
                    "Standard DH table: sequences 'a', 'alpha', 'd' and optional 'theta' "
                    f"({nj} each).",
                ),
            )
        )
    params += [
        DocEntry(
            "tcp",
            "array_like, optional",
            (
                "Tool frame in the tip frame: a 3-vector (offset), a 4x4 matrix, a 7-vector",
                "(position, quaternion w x y z) or a 6-vector (position, roll pitch yaw).",
            ),
        ),
        DocEntry(
            "out",
            "str",
            (
                "``'x'``: (x, J) with x = position + quaternion (w, x, y, z), w >= 0 (7,);",
                "``'pR'``: (p, R, J); ``'T'``: (T, J); ``'p'``: (p, J); ``'R'``: (R, J).",
            ),
        ),
    ]
    returns = DocEntry(
        "",
        "tuple",
        (f"As selected by ``out``; J has shape (6, {nj}) and belongs to the tool point.",),
    )
    return Doc(
        ("Pose and Jacobian of the tip (or of the tool point ``tcp``), seed-compatible.",),
        tuple(params),
        (returns,),
    )


def _gravity_doc(nj: int) -> Doc:
    return Doc(
        ("Joint torques that hold the robot still against gravity (g = dV/dq).",),
        (
            _q_entry(nj),
            DocEntry("load", "float", ("Payload mass in kg.",)),
            DocEntry(
                "com", "array_like", ("Payload centre of mass in the tip frame, shape (3,).",)
            ),
        ),
        (DocEntry("g", "ndarray", (f"Shape ({nj},), or (N, {nj}) for a batch.",)),),
    )


def _seed_gravity_doc(nj: int) -> Doc:
    return Doc(
        ("Gravity torques with a payload, seed-compatible.",),
        (
            DocEntry("q", "array_like", (f"Joint variables, shape ({nj},).",)),
            DocEntry("load", "float, optional", ("Payload mass in kg (default 0).",)),
            DocEntry(
                "COM",
                "array_like, optional",
                ("Payload centre of mass in the tip frame (default the tip origin).",),
            ),
        ),
        (DocEntry("g", "ndarray", (f"Shape ({nj},).",)),),
    )


# -- routines ------------------------------------------------------------------------------


def _entries(M: Any, rows: range, cols: range) -> tuple[Any, ...]:
    return tuple(M[i, j] for i in rows for j in cols)


def _single(routine: Routine) -> Routine:
    """The one-configuration form: single-use values inlined (zero-load variant too), then
    pruned (an inlined value can cancel the last use of another)."""
    bindings, entries = inline_single_use(routine.bindings, list(routine.entries))
    bindings = prune(bindings, entries)
    single = routine.with_outputs(entries, bindings)
    if routine.zero_load is not None:
        single = replace(single, zero_load=_single(routine.zero_load))
    return single


def pose_routines(d: Derivation, nj: int) -> dict[str, ModelFunction]:
    """``fk``, ``jacobian`` and ``fk_jacobian`` of a derivation with pose and Jacobian."""
    q = Argument("q", tuple(d.q))
    T = Output("T", (4, 4), _entries(d.pose, range(4), range(4)))
    J = Output("J", (6, nj), _entries(d.jacobian, range(6), range(nj)))
    docs = _pose_docs(nj)
    out = {}
    for name, outputs in (("fk", (T,)), ("jacobian", (J,)), ("fk_jacobian", (T, J))):
        entries = [e for o in outputs for e in o.entries]
        batch = Routine(name, (q,), outputs, prune(d.assignments, entries), docs[name])
        out[name] = ModelFunction(single=_single(batch), batch=batch)
    return out


def frame_routines(d: Derivation, nj: int) -> list[ModelFunction]:
    """``fk_frames``, ``jacobian_frames`` and ``fk_jacobian_frames``: every frame of
    ``FRAMES`` at once (the steps they share are computed once)."""
    F = len(d.frames)
    q = Argument("q", tuple(d.q))
    T = Output(
        "T", (F, 4, 4), tuple(e for T_f, _ in d.frames for e in _entries(T_f, range(4), range(4)))
    )
    J = Output(
        "J", (F, 6, nj), tuple(e for _, J_f in d.frames for e in _entries(J_f, range(6), range(nj)))
    )
    P = Output("p", (F, 3), tuple(T_f[i, 3] for T_f, _ in d.frames for i in range(3)))
    t_doc = DocEntry("T", "ndarray", (f"Shape ({F}, 4, 4), or (N, {F}, 4, 4) for a batch.",))
    p_doc = DocEntry("p", "ndarray", (f"Shape ({F}, 3), or (N, {F}, 3) for a batch.",))
    j_doc = DocEntry("J", "ndarray", (f"Shape ({F}, 6, {nj}), or (N, {F}, 6, {nj}) for a batch.",))
    specs = (
        (
            "fk_frames",
            (T,),
            ("Poses ``T_base_frame`` of the frames ``FRAMES``, in that order.",),
            (t_doc,),
        ),
        (
            "frame_positions",
            (P,),
            (
                "Origins ``p_base_frame`` of the frames ``FRAMES`` (the translations of",
                "``fk_frames``, computed alone: what collision checkers need).",
            ),
            (p_doc,),
        ),
        (
            "jacobian_frames",
            (J,),
            (
                "Geometric Jacobians of the frames ``FRAMES`` in the base frame (columns of the",
                "joints that do not move a frame are zero).",
            ),
            (j_doc,),
        ),
        (
            "fk_jacobian_frames",
            (T, J),
            ("Poses and Jacobians of the frames ``FRAMES``, computed together.",),
            (t_doc, j_doc),
        ),
    )
    out = []
    for name, outputs, summary, returns in specs:
        entries = [e for o in outputs for e in o.entries]
        batch = Routine(
            name,
            (q,),
            outputs,
            prune(d.assignments, entries),
            Doc(summary, (_q_entry(nj),), returns),
        )
        out.append(ModelFunction(single=_single(batch), batch=batch))
    return out


def seed_pose_routine(d: Derivation, nj: int, name: str, doc: Doc, extra=()) -> Routine:
    """``(p, R, J)`` of the tip for one configuration, single-use values inlined."""
    outputs = (
        Output("p", (3,), tuple(d.pose[i, 3] for i in range(3))),
        Output("R", (3, 3), _entries(d.pose, range(3), range(3))),
        Output("J", (6, nj), _entries(d.jacobian, range(6), range(nj))),
    )
    entries = [e for o in outputs for e in o.entries]
    routine = Routine(name, (Argument("q", tuple(d.q)), *extra), outputs, (), doc)
    return _single(routine.with_outputs(entries, prune(d.assignments, entries)))


def _payload(d: Derivation, load_default: Any = 0.0, com_name: str = "com"):
    """The payload arguments: ``load`` kg at ``com`` in the tip frame, shared by a batch."""
    com_default = (0.0, 0.0, 0.0) if load_default is not None else None
    return (
        Argument("load", (d.load,), ArgumentKind.MASS, default=load_default),
        Argument(com_name, tuple(d.com), ArgumentKind.POINT, default=com_default),
    )


def model_function(
    d: Derivation,
    name: str,
    arguments: tuple[Argument, ...],
    output: Output | tuple[Output, ...],
    doc: Doc,
    zero_load: bool = False,
    inline: bool = True,
    wide: bool = False,
    fast: bool = True,
) -> ModelFunction:
    """A public function of ``arguments`` (per configuration ones first) to ``output``
    (or to several outputs, returned as a tuple).

    With ``zero_load``, the routine carries its payload-free variant, specialised to
    ``load = 0`` (worth it where the payload is a large share of the work: gravity).
    Without ``inline`` one configuration runs the batch's bindings as they are (for
    very large routines, where inlining costs more generation time than it saves);
    ``wide`` and ``fast`` as ``ModelFunction``'s.
    """
    outputs = output if isinstance(output, tuple) else (output,)
    entries = [e for o in outputs for e in o.entries]
    bindings = prune(d.assignments, entries)
    zero = None
    if zero_load:
        free = {d.load: 0, d.com[0]: 0, d.com[1]: 0, d.com[2]: 0}
        bindings0, entries0 = specialize(bindings, entries, free)
        per_config = tuple(a for a in arguments if a.per_configuration)
        zero = Routine(name, per_config, outputs, ()).with_outputs(entries0, bindings0)
    batch = Routine(name, arguments, outputs, bindings, doc, zero_load=zero)
    single = _single(batch) if inline else batch
    return ModelFunction(single=single, batch=batch, wide=wide, fast=fast)


_WIDE = {"wide": True, "fast": False}
"""How the dynamics functions run in C: their batches on wide kernels (a floating
humanoid's batch was bound by its arithmetic, one configuration at a time), their one
configuration on the SSE2 kernel alone (its AVX copy cost a third compilation of the
largest kernels for about 1.2x on calls already well under Pinocchio's)."""


def gravity_routines(d: Derivation, nj: int, seed_name: str) -> tuple[ModelFunction, SeedGravity]:
    """``gravity`` (one configuration or a batch) and the seed's ``gravmodel_<name>``."""
    from dataclasses import replace

    q = Argument("q", tuple(d.q))
    g = Output("g", (nj,), tuple(d.gravity))
    function = model_function(d, "gravity", (q, *_payload(d)), g, _gravity_doc(nj), True, **_WIDE)
    seed = replace(
        function.single,
        name=seed_name,
        arguments=(q, *_payload(d, None, "COM")),
        doc=_seed_gravity_doc(nj),
    )
    return function, SeedGravity(seed)


def _vector_entry(name: str, nj: int, text: str) -> DocEntry:
    return DocEntry(name, "array_like", (f"{text}, shape ({nj},), or (N, {nj}) for a batch.",))


_PAYLOAD_DOCS = (
    DocEntry("load", "float", ("Payload mass in kg (shared by a batch).",)),
    DocEntry("com", "array_like", ("Payload centre of mass in the tip frame, shape (3,).",)),
)


def dynamics_routines(d: Derivation, nj: int) -> list[ModelFunction]:
    """``mass_matrix``, ``bias``, ``inverse_dynamics`` and ``forward_dynamics``, each for
    one configuration or a batch."""
    q = Argument("q", tuple(d.q))
    qd = Argument("qd", tuple(d.qd), ArgumentKind.VELOCITY)
    qdd = Argument("qdd", tuple(d.qdd), ArgumentKind.ACCELERATION)
    tau = Argument("tau", tuple(d.tau), ArgumentKind.TORQUE)
    payload = _payload(d)
    rate = _vector_entry("qd", nj, "Joint velocities")
    square = f"Shape ({nj}, {nj}), or (N, {nj}, {nj}) for a batch."
    vector = f"Shape ({nj},), or (N, {nj}) for a batch."
    specs = [
        (
            "mass_matrix",
            (q, *payload),
            Output("M", (nj, nj), _entries(d.mass_matrix, range(nj), range(nj))),
            (
                "Joint-space inertia matrix M(q), symmetric positive definite, armature on",
                "the diagonal (the payload counts as a point mass).",
            ),
            (_q_entry(nj), *_PAYLOAD_DOCS),
            DocEntry("M", "ndarray", (square,)),
        ),
        (
            "bias",
            (q, qd, *payload),
            Output("h", (nj,), tuple(d.bias)),
            ("Bias torques C(q, qd) qd + g(q): what the joints need at zero acceleration.",),
            (_q_entry(nj), rate, *_PAYLOAD_DOCS),
            DocEntry("h", "ndarray", (vector,)),
        ),
        (
            "inverse_dynamics",
            (q, qd, qdd, *payload),
            Output("tau", (nj,), tuple(d.inverse_dynamics)),
            ("Joint torques tau = M(q) qdd + C(q, qd) qd + g(q) (no friction, no springs).",),
            (_q_entry(nj), rate, _vector_entry("qdd", nj, "Joint accelerations"), *_PAYLOAD_DOCS),
            DocEntry("tau", "ndarray", (vector,)),
        ),
        (
            "forward_dynamics",
            (q, qd, tau, *payload),
            Output("qdd", (nj,), tuple(d.forward_dynamics)),
            (
                "Joint accelerations qdd = M(q)^-1 (tau - C(q, qd) qd - g(q)), solved with an",
                "unrolled LDL^T factorisation of M. No damping, springs, friction or",
                "constraints: those are the caller's (add them to tau).",
            ),
            (_q_entry(nj), rate, _vector_entry("tau", nj, "Joint torques"), *_PAYLOAD_DOCS),
            DocEntry("qdd", "ndarray", (vector,)),
        ),
    ]
    return [
        model_function(
            d, name, args, output, Doc(summary, params, (returns,)), name == "mass_matrix", **_WIDE
        )
        for name, args, output, summary, params, returns in specs
    ]


def coriolis_routine(d: Derivation, nj: int) -> ModelFunction:
    """``coriolis_matrix(q, qd)``: a large routine (n^2 entries), so one configuration runs
    the batch's bindings as they are (``model_function``'s ``inline``)."""
    q = Argument("q", tuple(d.q))
    qd = Argument("qd", tuple(d.qd), ArgumentKind.VELOCITY)
    doc = Doc(
        (
            "Coriolis and centrifugal matrix C(q, qd) from the Christoffel symbols:",
            "``C(q, qd) qd`` is the velocity part of ``bias`` and dM/dt - 2C is skew.",
        ),
        (_q_entry(nj), _vector_entry("qd", nj, "Joint velocities"), *_PAYLOAD_DOCS),
        (DocEntry("C", "ndarray", (f"Shape ({nj}, {nj}), or (N, {nj}, {nj}) for a batch.",)),),
    )
    output = Output("C", (nj, nj), _entries(d.coriolis, range(nj), range(nj)))
    return model_function(d, "coriolis_matrix", (q, qd, *_payload(d)), output, doc, inline=False)


def jacobian_dot_routine(d: Derivation, nj: int) -> ModelFunction:
    """``jacobian_dot(q, qd)``: dJ/dt, so that the tip's classical acceleration is
    ``J qdd + jacobian_dot(q, qd) qd``."""
    doc = Doc(
        (
            "Time derivative of the geometric Jacobian (base frame) at velocity ``qd``: the",
            "tip's classical acceleration is ``J qdd + jacobian_dot(q, qd) qd``.",
        ),
        (_q_entry(nj), _vector_entry("qd", nj, "Joint velocities")),
        (DocEntry("Jdot", "ndarray", (f"Shape (6, {nj}), or (N, 6, {nj}) for a batch.",)),),
    )
    output = Output("Jdot", (6, nj), _entries(d.jacobian_dot, range(6), range(nj)))
    args = (Argument("q", tuple(d.q)), Argument("qd", tuple(d.qd), ArgumentKind.VELOCITY))
    return model_function(d, "jacobian_dot", args, output, doc)


# -- the module --------------------------------------------------------------------------


KindFunctions = tuple[
    list[str], list["ModelFunction | SeedPose | SeedGravity | IkFunction | Constant"]
]
"""(exported names, functions) of one kind in a module."""


def kinematics_functions(d: Derivation, nj: int, names: tuple[str, str]) -> KindFunctions:
    """``fk``, ``jacobian``, ``fk_jacobian``, ``jacobian_dot``, the frames' functions and the
    seed's ``kinmodel_<name>``."""
    exports = ["fk", "fk_jacobian", "jacobian", "jacobian_dot", names[0]]
    functions: list[ModelFunction | SeedPose | SeedGravity] = [*pose_routines(d, nj).values()]
    functions.append(jacobian_dot_routine(d, nj))
    if d.frames:
        frames = frame_routines(d, nj)
        exports += [f.single.name for f in frames]
        functions += frames
    functions.append(SeedPose(seed_pose_routine(d, nj, names[0], seed_pose_doc(nj))))
    return exports, functions


def gravity_functions(d: Derivation, nj: int, names: tuple[str, str]) -> KindFunctions:
    """``gravity`` and the seed's ``gravmodel_<name>``."""
    return ["gravity", names[1]], [*gravity_routines(d, nj, names[1])]


def dynamics_functions(d: Derivation, nj: int, names: tuple[str, str]) -> KindFunctions:
    """The dynamics functions (``dynamics_routines``)."""
    dynamics = dynamics_routines(d, nj)
    return [f.single.name for f in dynamics], [*dynamics]


def coriolis_functions(d: Derivation, nj: int, names: tuple[str, str]) -> KindFunctions:
    """``coriolis_matrix``."""
    return ["coriolis_matrix"], [coriolis_routine(d, nj)]


def _ik_reach(n: int) -> tuple[str, ...]:
    """What a chain of ``n`` solved joints (fewer than six) reaches, for ``ik``'s doc."""
    if n == 3:
        return ("The chain has three joints: they are solved for T's position alone.",)
    if n < 6:
        return (
            f"The chain has {n} joints: T must be a pose they reach (fk of some",
            "configuration, within 1e-9), others have no solution.",
        )
    return ()


def _ik_doc(nj: int, free: tuple[str, ...], n: int = 6) -> Doc:
    held = (
        (
            DocEntry(
                "free",
                "array_like",
                (
                    f"Values of the held joints {', '.join(free)}: ({len(free)},), or",
                    f"(N, {len(free)}) for a batch.",
                ),
            ),
        )
        if free
        else ()
    )
    return Doc(
        (
            "Every joint configuration whose ``fk`` is the pose T (closed form, ``IK_CLASS``).",
            *_ik_reach(n),
            "",
            "Revolute angles are wrapped into (-pi, pi]; with ``limits`` each solution is",
            "shifted by multiples of 2 pi into [Q_MIN, Q_MAX] where it can be, dropped where",
            "not. Solutions come in the solver's branch order, or nearest ``q_near`` first",
            "(Euclidean distance in joint space). Where a family of solutions exists (wrist",
            "axes aligned, the wrist centre on the first axis) one representative is",
            "returned, its free joint at ``q_near``'s value (0 from its reference without",
            "it); an unreachable pose has no solution (an empty array, count 0).",
        ),
        (
            DocEntry("T", "array_like", ("Pose of the tip (as ``fk``), (4, 4) or (N, 4, 4).",)),
            DocEntry(
                "q_near",
                "array_like, optional",
                (f"Shape ({nj},), or (N, {nj}) for a batch: sort by distance to it.",),
            ),
            DocEntry("limits", "bool", ("Keep only solutions inside the joint limits.",)),
            *held,
        ),
        (
            DocEntry(
                "q",
                "ndarray",
                (
                    f"One pose: (K, {nj}), K <= IK_MAX_SOLUTIONS. A batch: (solutions",
                    f"(N, IK_MAX_SOLUTIONS, {nj}) padded with NaN, counts (N,)).",
                ),
            ),
        ),
    )


def ik_functions(d: Derivation, nj: int, names: tuple[str, str]) -> KindFunctions:
    """``ik`` and its constants ``IK_CLASS``, ``IK_MAX_SOLUTIONS``."""
    from .ik import ik_program

    geometry = d.output("ik")
    free = tuple(d.variables[j[0]] for j in geometry.free)
    function = IkFunction(
        geometry,
        ik_program(geometry),
        _ik_doc(nj, free, len(geometry.H)),
    )
    return ["IK_CLASS", "IK_MAX_SOLUTIONS", "ik"], [function]


def derivatives_functions(d: Derivation, nj: int, names: tuple[str, str]) -> KindFunctions:
    """The derivatives' functions (``routines.derivatives``): large routines, so one
    configuration runs the batch's bindings as they are (``model_function``'s ``inline``)."""
    from .derivatives import derivative_specs

    functions = [
        model_function(d, name, args, outputs, doc, inline=False, wide=True)
        for name, args, outputs, doc in derivative_specs(d, nj, _payload(d), _PAYLOAD_DOCS)
    ]
    return [f.single.name for f in functions], [*functions]


def centroidal_functions(d: Derivation, nj: int, names: tuple[str, str]) -> KindFunctions:
    """``TOTAL_MASS`` and the centroidal functions (``routines.centroidal``)."""
    from .centroidal import centroidal_specs

    functions: list[Any] = [Constant("TOTAL_MASS", float(d.output("total_mass")))]
    functions += [
        model_function(d, name, args, output, doc, zero_load)
        for name, args, output, doc, zero_load in centroidal_specs(
            d, nj, _payload(d), _PAYLOAD_DOCS
        )
    ]
    return ["TOTAL_MASS", *(f.single.name for f in functions[1:])], functions


KIND_FUNCTIONS: dict[str, Callable[[Derivation, int, tuple[str, str]], KindFunctions]] = {
    "kinematics": kinematics_functions,
    "gravity": gravity_functions,
    "dynamics": dynamics_functions,
    "coriolis": coriolis_functions,
    "ik": ik_functions,
    "derivatives": derivatives_functions,
    "centroidal": centroidal_functions,
}
"""The routines of each model kind (``derive.kinds.KINDS``; a test checks both hold the
same kinds): (derivation, NJ, (kinmodel name, gravmodel name)) -> exports, functions; a
``Constant`` among the functions becomes a module constant (``TOTAL_MASS``)."""


_FLOATING_Q = (
    "Configuration: base position (3), base quaternion x, y, z, w (4, normalised",
    "here), then the joint variables; shape ({nq},), or (N, {nq}) for a batch.",
)
_BALL_Q = (
    "Joint variables (a ball joint's quaternion x, y, z, w: 4 entries, normalised",
    "here); shape ({nq},), or (N, {nq}) for a batch.",
)
_FLOATING_EXPORTS = ("difference", "from_mujoco", "integrate", "neutral", "to_mujoco")
"""The configuration helpers of a floating module (``emit/runtime/floating.py``)."""


def _floating_docs(function: Any, nq: int, floating: bool = True) -> Any:
    """``function`` with its ``q`` entry saying what a floating configuration (or one with
    ball joints) holds."""
    from dataclasses import replace

    def doc(d: Doc | None) -> Doc | None:
        if d is None:
            return None
        text = tuple(line.format(nq=nq) for line in (_FLOATING_Q if floating else _BALL_Q))
        params = tuple(replace(e, text=text) if e.name == "q" else e for e in d.parameters)
        return replace(d, parameters=params)

    def routine(r: Routine) -> Routine:
        return replace(r, doc=doc(r.doc))

    if isinstance(function, ModelFunction):  # (keeping ``wide``: the derivatives' kernels)
        return replace(function, single=routine(function.single), batch=routine(function.batch))
    if isinstance(function, (SeedPose, SeedGravity)):
        return type(function)(routine(function.routine))
    return function


def model_module(request: ModelRequest, derivation: Derivation | None = None) -> ModelModule:
    """The module of ``request`` (derived here unless ``derivation`` is given): the
    functions of each of its kinds, in registry order. Shapes are the velocity's (``NV``:
    the joints', after the base's six when floating), the configuration's ``NQ``."""
    names = function_names(request)  # fail early on a bad name
    d = derive(request) if derivation is None else derivation
    model = request.model
    nj = len(d.variables)
    nq, nv = len(d.q), len(d.qd)
    exports = ["BASE", "DESCRIPTION", "FLOATING", "FRAMES", "GENERATOR_VERSION", "GRAVITY"]
    exports += ["JOINT_NAMES", "NAME", "NJ", "NQ", "NV"]
    exports += ["Q_MAX", "Q_MIN", "SOURCES", "SOURCE_SHA256", "TIP"]
    functions: list[ModelFunction | SeedPose | SeedGravity | IkFunction] = []
    kind_constants: list[Constant] = []
    for kind in ordered(request.kinds):
        more, made = KIND_FUNCTIONS[kind.name](d, nv, names)
        exports += more
        functions += [f for f in made if not isinstance(f, Constant)]
        kind_constants += [f for f in made if isinstance(f, Constant)]
    balls = _balls(request, d)
    if request.floating or balls:
        functions = [_floating_docs(f, nq, request.floating) for f in functions]
        exports += _FLOATING_EXPORTS
    constants = (
        Constant("NAME", request.name),
        Constant("DESCRIPTION", request.description),
        Constant("JOINT_NAMES", tuple(d.variables)),
        Constant("NJ", nj),
        Constant("FLOATING", bool(request.floating)),
        Constant("NQ", nq),
        Constant("NV", nv),
        Constant("BASE", request.base),
        Constant("TIP", request.tip),
        Constant("FRAMES", tuple(request.frames)),
        Constant("Q_MIN", tuple(float(model.joint(v).lower) for v in d.variables)),
        Constant("Q_MAX", tuple(float(model.joint(v).upper) for v in d.variables)),
        Constant("GRAVITY", tuple(float(v) for v in request.gravity_vector)),
        Constant("SOURCES", tuple((str(n), str(h)) for n, h in request.sources)),
        Constant("SOURCE_SHA256", request.sources[0][1] if request.sources else ""),
        Constant("GENERATOR_VERSION", __version__),
        *kind_constants,
    )
    if request.floating or balls:  # what the configuration helpers read
        constants += _helper_constants(request, d, balls)
    return ModelModule(
        name=request.name,
        nj=nj,
        doc=module_doc(),
        digests=source_digests(request),
        constants=constants,
        exports=tuple(sorted(exports)),
        functions=tuple(functions),
        kinds=request.kinds,
        absent=absent_functions(request.kinds),
        nq=nq,
        nv=nv,
        floating=request.floating,
        balls=balls,
    )


def absent_functions(kinds: frozenset[str]) -> tuple[tuple[str, str], ...]:
    """(function, message) for each function of a kind split from one of ``kinds`` (and
    not among them): ``coriolis_matrix`` in a module with ``dynamics`` and no ``coriolis``."""
    out = []
    for kind in KINDS.values():
        if kind.split_from in kinds and kind.name not in kinds:
            for name in kind.names:
                message = (
                    f"{name} is in model kind {kind.name!r}, which {kind.split_from!r} no "
                    f"longer brings: build with {kind.name!r} among the robot's models"
                )
                out.append((name, message))
    return tuple(out)


def _helper_constants(
    request: ModelRequest, d: Derivation, balls: tuple[tuple[int, int], ...]
) -> tuple[Constant, ...]:
    """``_BALLS`` (each ball joint's start in q and in a velocity) and ``_LINEAR_Q``,
    ``_LINEAR_V`` (the other joints' entries): what ``integrate`` and the others read."""
    at_q, at_v = (7, 6) if request.floating else (0, 0)
    linear_q, linear_v = [], []
    for name in d.variables:
        joint = request.model.joint(name)
        if not joint.ball:
            linear_q.append(at_q)
            linear_v.append(at_v)
        at_q, at_v = at_q + joint.nq, at_v + joint.nv
    return (
        Constant("_BALLS", balls),
        Constant("_LINEAR_Q", tuple(linear_q)),
        Constant("_LINEAR_V", tuple(linear_v)),
    )


def _balls(request: ModelRequest, d: Derivation) -> tuple[tuple[int, int], ...]:
    """(start in q, start in a velocity) of each ball joint variable."""
    model = request.model
    q_at, v_at = (7, 6) if request.floating else (0, 0)
    out = []
    for name in d.variables:
        joint = model.joint(name)
        if joint.ball:
            out.append((q_at, v_at))
        q_at, v_at = q_at + joint.nq, v_at + joint.nv
    return tuple(out)
