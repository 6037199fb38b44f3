"""How this package names MuJoCo's objects: one rule for the MJCF loader, its couplings,
verify and the tests (an unnamed object is ``<stem><id>``, ``_`` appended until free)."""

from __future__ import annotations

from typing import Any

__all__ = ["mujoco_names", "object_names", "unique_name"]


def unique_name(name: str, taken: set[str]) -> str:
    """``name``, with ``_`` appended until it is not in ``taken`` (then it is)."""
    while name in taken:
        name += "_"
    taken.add(name)
    return name


def mujoco_names(mj: Any) -> tuple[list[str], list[str]]:
    """The names of every body and joint of a compiled model, as this package names them.

    MuJoCo's own name where there is one; an unnamed body or joint is ``body<id>`` /
    ``joint<id>`` with ``_`` appended until the name is free; an unnamed world body is
    ``world``. The loader, ``verify`` and the tests all use this one rule.
    """
    import mujoco

    bodies = object_names(mj, mujoco.mjtObj.mjOBJ_BODY, "body", mj.nbody)
    joints = object_names(mj, mujoco.mjtObj.mjOBJ_JOINT, "joint", mj.njnt)
    if bodies and not mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_BODY, 0):
        bodies[0] = "world"
    return bodies, joints


def object_names(mj: Any, obj: Any, stem: str, count: int) -> list[str]:
    """The names of the ``count`` objects of MuJoCo type ``obj`` by :func:`mujoco_names`'
    rule (an unnamed one is ``<stem><id>``, ``_`` appended until free): bodies, joints,
    and the tendons and equalities ``mjcf_couplings`` names."""
    import mujoco

    raw = [mujoco.mj_id2name(mj, obj, i) or "" for i in range(count)]
    taken = {n for n in raw if n}
    return [n or unique_name(f"{stem}{i}", taken) for i, n in enumerate(raw)]
