"""A robot's spec: the :class:`RobotSpec` options table, and reading a robot table into it.

A robot is declared either in a spec file (TOML, one robot per file) or inline in
``[[tool.hatch.build.hooks.kinmodels.robots]]``; both use the same keys. Every key is a
field of :class:`RobotSpec` with its rules and its README row (``fields.option``); the
fields are read in order, each problem a :class:`SpecError` whose message is one line
naming the file and the key. The description keys (``urdf``, ``mjcf``, ``dh``) and what
their values may be come from the format registry (``describe``), the model kinds from
theirs (``derive.kinds``), the backends from theirs (``emit.backends``); this module reads
no description itself.
"""

from __future__ import annotations

import difflib
import keyword
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..derive.kinds import closure, kind_names
from ..derive.request import DEFAULT_GRAVITY
from ..describe import (
    FORMATS,
    OPTION_KEYS,
    VARIANTS,
    Description,
    DescriptionFormat,
    format_for_path,
    get_format,
)
from ..describe.packages import Packages, merge_packages
from ..emit.backends import DEFAULT_BACKEND, backend_names
from ..errors import SpecError
from ..model import Frame
from ..model.transforms import Vector3
from ..options import (
    Where,
    check_keys,
    describe_type,
    read_frame,
    read_numbers,
    read_string,
    read_table,
    read_toml,
    read_vector3,
)
from .fields import canonical_of, keys_of, one_of, option, read_options
from .paths import display_path, read_packages, source_path

__all__ = [
    "MODEL_KINDS",
    "ROBOT_KEYS",
    "RobotContext",
    "RobotSpec",
    "load_spec_file",
    "parse_robot",
]

ALL_FORMATS = (*FORMATS.values(), *VARIANTS)
"""Every format of the registry, variants last (their option rows follow the others')."""
MODEL_KINDS: tuple[str, ...] = kind_names()
"""The kinds ``models`` may list: the model-kind registry's (``derive.kinds``)."""
GRAVITY_KEYS: tuple[str, ...] = ("vector",)
DYNAMICS_KEYS: tuple[str, ...] = ("armature",)
IK_KEYS: tuple[str, ...] = ("free",)
RESERVED_NAMES: frozenset[str] = frozenset({"__init__", "__main__", "_kinmodels"})


@dataclass(frozen=True)
class RobotContext:
    """Where a robot table is read: ``root`` the project root, ``base_dir`` the folder
    relative paths start from (the spec file's; the root for inline robots), ``origin``
    the file messages name, ``default_name`` the name when none is given, ``packages``
    (the hook table's) and ``package_overrides`` (the command line's) ROS packages,
    ``inside_root`` whether files must lie inside the root, ``default_backend`` the hook
    table's ``backend``."""

    root: Path
    base_dir: Path
    origin: str
    default_name: str | None = None
    packages: Packages = ()
    package_overrides: Packages = ()
    inside_root: bool = True
    default_backend: str = DEFAULT_BACKEND


# -- the readers of the options (one per field, in field order) ---------------------------


def _name(value: object, where: Where) -> str:
    what = where.option("name")
    if not isinstance(value, str):
        raise SpecError(f"{what} must be a string, not {describe_type(value)}")
    if not value.isidentifier():
        raise SpecError(
            f"{what} is {value!r}, which is not a Python identifier; the name becomes the "
            "module name: use letters, digits and underscores, not starting with a digit"
        )
    if keyword.iskeyword(value) or keyword.issoftkeyword(value):
        raise SpecError(f"{what} is {value!r}, a Python keyword; choose another module name")
    if value in RESERVED_NAMES:
        raise SpecError(
            f"{what} is {value!r}, which the output folder uses for itself; choose another name"
        )
    return value


def _read_name(table: Mapping[str, Any], where: Where, c: RobotContext, _: dict) -> str:
    if "name" in table:
        return _name(table["name"], where)
    if c.default_name is not None:
        return _name(c.default_name, where)
    raise SpecError(f"{where.option('name')} is required: the robot's module name")


