"""The functions of the ``centroidal`` kind: what each computes and says (outputs, arguments
and docstring), from a derivation holding ``derive.centroidal``'s outputs.

``routines.model`` turns each into a public function (one configuration or a batch) and
``TOTAL_MASS`` into a module constant.
"""

from __future__ import annotations

from typing import Any

from .routine import Argument, ArgumentKind, Doc, DocEntry, Output

__all__ = ["centroidal_specs"]

Spec = tuple[str, tuple[Argument, ...], Output, Doc, bool]
"""(name, arguments, output, docstring, payload-free variant) of one function."""

_BASE_FRAME = (
    "Base-frame axes (the world for a fixed base); the bodies are those the joint",
    "variables move (``TOTAL_MASS``) and the payload (``load`` at ``com``, tip frame).",
)
_WORLD_FRAME = (
    "World axes, the centre of mass in the world; the bodies are the floating base, what",
    "it carries and what the joints move (``TOTAL_MASS``) and the payload (``load`` at",
    "``com``, tip frame).",
)


def _entries(M: Any, rows: int, cols: int) -> tuple[Any, ...]:
    return tuple(M[i, j] for i in range(rows) for j in range(cols))


def centroidal_specs(
    d: Any, nj: int, payload: tuple[Argument, ...], payload_docs: tuple[DocEntry, ...]
) -> list[Spec]:
    """``com``, ``com_jacobian``, ``centroidal_momentum_matrix`` and ``centroidal_bias``;
    ``payload`` the ``load``/``com`` arguments every dynamics function takes, with docs."""
    q = Argument("q", tuple(d.q))
    qd = Argument("qd", tuple(d.qd), ArgumentKind.VELOCITY)
    q_doc = DocEntry(
        "q", "array_like", (f"Joint variables, shape ({nj},), or (N, {nj}) for a batch.",)
    )
    qd_doc = DocEntry(
        "qd", "array_like", (f"Joint velocities, shape ({nj},), or (N, {nj}) for a batch.",)
    )
    A = d.output("centroidal_momentum_matrix")
    world = d.output("centroidal_axes") == "world"
    frame = _WORLD_FRAME if world else _BASE_FRAME
    where = "the world" if world else "the base frame"
    return [
        (
            "com",
            (q, *payload),
            Output("c", (3,), tuple(d.output("com"))),
            Doc(
                (f"Centre of mass in {where} (Pinocchio's centerOfMass).", "", *frame),
                (q_doc, *payload_docs),
                (DocEntry("c", "ndarray", ("Shape (3,), or (N, 3) for a batch.",)),),
            ),
            True,
        ),
        (
            "com_jacobian",
            (q, *payload),
            Output("Jc", (3, nj), _entries(d.output("com_jacobian"), 3, nj)),
            Doc(
                (
                    "Jacobian of the centre of mass: its velocity is ``com_jacobian(q) @ qd``",
                    "(Pinocchio's jacobianCenterOfMass).",
                    "",
                    *frame,
                ),
                (q_doc, *payload_docs),
                (DocEntry("Jc", "ndarray", (f"Shape (3, {nj}), or (N, 3, {nj}) for a batch.",)),),
            ),
            True,
        ),
        (
            "centroidal_momentum_matrix",
            (q, *payload),
            Output("A", (6, nj), _entries(A, 6, nj)),
            Doc(
                (
                    "Centroidal momentum matrix A_G(q): ``A_G @ qd`` is the linear momentum",
                    "(rows 0-2) and the angular momentum about the centre of mass (rows 3-5)",
                    "(Orin, Goswami and Lee 2013; Pinocchio's ccrba). Rows 0-2 are",
                    "``(TOTAL_MASS + load) * com_jacobian(q)``.",
                    "",
                    *frame,
                ),
                (q_doc, *payload_docs),
                (DocEntry("A", "ndarray", (f"Shape (6, {nj}), or (N, 6, {nj}) for a batch.",)),),
            ),
            False,
        ),
        (
            "centroidal_bias",
            (q, qd, *payload),
            Output("dh", (6,), tuple(d.output("centroidal_bias"))),
            Doc(
                (
                    "Time derivative of the centroidal momentum at zero acceleration,",
                    "``d/dt(A_G(q)) @ qd``, so that dh_G/dt = ``A_G @ qdd + centroidal_bias``",
                    "(Pinocchio's computeCentroidalMomentumTimeVariation with a = 0: dhg);",
                    "linear part first, then the angular part about the centre of mass.",
                    "",
                    *frame,
                ),
                (q_doc, qd_doc, *payload_docs),
                (DocEntry("dh", "ndarray", ("Shape (6,), or (N, 6) for a batch.",)),),
            ),
            False,
        ),
    ]
