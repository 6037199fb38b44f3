"""Robot specs and the build hook table, validated once into frozen dataclasses.

A robot is declared either in a spec file (TOML, one robot per file) or inline in
``[[tool.hatch.build.hooks.kinmodels.robots]]``; both use the same keys. Everything is
checked here, before any description is read: unknown keys (with a suggestion), wrong
types (naming the full key path), missing or contradictory sources, robot names, model
kinds, tcp and gravity vectors, DH tables. Every problem is a :class:`SpecError` whose
message is one line naming the file and the key.

Paths in a spec are relative to the spec file (inline robots: to the project root) and
must stay inside the project root (anything outside could not ship in the sdist).
Paths kept in the dataclasses are POSIX paths relative to the project root, so nothing
derived from a spec (modules, manifests, cache keys) depends on where the project lives.

The description keys (``urdf``, ``mjcf``, ``dh``) and what their values may be come
from the format registry (``describe``); this module reads no description itself.
"""

from __future__ import annotations

import difflib
import glob
import keyword
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path, PurePosixPath
from typing import Any

from .describe import (
    FORMATS,
    OPTION_KEYS,
    Description,
    DescriptionFormat,
    format_for_path,
    get_format,
)
from .describe.packages import PACKAGE_NAME, Packages, merge_packages
from .errors import SpecError
from .model import Frame
from .options import (
    PLUGIN_NAME,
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
from .paths import relative_name

__all__ = [
    "DEFAULT_GRAVITY",
    "DEFAULT_SPECS",
    "MODEL_KINDS",
    "PLUGIN_NAME",
    "HookConfig",
    "RobotSpec",
    "collect_robots",
    "display_path",
    "load_hook_config",
    "load_spec_file",
    "parse_robot",
    "read_toml",
    "strip_hatchling_keys",
]

DEFAULT_SPECS: tuple[str, ...] = ("robot_specs/*.toml",)
DEFAULT_GRAVITY: tuple[float, float, float] = (0.0, 0.0, -9.81)
MODEL_KINDS: tuple[str, ...] = ("kinematics", "gravity", "dynamics")
HATCHLING_KEYS: frozenset[str] = frozenset(
    {
        "enable-by-default",
        "dependencies",
        "require-runtime-dependencies",
        "require-runtime-features",
    }
)
"""Keys of every hatchling build hook table; hatchling reads them, we leave them alone."""

ROBOT_KEYS: tuple[str, ...] = (
    "name",
    "description",
    *FORMATS,
    *OPTION_KEYS,
    "packages",
    "base",
    "tip",
    "frames",
    "models",
    "tcp",
    "gravity",
    "dynamics",
    "backend",
)
HOOK_KEYS: tuple[str, ...] = ("specs", "output", "robots", "verify", "packages", "backend")
BACKENDS: tuple[str, ...] = ("python", "c")
"""What runs a robot's functions: plain Python over numpy, or a compiled C extension."""
GRAVITY_KEYS: tuple[str, ...] = ("vector",)
DYNAMICS_KEYS: tuple[str, ...] = ("armature",)
RESERVED_NAMES: frozenset[str] = frozenset({"__init__", "__main__", "_kinmodels"})
VERIFY_REQUIREMENTS: tuple[str, ...] = ("mujoco>=3.1",)
"""What ``verify = true`` needs in the build environment (MuJoCo is the reference)."""
C_REQUIREMENTS: tuple[str, ...] = ("numpy>=2",)
"""What a ``backend = "c"`` robot needs in the build environment: the headers of NumPy >= 2
(an extension compiled against NumPy 1's does not import on NumPy 2; see build/compile.py)."""

Vector3 = tuple[float, float, float]


# -- dataclasses ------------------------------------------------------------------


@dataclass(frozen=True)
class RobotSpec:
    """One robot to generate, validated.

    ``origin`` is where it was declared, as shown in messages (a spec file relative
    to the project root, or ``pyproject.toml``), ``key`` the key prefix inside it
    (``""`` in a spec file, ``robots[2].`` inline). ``source`` is the description (its
    format, the file relative to the project root, or the inline table). ``base`` and
    ``tip`` are None where the format's default applies; ``models`` is None for the
    default (kinematics, plus gravity when the description has masses); "dynamics"
    brings gravity with it. ``armature`` is ``[dynamics] armature``: one rotor inertia
    per joint variable (None: none given). ``frames`` are the links whose poses and
    Jacobians the module reports too: names, or ``"all"`` (every link below the base);
    without a ``tip`` the first frame is the tip; ``backend`` is
    "python" or "c" (the module's functions run a compiled extension).
    """

    name: str
    origin: str
    source: Description
    key: str = ""
    description: str = ""
    base: str | None = None
    tip: str | None = None
    models: tuple[str, ...] | None = None
    tcp: Frame | None = None
    gravity: Vector3 = DEFAULT_GRAVITY
    armature: tuple[float, ...] | None = None
    frames: tuple[str, ...] | str = ()
    inside_root: bool = True
    """Whether every file must lie inside the project root: true for the build hook (the
    sdist ships them), false on the command line, which reads files anywhere."""
    backend: str = "python"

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

    def canonical(self) -> dict[str, Any]:
        """A JSON-able dict of everything that decides the module (no absolute paths)."""
        out: dict[str, Any] = {
            "name": self.name,
            "description": self.description,
            "gravity": list(self.gravity),
            "models": None if self.models is None else list(self.models),
        }
        out.update(self.format.canonical(self.source))
        if self.base is not None:
            out["base"] = self.base
        if self.tip is not None:
            out["tip"] = self.tip
        if self.tcp is not None:
            out["tcp"] = self.tcp.canonical()
        if self.armature is not None:
            out["dynamics"] = {"armature": list(self.armature)}
        if self.frames:
            out["frames"] = self.frames if isinstance(self.frames, str) else list(self.frames)
        if self.backend != "python":  # the default leaves the canonical spec as it was
            out["backend"] = self.backend
        return out


@dataclass(frozen=True)
class HookConfig:
    """The validated ``[tool.hatch.build.hooks.kinmodels]`` table.

    ``specs`` are the globs as given; ``spec_files`` the files they matched
    (relative to the project root, sorted); ``robots`` every robot, from the spec
    files in file order, then the inline ones; ``output`` the folder in the wheel
    (POSIX, relative, normalised).
    """

    output: str
    specs: tuple[str, ...] = DEFAULT_SPECS
    spec_files: tuple[str, ...] = ()
    robots: tuple[RobotSpec, ...] = ()
    verify: bool = False
    packages: Packages = ()
    """The table's ROS ``packages`` (name -> folder relative to the project root)."""
    backend: str = "python"

    @property
    def requirements(self) -> tuple[str, ...]:
        """What a wheel build needs besides this plugin: each robot format's requirements,
        MuJoCo for ``verify``, NumPy >= 2 for a ``backend = "c"`` robot; sorted, each once."""
        needed = {req for robot in self.robots for req in robot.format.requirements}
        if self.verify:
            needed.update(VERIFY_REQUIREMENTS)
        if any(robot.backend == "c" for robot in self.robots):
            needed.update(C_REQUIREMENTS)
        return tuple(sorted(needed))


# -- robots -----------------------------------------------------------------------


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


OUTSIDE_HINT = (
    "the build hook ships every file of a model in the sdist, so copy the file (or the ROS "
    "package it belongs to, mapped with `packages`) into the project, or build with the "
    "description inside the root; `hatch-kinmodels generate` and `check` read files anywhere"
)
"""What to do about a file outside the project root, for the build hook's messages."""


def _project_path(
    value: str,
    what: str,
    base_dir: Path,
    root: Path,
    origin: str,
    *,
    inside_root: bool = True,
    kind: str = "description",
) -> tuple[str, Path]:
    """``value`` (relative to ``base_dir``, or absolute where allowed) as a POSIX path
    relative to ``root`` (``..`` only when not ``inside_root``), and the absolute path.

    Inside the root is required unless ``inside_root`` is false (the command line).
    """
    absolute = os.path.isabs(value) or PurePosixPath(value.replace("\\", "/")).is_absolute()
    if absolute and inside_root:
        raise SpecError(
            f"{what} is the absolute path {value!r}; give a path relative to {origin} inside "
            f"the project root: {OUTSIDE_HINT}"
        )
    full = Path(os.path.normpath(base_dir / value))
    named = relative_name(full, root)  # through the root as given or as resolved
    try:
        if named is None:
            raise ValueError(full)
        rel = named
        full.resolve().relative_to(root.resolve())
    except ValueError:
        if inside_root:
            raise SpecError(
                f"{what} = {value!r} points outside the project root; keep the {kind} inside "
                f"the project: {OUTSIDE_HINT}"
            ) from None
        rel = Path(os.path.relpath(full, root)).as_posix()
    return rel, full


def _source_path(
    value: str, what: str, base_dir: Path, root: Path, origin: str, *, inside_root: bool = True
) -> tuple[str, str]:
    """The description file ``value``: (path relative to ``root``, how messages name it).

    A file outside the root (command line only) is named by its absolute path.
    """
    rel, full = _project_path(value, what, base_dir, root, origin, inside_root=inside_root)
    shown = str(full) if rel.startswith("../") else ""
    if not full.is_file():
        raise SpecError(f"{what}: file {shown or rel} does not exist")
    return rel, shown


def read_packages(
    table: Mapping[str, Any],
    where: Where,
    base_dir: Path,
    root: Path,
    origin: str,
    *,
    inside_root: bool = True,
) -> Packages:
    """A ``packages`` table: ROS package name -> folder (relative to ``base_dir``), as
    folders relative to ``root``. Folders are checked when a description uses them."""
    value = read_table(table, "packages", where)
    inner = where.sub("packages")
    out: dict[str, str] = {}
    for name in value:
        if not PACKAGE_NAME.match(name):
            raise SpecError(
                f"{inner.option(name)}: {name!r} is not a ROS package name (letters, digits, "
                "`_`, `-` and `.`)"
            )
        text = read_string(value, name, inner)
        out[name], _ = _project_path(
            text,
            inner.option(name),
            base_dir,
            root,
            origin,
            inside_root=inside_root,
            kind="package folder",
        )
    return merge_packages(out)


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
    rel, shown = _source_path(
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
    from .describe import VARIANTS

    names = [
        f"{f.title} descriptions (a `{f.key}` path ending in {' or '.join(f.suffixes)})"
        for f in VARIANTS
        if key in f.option_keys
    ]
    names += [f"{f.title} descriptions" for f in FORMATS.values() if key in f.option_keys]
    return " and ".join(names)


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
    default_backend: str = "python",
) -> RobotSpec:
    """Validate one robot table (from a spec file or inline) into a RobotSpec.

    ``root`` is the project root, ``base_dir`` the folder relative paths start from
    (the spec file's folder; the root for inline robots), ``origin`` the file named
    in messages, ``key`` the key prefix (``robots[2].``), ``hook`` selects the
    message style of the hook table, ``default_name`` the name when none is given.
    ROS packages come from ``package_overrides`` (the command line's ``--package``),
    then the robot's own ``packages`` table, then ``packages`` (the hook table's).
    ``inside_root`` false lets paths leave the project root (the command line).
    ``default_backend`` is the backend when none is given (the hook table's).
    """
    where = Where(origin, key, hook)
    if not isinstance(table, Mapping):
        raise SpecError(f"{origin}: a robot must be a table, not {describe_type(table)}")
    check_keys(table, ROBOT_KEYS, where)
    if "name" in table:
        name = _name(table["name"], where)
    elif default_name is not None:
        name = _name(default_name, where)
    else:
        raise SpecError(f"{where.option('name')} is required: the robot's module name")
    description = (
        read_string(table, "description", where, empty=True) if "description" in table else ""
    )
    own: Packages = ()
    if "packages" in table:
        own = read_packages(table, where, base_dir, root, origin, inside_root=inside_root)
    source = _description(
        table,
        where,
        base_dir,
        root,
        origin,
        name,
        packages=merge_packages(packages, own, package_overrides),
        inside_root=inside_root,
    )
    base = read_string(table, "base", where) if "base" in table else None
    tip = read_string(table, "tip", where) if "tip" in table else None
    frames = _frames(table, where)
    if tip is None and frames == "all":
        raise SpecError(
            f'{where.option("tip")} is required with frames = "all": the link (body) whose '
            "pose fk() gives and where a payload sits"
        )
    if tip is None and frames:
        tip = frames[0]
    if tip is None and get_format(source.format).default_tip is None:
        raise SpecError(
            f"{where.option('tip')} is required for a {source.format} robot: the link (body) "
            "the chain ends at"
        )
    models = None
    if "models" in table:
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
        models = tuple(k for k in MODEL_KINDS if k in raw_models)
    tcp = read_frame(table, "tcp", where) if "tcp" in table else None
    gravity = DEFAULT_GRAVITY
    if "gravity" in table:
        sub = read_table(table, "gravity", where)
        inner = where.sub("gravity")
        check_keys(sub, GRAVITY_KEYS, inner)
        if "vector" in sub:
            gravity = read_vector3(sub, "vector", inner)
    armature = _armature(table, where, source, models)
    backend = _backend(table, where) if "backend" in table else default_backend
    return RobotSpec(
        name=name,
        origin=origin,
        source=source,
        key=key,
        description=description,
        base=base,
        tip=tip,
        models=models,
        tcp=tcp,
        gravity=gravity,
        armature=armature,
        frames=frames,
        inside_root=inside_root,
        backend=backend,
    )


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
    """``backend``: "python" or "c"."""
    value = read_string(table, "backend", where)
    if value not in BACKENDS:
        close = difflib.get_close_matches(value.lower(), BACKENDS, n=1)
        hint = f"did you mean {close[0]!r}? " if close else ""
        raise SpecError(
            f"{where.option('backend')} is {value!r}; {hint}valid backends are: "
            f"{', '.join(repr(b) for b in BACKENDS)}"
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
    if models is None or "dynamics" not in models:
        raise SpecError(
            f"{inner.option('armature')} is given, but `{where.key('models')}` does not ask "
            'for "dynamics"; add it, e.g. models = ["kinematics", "dynamics"]'
        )
    values = read_numbers(sub, "armature", inner)
    for i, value in enumerate(values):
        if value < 0:
            raise SpecError(f"{inner.option('armature')} item {i} is negative ({value!r})")
    return values


# -- files ------------------------------------------------------------------------


def display_path(path: Path, root: Path) -> str:
    """``path`` relative to ``root`` (POSIX) when inside it, else its file name only."""
    rel = relative_name(path, root)
    return path.name if rel is None else rel


def load_spec_file(
    path: str | os.PathLike[str],
    *,
    root: str | os.PathLike[str] | None = None,
    packages: Packages = (),
    package_overrides: Packages = (),
    inside_root: bool = True,
    default_backend: str = "python",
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


def hook_packages(config: Mapping[str, Any], root: str | os.PathLike[str]) -> Packages:
    """The ``packages`` table of the build hook table ``config`` (paths relative to the
    project root, inside it); ``()`` when there is none."""
    table = strip_hatchling_keys(config)
    if "packages" not in table:
        return ()
    root_path = Path(os.path.abspath(root))
    where = Where("pyproject.toml", "", True)
    return read_packages(table, where, root_path, root_path, "pyproject.toml")


def _globs(config: Mapping[str, Any], where: Where) -> tuple[str, ...]:
    if "specs" not in config:
        return DEFAULT_SPECS
    value = config["specs"]
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise SpecError(f"{where.option('specs')} must be an array of glob strings")
    for pattern in value:
        if os.path.isabs(pattern) or ".." in PurePosixPath(pattern.replace("\\", "/")).parts:
            raise SpecError(
                f"{where.option('specs')} has {pattern!r}; globs are relative to the project "
                "root and stay inside it"
            )
    return tuple(value)


def _output(config: Mapping[str, Any], where: Where) -> str:
    if "output" not in config:
        raise SpecError(
            f"{where.option('output')} is required: the folder in the wheel for the generated "
            'modules, e.g. output = "my_package/models"'
        )
    raw = read_string(config, "output", where)
    posix = raw.replace("\\", "/").strip("/") if not os.path.isabs(raw) else raw
    parts = PurePosixPath(posix).parts
    if os.path.isabs(raw) or not parts or ".." in parts:
        raise SpecError(
            f"{where.option('output')} is {raw!r}; give a folder relative to the wheel root, "
            'e.g. "my_package/models"'
        )
    parts = tuple(p for p in parts if p != ".")
    for part in parts:
        if not part.isidentifier() or keyword.iskeyword(part):
            raise SpecError(
                f"{where.option('output')} is {raw!r}; every folder must be an importable "
                f"package name, and {part!r} is not"
            )
    return "/".join(parts)


def strip_hatchling_keys(config: Mapping[str, Any]) -> dict[str, Any]:
    """The hook table without the keys hatchling itself reads for every build hook."""
    return {k: v for k, v in config.items() if k not in HATCHLING_KEYS}


def collect_robots(
    config: Mapping[str, Any],
    root: str | os.PathLike[str],
    errors: list[str],
    *,
    package_overrides: Packages = (),
    inside_root: bool = True,
) -> list[RobotSpec]:
    """Every robot of the hook table that validates; each problem appended to ``errors``.

    The same reading as :func:`load_hook_config`, which stops at the first problem;
    this one goes on, so that ``hatch-kinmodels check`` reports every problem at once.
    ``package_overrides`` (``--package``) win over every ``packages`` table;
    ``inside_root`` false accepts files outside the project root (the command line).
    """
    root_path = Path(os.path.abspath(root))
    where = Where("pyproject.toml", "", True)
    table = strip_hatchling_keys(config)
    checks = (
        lambda: check_keys(table, HOOK_KEYS, where),
        lambda: _output(table, where),
        lambda: _verify(table, where),
        lambda: _hook_backend(table, where),
    )
    for check in checks:
        try:
            check()
        except SpecError as exc:
            errors.append(str(exc))
    try:
        globs = _globs(table, where)
    except SpecError as exc:
        errors.append(str(exc))
        globs = ()
    files = _spec_files(table, globs, root_path, where, errors)
    packages: Packages = ()
    try:
        packages = hook_packages(table, root_path)
    except SpecError as exc:
        errors.append(str(exc))
    try:
        backend = _hook_backend(table, where)
    except SpecError:
        backend = "python"  # said above
    robots = _read_robots(
        table,
        files,
        root_path,
        where,
        errors,
        packages=packages,
        package_overrides=package_overrides,
        inside_root=inside_root,
        backend=backend,
    )
    if not errors:  # "no robots" would only repeat what is already said
        _check_robots(robots, globs, errors)
    return robots


def _check_robots(
    robots: list[RobotSpec], globs: tuple[str, ...], errors: list[str] | None
) -> None:
    """At least one robot, and unique names; errors raised or collected."""
    if not robots:
        _fail(
            SpecError(
                f"pyproject.toml: build hook `{PLUGIN_NAME}` has no robots: no file matches "
                f"specs = {list(globs)!r} and there are no inline `robots`; add a spec file"
            ),
            errors,
        )
    seen: dict[str, RobotSpec] = {}
    for robot in robots:
        if robot.name in seen:
            first = seen[robot.name]
            _fail(
                SpecError(
                    f"{robot.origin}: robot name {robot.name!r} (key `{robot.key}name`) is "
                    f"also used in {first.origin}; robot names must be unique"
                ),
                errors,
            )
        seen.setdefault(robot.name, robot)


def _hook_backend(table: Mapping[str, Any], where: Where) -> str:
    """The hook table's ``backend``: the default of every robot that names none."""
    return _backend(table, where) if "backend" in table else "python"


def _verify(table: Mapping[str, Any], where: Where) -> bool:
    verify = table.get("verify", False)
    if not isinstance(verify, bool):
        raise SpecError(f"{where.option('verify')} must be a boolean, not {describe_type(verify)}")
    return verify


def _spec_files(
    table: Mapping[str, Any],
    globs: tuple[str, ...],
    root_path: Path,
    where: Where,
    errors: list[str] | None,
) -> list[str]:
    """Spec files the globs match (root-relative, sorted per glob, each once).

    A glob given explicitly that matches nothing is an error: raised, or appended to
    ``errors`` when that is a list.
    """
    files: list[str] = []
    for pattern in globs:
        matched = sorted(
            display_path(Path(p), root_path)
            for p in glob.glob(os.path.join(glob.escape(str(root_path)), pattern), recursive=True)
            if os.path.isfile(p)
        )
        if not matched and "specs" in table:
            _fail(
                SpecError(
                    f"{where.option('specs')} has {pattern!r}, which matches no file under the "
                    "project root"
                ),
                errors,
            )
        files.extend(f for f in matched if f not in files)
    return files


def _read_robots(
    table: Mapping[str, Any],
    files: list[str],
    root_path: Path,
    where: Where,
    errors: list[str] | None,
    *,
    packages: Packages = (),
    package_overrides: Packages = (),
    inside_root: bool = True,
    backend: str = "python",
) -> list[RobotSpec]:
    """The robots of the spec files, then the inline ``robots``; errors raised or collected.
    ``backend`` is the default of robots that name none."""
    robots: list[RobotSpec] = []
    common: dict[str, Any] = {
        "packages": packages,
        "package_overrides": package_overrides,
        "inside_root": inside_root,
    }
    for f in files:
        try:
            robots.append(
                load_spec_file(root_path / f, root=root_path, default_backend=backend, **common)
            )
        except SpecError as exc:
            _fail(exc, errors)
    inline = table.get("robots", [])
    if not isinstance(inline, list):
        _fail(
            SpecError(
                f"{where.option('robots')} must be an array of tables, not {describe_type(inline)}"
            ),
            errors,
        )
        inline = []
    for i, item in enumerate(inline):
        try:
            if not isinstance(item, dict):
                raise SpecError(
                    f"{where.option(f'robots[{i}]')} must be a table, not {describe_type(item)}"
                )
            robots.append(
                parse_robot(
                    item,
                    root=root_path,
                    base_dir=root_path,
                    origin="pyproject.toml",
                    key=f"robots[{i}].",
                    hook=True,
                    default_backend=backend,
                    **common,
                )
            )
        except SpecError as exc:
            _fail(exc, errors)
    return robots


def _fail(error: SpecError, errors: list[str] | None) -> None:
    """Raise ``error``, or append its line to ``errors`` when collecting."""
    if errors is None:
        raise error
    errors.append(str(error))


def load_hook_config(config: Mapping[str, Any], root: str | os.PathLike[str]) -> HookConfig:
    """Validate the build hook table (hatchling's own keys ignored) and read its specs.

    Spec files come from the ``specs`` globs (relative to ``root``; sorted, each
    file once); inline ``robots`` follow. Robot names must be unique across both. A
    glob given explicitly that matches nothing is an error, as is a build with no
    robot at all.
    """
    root_path = Path(os.path.abspath(root))
    where = Where("pyproject.toml", "", True)
    table = strip_hatchling_keys(config)
    check_keys(table, HOOK_KEYS, where)
    output = _output(table, where)
    globs = _globs(table, where)
    verify = _verify(table, where)
    backend = _hook_backend(table, where)
    files = _spec_files(table, globs, root_path, where, None)
    packages = hook_packages(table, root_path)
    robots = _read_robots(table, files, root_path, where, None, packages=packages, backend=backend)
    _check_robots(robots, globs, None)
    return HookConfig(
        output=output,
        specs=globs,
        spec_files=tuple(files),
        robots=tuple(robots),
        verify=verify,
        packages=packages,
        backend=backend,
    )