def _read_description(table: Mapping[str, Any], where: Where, c: RobotContext, _: dict) -> str:
    if "description" not in table:
        return ""
    return read_string(table, "description", where, empty=True)


def _read_source(
    table: Mapping[str, Any], where: Where, c: RobotContext, values: dict
) -> Description:
    own: Packages = ()
    if "packages" in table:
        own = read_packages(table, where, c.base_dir, c.root, c.origin, inside_root=c.inside_root)
    return _description(
        table,
        where,
        c.base_dir,
        c.root,
        c.origin,
        values["name"],
        packages=merge_packages(c.packages, own, c.package_overrides),
        inside_root=c.inside_root,
    )


def _description(
    table: Mapping[str, Any],
    where: Where,
    base_dir: Path,
    root: Path,
    origin: str,
    name: str,
    *,
    packages: Packages = (),
    inside_root: bool = True,
) -> Description:
    """The robot's description: exactly one format key, a path or (where allowed) a table."""
    given = [k for k in FORMATS if k in table]
    if not given:
        first, *others = FORMATS.values()
        alternatives = " or ".join(
            f"a `{where.key(f.key)}` table" if f.accepts_table else f"`{where.key(f.key)}`"
            for f in others
        )
        raise SpecError(
            f"{where.option(first.key)} (or {alternatives}) is required: exactly one "
            "description source"
        )
    if len(given) > 1:
        keys = " and ".join(f"`{where.key(k)}`" for k in given)
        choices = ", ".join(list(FORMATS)[:-1]) + f" or {list(FORMATS)[-1]}"
        raise SpecError(f"{where.file}: robot {name!r} gives {keys}; give exactly one of {choices}")
    fmt = get_format(given[0])
    value = table[fmt.key]
    if isinstance(value, Mapping) and fmt.accepts_table:
        _refuse_options(table, where, fmt, "a table")
        return fmt.from_table(value, where.sub(fmt.key), root)
    if not isinstance(value, str) and fmt.accepts_table:
        raise SpecError(
            f"{where.option(fmt.key)} must be a table or the path of a TOML file holding "
            f"one, not {describe_type(value)}"
        )
    path = read_string(table, fmt.key, where)
    rel, shown = source_path(
        path, where.option(fmt.key), base_dir, root, origin, inside_root=inside_root
    )
    fmt = format_for_path(fmt.key, rel)
    _refuse_options(table, where, fmt, repr(path))
    if not fmt.uses_packages and "packages" in table:
        raise SpecError(
            f"{where.option('packages')} applies only to descriptions that find ROS packages "
            f"(xacro: a `urdf` path ending in .xacro); `{where.key(fmt.key)}` here is {path!r}"
        )
    return fmt.from_file(rel, root, table=table, where=where, packages=packages, shown=shown)


def _refuse_options(
    table: Mapping[str, Any], where: Where, fmt: DescriptionFormat, value: str
) -> None:
    """SpecError for an option key of another format (``couplings`` on a URDF robot);
    ``value`` is how the message shows the description key's value."""
    for key in OPTION_KEYS:
        if key in table and key not in fmt.option_keys:
            raise SpecError(
                f"{where.option(key)} applies only to {_readers(key)}; `{where.key(fmt.key)}` "
                f"here is {value}"
            )


def _readers(key: str) -> str:
    """Which descriptions read option ``key``, for messages."""
    from ..describe import VARIANTS

    names = [
        f"{f.title} descriptions (a `{f.key}` path ending in {' or '.join(f.suffixes)})"
        for f in VARIANTS
        if key in f.option_keys
    ]
    names += [f"{f.title} descriptions" for f in FORMATS.values() if key in f.option_keys]
    return " and ".join(names)


def _read_link(key: str):
    def read(table: Mapping[str, Any], where: Where, c: RobotContext, _: dict) -> str | None:
        return read_string(table, key, where) if key in table else None

    return read


def _read_frames(
    table: Mapping[str, Any], where: Where, c: RobotContext, _: dict
) -> tuple[str, ...] | str:
    return _frames(table, where)


