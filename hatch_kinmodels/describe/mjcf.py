"""Read an MJCF file into a RobotModel through MuJoCo's own compiler.

``mujoco.MjModel.from_xml_path`` applies ``<default>`` classes, ``childclass``,
``<include>``, ``<frame>``, ``eulerseq``, degrees vs radians, inertia from geoms,
joint ``pos`` and ``ref``; we read only the compiled arrays, so the model is what
MuJoCo simulates:

- every body is a link with its MuJoCo name; the world body is the link ``world``;
  the body frame, mass, com (``body_ipos``) and inertia
  (``R(body_iquat) diag(body_inertia) R^T``) come from the compiled model;
- a body's first joint has ``origin = (body_pos, body_quat)``; a body with several
  joints becomes a chain: after each joint but the last comes a massless link named
  ``"<body>/<joint>"``, and the following joints have an identity origin; a body
  without joints hangs on a fixed joint named ``"<body>/weld"``;
- hinge -> revolute (continuous when unlimited), slide -> prismatic; the pivot is
  ``jnt_pos``, the axis ``jnt_axis`` and the reference ``qpos0``: the joint variable
  is MuJoCo's qpos, and a hinge turns by ``qpos - qpos0`` about the line through
  the pivot, as in ``mj_kinematics``; ``dof_armature`` is the joint's armature;
- ball joints are ``ball`` joints (a quaternion, 4 entries of q; the angular velocity in
  the child frame, 3 of a velocity, as MuJoCo's qvel); free joints are fixed joints held
  at qpos0 (``Joint.held`` = "free"): a chain through one is refused unless its body is a
  floating base;
- unnamed bodies and joints are named ``body<id>`` / ``joint<id>`` (MuJoCo ids),
  with ``_`` appended until the name is free (:func:`mujoco_names`, the one place
  that rule is written).

The files MuJoCo reads to compile a model come from one walk of the XML
(:func:`walk_mjcf`), which also runs the hostile-XML guard on each XML file before
MuJoCo sees it: the main file, its ``<include>`` files, sub-models
(``<asset><model file=...>``) with their own includes, and the assets (meshes,
textures, height fields, skins) of each.

The model name is ``<mujoco model=...>`` (default: the file stem). Tendons and
equality constraints are warned, or with ``couplings = "mimic"`` linear couplings of
two joints become mimic joints (``mjcf_couplings``).
"""

from __future__ import annotations

import difflib
import math
import os
import re
import warnings
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import DescriptionError, KinModelsError, KinModelsWarning, SpecError
from ..model import Joint, Link, RobotModel, floats
from ..model.transforms import (
    IDENTITY4,
    as_matrix4,
    as_vector3,
    make_transform,
    quat_to_matrix,
    rotate_inertia,
)
from ..options import Where, read_string
from .base import Description, DescriptionFormat, Reference
from .mjcf_couplings import COUPLINGS, apply_couplings
from .mujoco_names import mujoco_names, unique_name
from .xml import load_xml

INSTALL_HINT = 'pip install "hatch-kinmodels[mjcf]" (or pip install mujoco)'


def import_mujoco(source: str) -> Any:
    """The mujoco module; KinModelsError saying what to install when it is missing."""
    try:
        import mujoco
    except ImportError:
        raise KinModelsError(
            f"{source}: reading MJCF needs MuJoCo, which is not installed; {INSTALL_HINT}"
        ) from None
    return mujoco


def load_mjcf(
    path: str | os.PathLike[str], *, source: str | None = None, couplings: str = "ignore"
) -> RobotModel:
    """The RobotModel of the MJCF file ``path`` (includes resolved by MuJoCo).

    ``source`` names the file in error messages and in the model (default:
    ``str(path)`` as given; it is never made absolute). ``couplings`` says what becomes
    of tendons and equality constraints (``mjcf_couplings``: warned, or mimic joints).
    """
    src = str(path) if source is None else source
    root = walk_mjcf(Path(path), src).root
    mujoco = import_mujoco(src)
    try:
        with mujoco_warnings_as_python():
            mj = mujoco.MjModel.from_xml_path(os.fspath(path))
    except Exception as exc:  # MuJoCo raises ValueError with a multi-line message
        raise DescriptionError(
            f"{src}: MuJoCo cannot compile the model: {_one_line(exc)}"
        ) from None
    name = root.get("model") if root is not None else None
    model = model_from_mujoco(mj, name=name or Path(path).stem, source=src)
    return apply_couplings(model, mj, couplings, src)


