"""MJCF tendons and equality constraints that couple joints: warned, or modelled as mimics.

A module is a tree of joints; MuJoCo's tendons and equality constraints add what a tree
cannot hold. The spec key ``couplings`` (``"ignore"``, the default, or ``"mimic"``)
says what to do with them; this module is the one place that reads them from MuJoCo's
compiled model (names follow :func:`mujoco_names`' rule: ``tendon<id>``,
``equality<id>`` for unnamed ones).

- ``"ignore"``: one KinModelsWarning line per kind (fixed tendons, spatial tendons, joint,
  tendon, weld, connect, flex equalities) naming the file, each tendon or constraint and
  its joints (bodies), and what the module leaves out: a tendon's passive forces
  (stiffness, damping, limits) and the actuators on it, an equality's constraint.
- ``"mimic"``: every active joint or tendon equality must be a *linear coupling of
  exactly two joints* of the model; it becomes a mimic joint. MuJoCo writes both as
  ``sum_i k_i (q_i - qpos0_i) = a0``: a joint equality ``joint1 = joint2`` with
  ``polycoef = a0 a1 0 0 0`` has ``k = {joint1: 1, joint2: -a1}``; a tendon equality
  holds a fixed tendon's length at ``length0 + a0`` (``k`` = the tendon's joint
  coefficients), or ties it to a second fixed tendon with ``a1`` (``k`` = the first
  tendon's coefficients minus ``a1`` times the second's). Of the two joints the one
  later in the file follows the earlier (a finger's distal joint follows the middle one):
  ``q_f = -k_l / k_f * q_l + (qpos0_f + a0 / k_f + k_l / k_f * qpos0_l)``. A fixed tendon
  that no equality holds is no constraint (its length is free; what acts on it is force)
  and is still warned. Anything else an equality holds is one DescriptionError line
  naming the file, the equality and why: a nonlinear ``polycoef``, one joint or more
  than two, a spatial tendon, a joint that two equalities couple, a weld, connect or
  flex equality (a closed loop). Inactive equalities (``active="false"``) are warned,
  never modelled.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, replace
from typing import Any

from ..errors import DescriptionError, KinModelsWarning
from ..model import Mimic, RobotModel

COUPLINGS: tuple[str, ...] = ("ignore", "mimic")
"""Values of the spec key ``couplings``; the first is the default."""

_EQ_KINDS = {
    "mjEQ_CONNECT": "connect",
    "mjEQ_WELD": "weld",
    "mjEQ_JOINT": "joint",
    "mjEQ_TENDON": "tendon",
}


@dataclass(frozen=True)
class Coupling:
    """One tendon or equality constraint of a compiled MuJoCo model.

    ``kind`` is ``"fixed tendon"``, ``"spatial tendon"`` or ``"<type> equality"``;
    ``joints`` (or ``bodies``) what it involves, by model name; ``terms`` the linear
    relation ``sum k (q - qpos0) = constant`` as (joint, k) when it is one (else None,
    ``problem`` saying why); ``tendons`` the tendons an equality holds (their own
    warning is then left out when the equality is modelled).
    """

    kind: str
    name: str
    joints: tuple[str, ...] = ()
    bodies: tuple[str, ...] = ()
    terms: tuple[tuple[str, float], ...] | None = None
    constant: float = 0.0
    problem: str = ""
    active: bool = True
    tendons: tuple[str, ...] = ()

    @property
    def equality(self) -> bool:
        return self.kind.endswith("equality")

    def described(self) -> str:
        """``'name' (joints 'a', 'b')`` for messages."""
        if self.joints:
            what = "joint" if len(self.joints) == 1 else "joints"
            inside = f"{what} {', '.join(repr(j) for j in self.joints)}"
        elif self.bodies:
            inside = f"bodies {', '.join(repr(b) for b in self.bodies)}"
        else:
            inside = "no joint"
        if self.tendons and self.equality:
            inside = f"tendon {', '.join(repr(t) for t in self.tendons)}: {inside}"
        return f"{self.name!r} ({inside}{'' if self.active else '; inactive'})"


def read_couplings(mj: Any, bodies: list[str], joints: list[str]) -> tuple[Coupling, ...]:
    """Every tendon and equality constraint of ``mj`` (tendons first, in id order)."""
    import mujoco

    from .mujoco_names import object_names

    tendon_names = object_names(mj, mujoco.mjtObj.mjOBJ_TENDON, "tendon", mj.ntendon)
    eq_names = object_names(mj, mujoco.mjtObj.mjOBJ_EQUALITY, "equality", mj.neq)
    wrap_joint = int(mujoco.mjtWrap.mjWRAP_JOINT)

    tendons: list[tuple[tuple[tuple[int, float], ...] | None, tuple[str, ...]]] = []
    out: list[Coupling] = []
    for t in range(mj.ntendon):
        adr, num = int(mj.tendon_adr[t]), int(mj.tendon_num[t])
        wraps = range(adr, adr + num)
        if all(int(mj.wrap_type[w]) == wrap_joint for w in wraps):
            terms = tuple((int(mj.wrap_objid[w]), float(mj.wrap_prm[w])) for w in wraps)
            names = tuple(joints[j] for j, _ in terms)
            tendons.append((terms, names))
            out.append(Coupling("fixed tendon", tendon_names[t], joints=names))
        else:
            tendons.append((None, ()))
            out.append(Coupling("spatial tendon", tendon_names[t]))
    kinds = {int(getattr(mujoco.mjtEq, k)): v for k, v in _EQ_KINDS.items()}
    for e in range(mj.neq):
        kind = kinds.get(int(mj.eq_type[e]), "flex")
        name, active = eq_names[e], bool(mj.eq_active0[e])
        id1, id2 = int(mj.eq_obj1id[e]), int(mj.eq_obj2id[e])
        poly = [float(v) for v in mj.eq_data[e][:5]]
        if kind in ("connect", "weld"):
            objtype = int(mj.eq_objtype[e]) if hasattr(mj, "eq_objtype") else 1
            objects = [
                bodies[i]
                if objtype == int(mujoco.mjtObj.mjOBJ_BODY)
                else (mujoco.mj_id2name(mj, objtype, i) or f"site{i}")
                for i in (id1, id2)
                if i >= 0
            ]
            if id2 < 0:
                objects.append(bodies[0])
            out.append(
                Coupling(
                    f"{kind} equality",
                    name,
                    bodies=tuple(objects),
                    problem="it closes a kinematic loop, which a mimic joint cannot model",
                    active=active,
                )
            )
            continue
        if kind == "flex":
            out.append(
                Coupling(
                    "flex equality", name, problem="a mimic joint cannot model it", active=active
                )
            )
            continue
        terms: dict[int, float] = {}
        problem = ""
        tendon_of: tuple[str, ...] = ()
        if kind == "joint":
            sides = [(id1, 1.0)] + ([(id2, -poly[1])] if id2 >= 0 else [])
            for j, k in sides:  # MuJoCo allows hinge and slide joints only
                terms[j] = terms.get(j, 0.0) + k
            involved = tuple(joints[j] for j, _ in sides)
        else:
            involved_list: list[str] = []
            sides_t = [(id1, 1.0)] + ([(id2, -poly[1])] if id2 >= 0 else [])
            tendon_of = tuple(tendon_names[t] for t, _ in sides_t)
            for t, scale in sides_t:
                tendon_terms, names = tendons[t]
                if tendon_terms is None:
                    problem = problem or f"tendon {tendon_names[t]!r} is a spatial tendon"
                    continue
                involved_list.extend(n for n in names if n not in involved_list)
                for j, coef in tendon_terms:
                    terms[j] = terms.get(j, 0.0) + scale * coef
            involved = tuple(involved_list)
        second = id2 >= 0
        if second and any(poly[2:]):
            problem = problem or (
                f"its polycoef {' '.join(repr(p) for p in poly)} is not linear "
                "(a2, a3, a4 must be 0)"
            )
        nonzero = tuple((joints[j], k) for j, k in terms.items() if k != 0.0)
        if not problem and len(nonzero) == 1:
            problem = f"it holds joint {nonzero[0][0]!r} at a constant, not to another joint"
        elif not problem and len(nonzero) != 2:
            count = "no joint" if not nonzero else f"{len(nonzero)} joints"
            problem = f"it couples {count}; a mimic joint couples exactly two"
        out.append(
            Coupling(
                f"{kind} equality",
                name,
                joints=involved,
                terms=None if problem else tuple(sorted(nonzero, key=lambda t: joints.index(t[0]))),
                constant=poly[0],
                problem=problem,
                active=active,
                tendons=tendon_of,
            )
        )
    return tuple(out)


def apply_couplings(model: RobotModel, mj: Any, mode: str, source: str) -> RobotModel:
    """``model`` with its couplings handled as ``mode`` says (see the module docstring)."""
    if mj.ntendon == 0 and mj.neq == 0:
        return model
    from .mujoco_names import mujoco_names

    bodies, jnames = mujoco_names(mj)
    couplings = read_couplings(mj, bodies, jnames)
    modelled: dict[str, Mimic] = {}
    held: set[str] = set()  # tendons whose length a modelled equality holds
    by_follower: dict[str, str] = {}
    left = list(couplings)
    if mode == "mimic":
        left = []
        for c in couplings:
            if not (c.equality and c.active):
                left.append(c)
                continue
            if c.problem or c.terms is None:
                raise DescriptionError(
                    f'{source}: couplings = "mimic" cannot model {c.kind} {c.described()}: '
                    f"{c.problem}"
                )
            (leader, k_l), (follower, k_f) = c.terms
            if follower in by_follower:
                raise DescriptionError(
                    f'{source}: couplings = "mimic" cannot model {c.kind} {c.described()}: '
                    f"joint {follower!r} is coupled by {by_follower[follower]!r} too, and a "
                    "mimic joint follows one joint"
                )
            by_follower[follower] = c.name
            q_l = model.joint(leader).reference
            q_f = model.joint(follower).reference
            modelled[follower] = Mimic(leader, -k_l / k_f, q_f + c.constant / k_f + k_l / k_f * q_l)
            held.update(c.tendons)
        left = [c for c in left if not (c.kind == "fixed tendon" and c.name in held)]
    _warn(left, source, mode)
    if not modelled:
        return model
    joints = tuple(
        replace(j, mimic=modelled[j.name]) if j.name in modelled else j for j in model.joints
    )
    return replace(model, joints=joints)


TENDON_FORCES = "passive forces (stiffness, damping, limits) and the actuators on"
"""What a module leaves out of a tendon that no modelled equality holds."""


def _warn(couplings: list[Coupling], source: str, mode: str) -> None:
    """One KinModelsWarning per kind of coupling the module leaves out."""
    kinds: dict[str, list[Coupling]] = {}
    for c in couplings:
        kinds.setdefault(c.kind, []).append(c)
    for kind, items in kinds.items():
        plural = (
            kind if len(items) == 1 else kind[:-1] + "ies" if kind.endswith("y") else f"{kind}s"
        )
        listed = ", ".join(c.described() for c in items)
        one = len(items) == 1
        what = "the constraint"
        if kind.endswith("tendon"):
            what = f"{'its' if one else 'their'} {TENDON_FORCES} {'it' if one else 'them'}"
        hint = ""
        if mode == "ignore" and kind in ("joint equality", "tendon equality"):
            hint = '; couplings = "mimic" models a linear coupling of two joints as a mimic joint'
        warnings.warn(
            f"{source}: {plural} {listed} {'couples' if one else 'couple'} joints; the module "
            f"leaves out {what}{hint}",
            KinModelsWarning,
            stacklevel=3,
        )


__all__ = ["COUPLINGS", "Coupling", "apply_couplings", "read_couplings"]