def _read_tip(table: Mapping[str, Any], where: Where, c: RobotContext, values: dict) -> str | None:
    """``tip``; without one, the first frame, or the format's default (DH: ``tool``)."""
    tip = read_string(table, "tip", where) if "tip" in table else None
    frames = values["frames"]
    if tip is None and frames == "all":
        raise SpecError(
            f'{where.option("tip")} is required with frames = "all": the link (body) whose '
            "pose fk() gives and where a payload sits"
        )
    if tip is None and frames:
        tip = frames[0]
    source = values["source"]
    if tip is None and get_format(source.format).default_tip is None:
        raise SpecError(
            f"{where.option('tip')} is required for a {source.format} robot: the link (body) "
            "the chain ends at"
        )
    return tip


def _read_models(
    table: Mapping[str, Any], where: Where, c: RobotContext, _: dict
) -> tuple[str, ...] | None:
    """``models``: kinds of the registry, none twice (None: the default)."""
    if "models" not in table:
        return None
    raw_models = table["models"]
    what = where.option("models")
    if not isinstance(raw_models, list) or not all(isinstance(m, str) for m in raw_models):
        raise SpecError(f'{what} must be an array of strings like ["kinematics", "dynamics"]')
    if not raw_models:
        raise SpecError(f"{what} is empty; valid kinds are: {', '.join(MODEL_KINDS)}")
    for m in raw_models:
        if m not in MODEL_KINDS:
            close = difflib.get_close_matches(m, MODEL_KINDS, n=1)
            hint = f"did you mean {close[0]!r}? " if close else ""
            raise SpecError(
                f"{what} has unknown model kind {m!r}; {hint}valid kinds are: "
                f"{', '.join(MODEL_KINDS)}"
            )
    if len(set(raw_models)) != len(raw_models):
        raise SpecError(f"{what} lists a model kind twice")
    return tuple(k for k in MODEL_KINDS if k in raw_models)


def _read_tcp(table: Mapping[str, Any], where: Where, c: RobotContext, _: dict) -> Frame | None:
    return read_frame(table, "tcp", where) if "tcp" in table else None


def _read_gravity(table: Mapping[str, Any], where: Where, c: RobotContext, _: dict) -> Vector3:
    if "gravity" not in table:
        return DEFAULT_GRAVITY
    sub = read_table(table, "gravity", where)
    inner = where.sub("gravity")
    check_keys(sub, GRAVITY_KEYS, inner)
    return read_vector3(sub, "vector", inner) if "vector" in sub else DEFAULT_GRAVITY


def _read_armature(
    table: Mapping[str, Any], where: Where, c: RobotContext, values: dict
) -> tuple[float, ...] | None:
    return _armature(table, where, values["source"], values["models"])


def _read_ik_free(
    table: Mapping[str, Any], where: Where, c: RobotContext, values: dict
) -> tuple[str, ...]:
    return _ik_free(table, where, values["models"])


FLOATING_REFUSED: tuple[str, ...] = ("ik",)
"""Model kinds not built for a floating base yet."""


def _floating(
    table: Mapping[str, Any], where: Where, source: Description, models: tuple[str, ...] | None
) -> bool:
    """``floating``: a boolean; not for a description that cannot float (a DH table), nor
    with the model kinds a floating base does not have yet."""
    if "floating" not in table:
        return False
    value = table["floating"]
    what = where.option("floating")
    if not isinstance(value, bool):
        raise SpecError(f"{what} must be true or false, not {describe_type(value)}")
    if not value:
        return False
    if not get_format(source.format).can_float:
        raise SpecError(
            f"{what} is true, but a {source.format} description is a fixed chain from its "
            "base; describe a floating robot in URDF or MJCF"
        )
    refused = [k for k in FLOATING_REFUSED if models is not None and k in models]
    if refused:
        raise SpecError(
            f"{what} is true, but `{where.key('models')}` asks for {refused[0]!r}, which "
            "floating-base modules do not have yet; remove it"
        )
    return True