@contextmanager
def mujoco_warnings_as_python() -> Iterator[None]:
    """Turn MuJoCo's warnings into KinModelsWarnings while the block runs.

    MuJoCo otherwise appends them to MUJOCO_LOG.TXT in the working folder, which during
    a build is the project root (and would end up in the next sdist).
    """
    import mujoco

    def warn(message: str) -> None:
        warnings.warn(f"MuJoCo: {' '.join(message.split())}", KinModelsWarning, stacklevel=2)

    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(warn)
    try:
        yield
    finally:
        mujoco.set_mju_user_warning(previous)


def _one_line(exc: BaseException) -> str:
    text = " ".join(part.strip() for part in str(exc).splitlines() if part.strip())
    text = re.sub(r"^(XML )?Error:\s*", "", text)
    return text or type(exc).__name__


def model_from_mujoco(mj: Any, *, name: str, source: str) -> RobotModel:
    """A RobotModel from a compiled ``mujoco.MjModel`` (see the module docstring)."""
    import mujoco

    bodies, jnames = mujoco_names(mj)
    link_taken, joint_taken = set(bodies), set(jnames)

    kinds = mujoco.mjtJoint
    hinge, slide = int(kinds.mjJNT_HINGE), int(kinds.mjJNT_SLIDE)
    ball, free = int(kinds.mjJNT_BALL), int(kinds.mjJNT_FREE)
    links: list[Link] = []
    joints: list[Joint] = []
    for b in range(mj.nbody):
        body = bodies[b]
        links.append(_link(mj, b, body))
        if b == 0:
            continue
        parent = bodies[int(mj.body_parentid[b])]
        origin = as_matrix4(
            make_transform(quat_to_matrix(mj.body_quat[b]), np.array(mj.body_pos[b]))
        )
        count, first = int(mj.body_jntnum[b]), int(mj.body_jntadr[b])
        if count == 0:
            joints.append(
                Joint(
                    unique_name(f"{body}/weld", joint_taken), "fixed", parent, body, origin=origin
                )
            )
            continue
        for k in range(count):
            j = first + k
            jname = jnames[j]
            child = body if k == count - 1 else unique_name(f"{body}/{jname}", link_taken)
            if child != body:
                links.append(Link(child))
            jtype = int(mj.jnt_type[j])
            qpos0 = float(mj.qpos0[int(mj.jnt_qposadr[j])])
            if jtype == free:  # MuJoCo places a free body at qpos0 in the world frame
                adr = int(mj.jnt_qposadr[j])
                q0 = np.array(mj.qpos0[adr : adr + 7])
                origin = as_matrix4(make_transform(quat_to_matrix(q0[3:]), q0[:3]))
                joints.append(Joint(jname, "fixed", parent, child, origin=origin, held="free"))
            elif jtype == ball:  # three rotations about its pos, from the body's own pose
                joints.append(
                    Joint(
                        name=jname,
                        type="ball",
                        parent=parent,
                        child=child,
                        origin=origin,
                        pivot=as_vector3(mj.jnt_pos[j]),
                        armature=float(mj.dof_armature[int(mj.jnt_dofadr[j])]),
                    )
                )
            elif jtype in (hinge, slide):
                limited = bool(mj.jnt_limited[j])
                lower, upper = (
                    (float(mj.jnt_range[j][0]), float(mj.jnt_range[j][1]))
                    if limited
                    else (-math.inf, math.inf)
                )
                if jtype == hinge:
                    kind = "revolute" if limited else "continuous"
                    pivot = as_vector3(mj.jnt_pos[j])
                else:
                    kind, pivot = "prismatic", (0.0, 0.0, 0.0)
                joints.append(
                    Joint(
                        name=jname,
                        type=kind,  # type: ignore[arg-type]
                        parent=parent,
                        child=child,
                        origin=origin,
                        axis=_axis(mj.jnt_axis[j]),
                        pivot=pivot,
                        reference=qpos0,
                        lower=lower,
                        upper=upper,
                        armature=float(mj.dof_armature[int(mj.jnt_dofadr[j])]),
                    )
                )
            else:  # pragma: no cover - MuJoCo has no other joint types
                raise DescriptionError(f"{source}: joint {jname!r} has an unknown MuJoCo type")
            parent, origin = child, IDENTITY4
    return RobotModel(name=name, source=source, links=tuple(links), joints=tuple(joints))