def _read_floating(table: Mapping[str, Any], where: Where, c: RobotContext, values: dict) -> bool:
    return _floating(table, where, values["source"], values["models"])


def _read_backend(table: Mapping[str, Any], where: Where, c: RobotContext, _: dict) -> str:
    return _backend(table, where) if "backend" in table else c.default_backend


def _frames(table: Mapping[str, Any], where: Where) -> tuple[str, ...] | str:
    """``frames``: ``"all"``, or link names (each once)."""
    if "frames" not in table:
        return ()
    value = table["frames"]
    what = where.option("frames")
    if value == "all":
        return "all"
    if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
        raise SpecError(
            f'{what} must be "all" or an array of link names like ["left_hand", "right_hand"]'
        )
    if not value:
        raise SpecError(f'{what} is empty; give link names, or "all"')
    seen: set[str] = set()
    for name in value:
        if name in seen:
            raise SpecError(f"{what} lists frame {name!r} twice")
        seen.add(name)
    return tuple(value)


def _backend(table: Mapping[str, Any], where: Where) -> str:
    """``backend``: a name of the backend registry (``emit.backends``)."""
    value = read_string(table, "backend", where)
    names = backend_names()
    if value not in names:
        close = difflib.get_close_matches(value.lower(), names, n=1)
        hint = f"did you mean {close[0]!r}? " if close else ""
        raise SpecError(
            f"{where.option('backend')} is {value!r}; {hint}valid backends are: "
            f"{', '.join(repr(b) for b in names)}"
        )
    return value


def _armature(
    table: Mapping[str, Any], where: Where, source: Description, models: tuple[str, ...] | None
) -> tuple[float, ...] | None:
    """``[dynamics] armature``: rotor inertias >= 0, one per joint variable (checked
    against the chain when the description is read)."""
    if "dynamics" not in table:
        return None
    sub = read_table(table, "dynamics", where)
    inner = where.sub("dynamics")
    check_keys(sub, DYNAMICS_KEYS, inner)
    if "armature" not in sub:
        return None
    if get_format(source.format).own_armature:
        raise SpecError(
            f"{inner.option('armature')} is given, but a {source.format} description holds its "
            "own armature (MuJoCo's joint armature); remove the key"
        )
    if models is None or "dynamics" not in closure(models):
        raise SpecError(
            f"{inner.option('armature')} is given, but `{where.key('models')}` does not ask "
            'for "dynamics"; add it, e.g. models = ["kinematics", "dynamics"]'
        )
    values = read_numbers(sub, "armature", inner)
    for i, value in enumerate(values):
        if value < 0:
            raise SpecError(f"{inner.option('armature')} item {i} is negative ({value!r})")
    return values


def _ik_free(
    table: Mapping[str, Any], where: Where, models: tuple[str, ...] | None
) -> tuple[str, ...]:
    """``[ik] free``: joint names held as parameters of ``ik`` (checked against the chain
    when the description is read)."""
    if "ik" not in table:
        return ()
    sub = read_table(table, "ik", where)
    inner = where.sub("ik")
    check_keys(sub, IK_KEYS, inner)
    if "free" not in sub:
        return ()
    value = sub["free"]
    if not isinstance(value, list) or not value or not all(isinstance(v, str) and v for v in value):
        raise SpecError(f'{inner.option("free")} must be an array of joint names like ["joint7"]')
    if len(set(value)) != len(value):
        raise SpecError(f"{inner.option('free')} lists a joint twice")
    if models is None or "ik" not in models:
        raise SpecError(
            f"{inner.option('free')} is given, but `{where.key('models')}` does not ask for "
            '"ik"; add it, e.g. models = ["kinematics", "ik"]'
        )
    return tuple(value)


# -- the options table ---------------------------------------------------------------------


def _source_row() -> tuple[str, str, str, str]:
    """The README row of the description keys, from the format registry."""
    formats = list(FORMATS.values())
    kinds = [
        "table (or path to a TOML file holding the table)" if f.accepts_table else "path"
        for f in formats
    ]
    expanded = "; ".join(
        f"a `{v.key}` path ending in `{'`/`'.join(v.suffixes)}` is expanded by {v.title} first"
        for v in VARIANTS
    )
    keys = " / ".join(f"`{f.key}`" for f in formats)
    return (keys, " / ".join(kinds), "-", f"exactly one; {expanded}")


def _code_list(names: tuple[str, ...]) -> str:
    return ", ".join(f'`"{n}"`' for n in names[:-1]) + f', `"{names[-1]}"`'


@dataclass(frozen=True, kw_only=True)
class RobotSpec:
    """One robot to generate, validated; each option field is read by its reader, in field
    order, and documented by its README rows (``fields.option``).

    ``origin`` is where it was declared, as shown in messages (a spec file relative
    to the project root, or ``pyproject.toml``), ``key`` the key prefix inside it
    (``""`` in a spec file, ``robots[2].`` inline). ``source`` is the description (its
    format, the file relative to the project root, or the inline table). ``base`` and
    ``tip`` are None where the format's default applies; ``models`` is None for the
    default (kinematics, plus gravity when the description has masses); "dynamics"
    brings gravity with it, "coriolis" and "derivatives" dynamics. ``armature`` is ``[dynamics]
    armature``: one rotor inertia per joint variable (None: none given).
    ``frames`` are the links whose poses and Jacobians the module reports too: names,
    or ``"all"`` (every link below the base); without a ``tip`` the first frame is the
    tip; ``backend`` is a name of the backend
    registry (``emit.backends``: what runs the module's functions).
    """

    name: str = field(
        metadata=option(
            keys=("name",),
            read=_read_name,
            canonical=lambda v: {"name": v},
            rows=(
                (
                    "`name`",
                    "string",
                    "the file's stem (required inline)",
                    "a Python identifier, not a keyword, not `__init__`/`__main__`/`_kinmodels`, "
                    "unique: the module name and the suffix of `kinmodel_<name>`",
                ),
            ),
        ),
    )
    origin: str
    key: str = ""
    description: str = field(
        default="",
        metadata=option(
            keys=("description",),
            read=_read_description,
            canonical=lambda v: {"description": v},
            rows=(("`description`", "string", '`""`', "`DESCRIPTION` and the docstrings"),),
        ),
    )
    source: Description = field(
        metadata=option(
            keys=(*FORMATS, *OPTION_KEYS, "packages"),
            read=_read_source,
            rows=(_source_row(), *(row for f in ALL_FORMATS for row in f.option_rows)),
        ),
    )
    base: str | None = field(
        default=None,
        metadata=option(
            keys=("base",),
            read=_read_link("base"),
            canonical=lambda v: {} if v is None else {"base": v},
            rows=(
                (
                    "`base`",
                    "string",
                    "the root link (URDF), `world` (MJCF), `base` (DH)",
                    "must be above `tip`",
                ),
            ),
        ),
    )
    frames: tuple[str, ...] | str = field(
        default=(),
        metadata=option(
            keys=("frames",),
            read=_read_frames,
            canonical=lambda v: {} if not v else {"frames": v if isinstance(v, str) else list(v)},
            rows=(
                (
                    "`frames`",
                    'array of link names, or `"all"`',
                    "`[]`",
                    "more frames in the model besides the tip, anywhere in the tree below `base` "
                    "(the other hand, fingers, a camera link): `fk_frames`, `jacobian_frames`; "
                    '`"all"` is every link below `base`',
                ),
            ),
        ),
    )
    tip: str | None = field(
        default=None,
        metadata=option(
            keys=("tip",),
            read=_read_tip,
            canonical=lambda v: {} if v is None else {"tip": v},
            rows=(("`tip`", "string", "`tool` for DH", "required for URDF and MJCF"),),
        ),
    )
    models: tuple[str, ...] | None = field(
        default=None,
        metadata=option(
            keys=("models",),
            read=_read_models,
            canonical=lambda v: {"models": None if v is None else list(v)},
            rows=(
                (
                    "`models`",
                    f"array of {_code_list(MODEL_KINDS)}",
                    "kinematics, and gravity when any link has mass",
                    'not empty, no duplicates; `"dynamics"` brings gravity with it, '
                    '`"coriolis"` (the Coriolis matrix, n^2 entries: its own kind since it '
                    "cost more than the rest of the dynamics together) and "
                    '`"derivatives"` bring dynamics, `"ik"` kinematics (see [Inverse '
                    'kinematics](#inverse-kinematics)); `"centroidal"` (centre of mass, '
                    "centroidal momentum) needs links with mass",
                ),
            ),
        ),
    )
    tcp: Frame | None = field(
        default=None,
        metadata=option(
            keys=("tcp",),
            read=_read_tcp,
            canonical=lambda v: {} if v is None else {"tcp": v.canonical()},
            rows=(
                (
                    "`[tcp]` `xyz`, `rpy`",
                    "3 finite numbers each",
                    "zeros",
                    "a fixed tool frame on the tip: `fk`, `jacobian` and the payload frame are "
                    "then the tool's",
                ),
            ),
        ),
    )
    gravity: Vector3 = field(
        default=DEFAULT_GRAVITY,
        metadata=option(
            keys=("gravity",),
            read=_read_gravity,
            canonical=lambda v: {"gravity": list(v)},
            rows=(
                (
                    "`[gravity]` `vector`",
                    "3 finite numbers",
                    "`[0, 0, -9.81]`",
                    "m/s^2, in the base frame",
                ),
            ),
        ),
    )
    armature: tuple[float, ...] | None = field(
        default=None,
        metadata=option(
            keys=("dynamics",),
            read=_read_armature,
            canonical=lambda v: {} if v is None else {"dynamics": {"armature": list(v)}},
            rows=(
                (
                    "`[dynamics]` `armature`",
                    "numbers >= 0, one per joint variable",
                    "zeros",
                    'rotor inertias added to the mass matrix\'s diagonal; needs `"dynamics"` '
                    "in `models`; MJCF descriptions hold their own (MuJoCo's joint "
                    "`armature`), so the key is refused there",
                ),
            ),
        ),
    )
    ik_free: tuple[str, ...] = field(
        default=(),
        metadata=option(
            keys=("ik",),
            read=_read_ik_free,
            canonical=lambda v: {} if not v else {"ik": {"free": list(v)}},
            rows=(
                (
                    "`[ik]` `free`",
                    "array of joint names",
                    "`[]`",
                    'joints held as parameters of `ik(T, free=...)` (a 7-joint arm); needs `"ik"` '
                    "in `models`; the first or the last joints of the chain, and one between "
                    "solved joints",
                ),
            ),
        ),
    )
    floating: bool = field(
        default=False,
        metadata=option(
            keys=("floating",),
            read=_read_floating,
            # the default leaves the canonical spec as it was before floating bases existed
            canonical=lambda v: {"floating": True} if v else {},
            rows=(
                (
                    "`floating`",
                    "boolean",
                    "`false`",
                    "the base moves freely in the world (Pinocchio's free-flyer; [Floating "
                    "bases](#floating-bases)): `q` starts with its position and quaternion, "
                    "velocities with its twist ("
                    '`"derivatives"` then derive by q in the tangent space, NV columns); URDF '
                    'or MJCF only; not with `"ik"`',
                ),
            ),
        ),
    )
    backend: str = field(
        default=DEFAULT_BACKEND,
        metadata=option(
            keys=("backend",),
            read=_read_backend,
            # the default leaves the canonical spec as it was before backends existed
            canonical=lambda v: {} if v == DEFAULT_BACKEND else {"backend": v},
            rows=(
                (
                    "`backend`",
                    one_of(backend_names()),
                    "the hook table's `backend`",
                    "what runs the module's functions: plain Python over numpy, or a compiled C "
                    "extension beside the module, same API ([The C backend](#the-c-backend))",
                ),
            ),
        ),
    )
    inside_root: bool = field(default=True)
    """Whether every file must lie inside the project root: true for the build hook (the
    sdist ships them), false on the command line, which reads files anywhere."""

    @property
    def format(self) -> DescriptionFormat:
        """The description's format (the registry's entry for ``source.format``)."""
        return get_format(self.source.format)

    @property
    def root(self) -> Path:
        """The absolute project root, used only to open files."""
        return self.source.root

    @property
    def label(self) -> str:
        """What progress lines show as the robot's source: the file (as messages name it),
        or ``dh in <spec>``."""
        if self.source.path is None:
            return f"{self.source.format} in {self.origin}"
        return self.source.shown

    def canonical(self, described: dict[str, Any] | None = None) -> dict[str, Any]:
        """A JSON-able dict of everything that decides the module (no absolute paths): every
        option's canonical entries, and the description's own (``described`` when already
        read, a ``Reading``'s; else the format's)."""
        out = canonical_of(self)
        out.update(self.format.canonical(self.source) if described is None else described)
        return out