def _axis(axis: Any) -> tuple[float, float, float]:
    a = np.array(axis, dtype=float)
    norm = floats.norm(a)
    return as_vector3(a / norm) if norm > 0 else as_vector3(a)


def _link(mj: Any, b: int, name: str) -> Link:
    mass = float(mj.body_mass[b])
    moments = np.array(mj.body_inertia[b], dtype=float)
    if mass == 0.0 and not moments.any():
        return Link(name)
    inertia = rotate_inertia(quat_to_matrix(mj.body_iquat[b]), np.diag(moments))
    return Link(
        name=name,
        mass=mass,
        com=as_vector3(mj.body_ipos[b]),
        inertia=tuple(as_vector3(row) for row in inertia),  # type: ignore[arg-type]
    )


# -- the files MuJoCo reads ----------------------------------------------------------

MAX_XML_FILES = 256
"""Most XML files (includes and sub-models) one MJCF model may reach."""

_FILE_ATTRIBUTES = ("file", "fileback", "filedown", "filefront", "fileleft", "fileright", "fileup")
"""Attributes naming the files MuJoCo opens for an asset."""
_ASSET_DIRS = {"mesh": "meshdir", "hfield": "meshdir", "skin": "meshdir", "texture": "texturedir"}
"""The ``<compiler>`` folder each asset kind is relative to (``assetdir`` otherwise)."""


@dataclass(frozen=True)
class MjcfFiles:
    """What one walk of an MJCF model found: its root element and every file it reads."""

    root: Any
    xml: tuple[Path, ...]
    """The main file, then every include and sub-model (and their includes), walk order."""
    assets: tuple[Path, ...]
    """Meshes, textures, height fields and skins, each once, in document order."""


def walk_mjcf(main: Path, source: str) -> MjcfFiles:
    """Check every XML file of the model at ``main`` and list every file MuJoCo reads.

    Paths resolve as MuJoCo 3 resolves them (measured): an ``<include>`` is relative to
    the folder of its model's main file, else to the including file's folder; a
    sub-model (``<asset><model file=...>``) is a model of its own, whose includes and
    assets are relative to its file's folder; an asset is relative to the model's
    ``<compiler>`` ``meshdir``/``texturedir`` (or ``assetdir``). A file that does not
    exist is left out: MuJoCo names it when it compiles. Each XML file passes the
    hostile-XML guard (``describe.xml``) before anything else reads it.
    """
    xml: dict[Path, None] = {}
    assets: dict[Path, None] = {}
    main_root = None
    models: list[tuple[Path, str]] = [(main, source)]  # model main files: (path, shown)
    while models:
        model_main, model_shown = models.pop(0)
        model_dir = model_main.parent
        files: list[tuple[Path, Any]] = []
        todo = [(model_main, model_shown)]
        while todo:
            file, shown = todo.pop(0)
            key = Path(os.path.normpath(file))
            if key in xml:
                continue
            xml[key] = None
            if len(xml) > MAX_XML_FILES:
                raise DescriptionError(
                    f"{source}: more than {MAX_XML_FILES} XML files are reached through "
                    "<include> and <model>; refused"
                )
            root = load_xml(file, shown)
            main_root = root if main_root is None else main_root
            files.append((file, root))
            for element in (e for e in root.iter() if e.tag in ("include", "model")):
                target = element.get("file")
                found = _first_file(target, (model_dir, file.parent))
                if found is None:
                    continue
                shown_target = f"{source}: {element.tag} {target}"
                if element.tag == "include":
                    todo.append((found, shown_target))
                else:  # a sub-model: its paths are relative to its own folder
                    models.append((found, shown_target))
        dirs = {"meshdir": "", "texturedir": "", "assetdir": ""}
        for _, root in files:
            for compiler in root.iter("compiler"):
                for name in dirs:
                    if compiler.get(name) is not None:
                        dirs[name] = compiler.get(name)
        for file, root in files:
            for element in root.iter():
                tag = element.tag
                if tag in ("include", "model"):
                    continue
                for attribute in _FILE_ATTRIBUTES:
                    sub = dirs.get(_ASSET_DIRS.get(tag, ""), "") or dirs["assetdir"]
                    bases = (model_dir / sub, model_dir, file.parent / sub)
                    found = _first_file(element.get(attribute), bases)
                    if found is not None:
                        assets[Path(os.path.normpath(found))] = None
    return MjcfFiles(root=main_root, xml=tuple(xml), assets=tuple(assets))