ROBOT_KEYS: tuple[str, ...] = keys_of(RobotSpec)
"""Every key a robot table may hold, from the options table."""


def parse_robot(
    table: Mapping[str, Any],
    *,
    root: Path,
    base_dir: Path,
    origin: str,
    key: str = "",
    hook: bool = False,
    default_name: str | None = None,
    packages: Packages = (),
    package_overrides: Packages = (),
    inside_root: bool = True,
    default_backend: str = DEFAULT_BACKEND,
) -> RobotSpec:
    """Validate one robot table (from a spec file or inline) into a RobotSpec: unknown keys
    refused with a suggestion, then every option read in field order.

    ``key`` is the key prefix (``robots[2].``), ``hook`` selects the message style of the
    hook table; the rest is the :class:`RobotContext`. ROS packages come from
    ``package_overrides`` (the command line's ``--package``), then the robot's own
    ``packages`` table, then ``packages`` (the hook table's).
    """
    where = Where(origin, key, hook)
    if not isinstance(table, Mapping):
        raise SpecError(f"{origin}: a robot must be a table, not {describe_type(table)}")
    check_keys(table, ROBOT_KEYS, where)
    context = RobotContext(
        root=root,
        base_dir=base_dir,
        origin=origin,
        default_name=default_name,
        packages=packages,
        package_overrides=package_overrides,
        inside_root=inside_root,
        default_backend=default_backend,
    )
    values = read_options(RobotSpec, table, where, context)
    return RobotSpec(origin=origin, key=key, inside_root=inside_root, **values)


def load_spec_file(
    path: str | os.PathLike[str],
    *,
    root: str | os.PathLike[str] | None = None,
    packages: Packages = (),
    package_overrides: Packages = (),
    inside_root: bool = True,
    default_backend: str = DEFAULT_BACKEND,
) -> RobotSpec:
    """Read and validate one spec file.

    ``root`` is the project root (default: the spec file's folder); the spec is named
    relative to it in messages and its description must lie inside it (unless
    ``inside_root`` is false: the command line). A missing ``name`` defaults to the
    file's stem. ``packages`` (the hook table's) and ``package_overrides`` (the command
    line's) are merged with the spec's own ``[packages]`` as :func:`parse_robot` says. A missing
    ``backend`` defaults to ``default_backend``.
    """
    spec_path = Path(os.path.abspath(path))
    root_path = Path(os.path.abspath(root)) if root is not None else spec_path.parent
    shown = display_path(spec_path, root_path)
    if not inside_root and shown == spec_path.name and spec_path.parent != root_path:
        shown = str(spec_path)  # a spec outside the root (command line) by its own path
    table = read_toml(spec_path, shown)
    return parse_robot(
        table,
        root=root_path,
        base_dir=spec_path.parent,
        origin=shown,
        default_name=spec_path.stem,
        packages=packages,
        package_overrides=package_overrides,
        inside_root=inside_root,
        default_backend=default_backend,
    )