def _first_file(target: str | None, bases: tuple[Path, ...]) -> Path | None:
    """The first of ``base / target`` that is a file, or None."""
    if not target:
        return None
    for base in dict.fromkeys(bases):
        candidate = base / target
        if candidate.is_file():
            return candidate
    return None


# -- the format ------------------------------------------------------------------------


class MJCFFormat(DescriptionFormat):
    """A MuJoCo MJCF file (``mjcf = "arm.xml"``), compiled by MuJoCo itself."""

    key = "mjcf"
    title = "MJCF"
    suffixes = (".mjcf",)
    root_tag = "mujoco"
    requirements = ("mujoco>=3.1",)
    own_armature = True
    output_dependencies = ("mujoco",)
    option_keys = ("couplings",)
    option_rows = (
        (
            "`couplings`",
            " or ".join(f'`"{c}"`' for c in COUPLINGS),
            f'`"{COUPLINGS[0]}"`',
            "MJCF only (refused for URDF and DH): what becomes of tendons and equality "
            'constraints. `"ignore"` leaves them out with one warning per kind; `"mimic"` '
            "models every active joint or tendon equality that is a linear coupling of "
            "exactly two joints as a mimic joint, and refuses any other equality in one line "
            "([How descriptions are read](#how-descriptions-are-read))",
        ),
    )

    def read_options(self, table: Mapping[str, Any], where: Where) -> Any:
        """``couplings`` when given; None (the default) keeps a robot without the key
        described as before."""
        if "couplings" not in table:
            return None
        return MjcfOptions(read_couplings_key(table, where))

    def load(self, description: Description, *, name: str = "robot") -> RobotModel:
        return load_mjcf(
            description.file,  # type: ignore[arg-type]
            source=description.shown,
            couplings=_options(description).couplings,
        )

    def canonical(self, description: Description) -> dict[str, Any]:
        """The path, and ``couplings`` when it is not the default (so the canonical spec of
        a robot without the key is what it was)."""
        out: dict[str, Any] = {self.key: description.path}
        if _options(description).couplings != COUPLINGS[0]:
            out["couplings"] = _options(description).couplings
        return out

    def input_files(self, description: Description) -> tuple[Path, ...]:
        assert description.file is not None
        files = walk_mjcf(description.file, description.shown)
        return (*files.xml, *files.assets)

    def reference(self, description: Description) -> Reference:
        """MuJoCo's compiled model of the same description."""
        return Reference("mujoco", "MuJoCo", model=self.mujoco_model(description))

    def mujoco_model(self, description: Description) -> Any:
        mujoco = import_mujoco(description.shown)
        return mujoco.MjModel.from_xml_path(str(description.file))


@dataclass(frozen=True)
class MjcfOptions:
    """An MJCF description's options from the spec: ``couplings`` ("ignore" or "mimic")."""

    couplings: str = COUPLINGS[0]


def _options(description: Description) -> MjcfOptions:
    options = description.options
    return options if isinstance(options, MjcfOptions) else MjcfOptions()


def read_couplings_key(table: Mapping[str, Any], where: Where) -> str:
    """The spec key ``couplings``: one of :data:`COUPLINGS`."""
    value = read_string(table, "couplings", where)
    if value not in COUPLINGS:
        close = difflib.get_close_matches(value.lower(), COUPLINGS, n=1)
        hint = f"did you mean {close[0]!r}? " if close else ""
        choices = ", ".join(repr(c) for c in COUPLINGS)
        raise SpecError(
            f"{where.option('couplings')} is {value!r}; {hint}valid values are: {choices}"
        )
    return value


MJCF = MJCFFormat()
