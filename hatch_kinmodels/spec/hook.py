"""The build hook table ``[tool.hatch.build.hooks.kinmodels]``: the :class:`HookConfig`
options table, and one reading of it that collects every problem.

:func:`read_hook_config` reads the table and its spec files, appending each problem's line
to a list and going on, so that ``hatch-kinmodels check`` reports every problem at once;
:func:`load_hook_config`, the build hook's, is the thin wrapper that raises the first.
hatchling's own keys are stripped before anything is checked (scikit-build-core gh-1417).
"""

from __future__ import annotations

import glob
import keyword
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath
from typing import Any

from ..describe.packages import Packages
from ..emit.backends import DEFAULT_BACKEND, backend_names, get_backend
from ..errors import SpecError
from ..options import PLUGIN_NAME, Where, check_keys, describe_type, read_string
from .fields import keys_of, one_of, option, options_of
from .paths import display_path, read_packages
from .robot import RobotSpec, _backend, load_spec_file, parse_robot

__all__ = [
    "DEFAULT_SPECS",
    "HATCHLING_KEYS",
    "HOOK_KEYS",
    "HookConfig",
    "collect_robots",
    "hook_packages",
    "load_hook_config",
    "read_hook_config",
    "strip_hatchling_keys",
]

DEFAULT_SPECS: tuple[str, ...] = ("robot_specs/*.toml",)
HATCHLING_KEYS: frozenset[str] = frozenset(
    {
        "enable-by-default",
        "dependencies",
        "require-runtime-dependencies",
        "require-runtime-features",
    }
)
"""Keys of every hatchling build hook table; hatchling reads them, we leave them alone."""
VERIFY_REQUIREMENTS: tuple[str, ...] = ("mujoco>=3.1",)
"""What ``verify = true`` needs in the build environment (MuJoCo is the reference)."""
HOOK_WHERE = Where("pyproject.toml", "", True)
"""How messages name the hook table's options."""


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


def _verify(table: Mapping[str, Any], where: Where) -> bool:
    verify = table.get("verify", False)
    if not isinstance(verify, bool):
        raise SpecError(f"{where.option('verify')} must be a boolean, not {describe_type(verify)}")
    return verify


def _hook_backend(table: Mapping[str, Any], where: Where) -> str:
    """The hook table's ``backend``: the default of every robot that names none."""
    return _backend(table, where) if "backend" in table else DEFAULT_BACKEND


def hook_packages(config: Mapping[str, Any], root: str | os.PathLike[str]) -> Packages:
    """The ``packages`` table of the build hook table ``config`` (paths relative to the
    project root, inside it); ``()`` when there is none."""
    table = strip_hatchling_keys(config)
    if "packages" not in table:
        return ()
    root_path = Path(os.path.abspath(root))
    return read_packages(table, HOOK_WHERE, root_path, root_path, "pyproject.toml")


def _read(function: Callable[[Mapping[str, Any], Where], Any]) -> Callable[..., Any]:
    """An option reader ``(table, where, root, values)`` of a ``(table, where)`` function."""
    return lambda table, where, root, values: function(table, where)


@dataclass(frozen=True, kw_only=True)
class HookConfig:
    """The validated ``[tool.hatch.build.hooks.kinmodels]`` table; each option field is
    read in field order and documented by its README rows (``fields.option``).

    ``specs`` are the globs as given; ``spec_files`` the files they matched
    (relative to the project root, sorted); ``robots`` every robot, from the spec
    files in file order, then the inline ones; ``output`` the folder in the wheel
    (POSIX, relative, normalised).
    """

    output: str = field(
        metadata=option(
            keys=("output",),
            read=_read(_output),
            rows=(
                (
                    "`output`",
                    "string",
                    "required",
                    'folder in the wheel for the modules, e.g. `"my_pkg/models"`; each part a '
                    "package name",
                ),
            ),
        )
    )
    verify: bool = field(
        default=False,
        metadata=option(
            keys=("verify",),
            read=_read(_verify),
            rows=(
                (
                    "`verify`",
                    "bool",
                    "`false`",
                    "check every generated model against the reference its description's "
                    "format supplies: MuJoCo's compiled model of the same description (URDF, "
                    "xacro and MJCF) or a closed-form DH product, at seeded random "
                    "configurations; the build fails naming the robot, the function, the joint "
                    "or frame and the error when pose, Jacobian, gravity, a frame's pose or "
                    "Jacobian, the mass matrix, the bias torques, the Jacobian's derivative or "
                    '(`"centroidal"`) the centre of mass and the centroidal momentum (MuJoCo\'s '
                    "subtrees) differ by more than 1e-9, or when the dynamics functions "
                    "disagree with each other (`inverse_dynamics` = `M qdd + bias`, "
                    "`forward_dynamics` its inverse, `C qd` = `bias - g`), or when a "
                    'derivative (`"derivatives"`, and the centroidal functions\' '
                    "`com_jacobian` and `centroidal_bias`) "
                    "differs from fourth-order central differences of the module's own "
                    "functions by more than 1e-7 of their scale",
                ),
            ),
        ),
    )
    backend: str = field(
        default=DEFAULT_BACKEND,
        metadata=option(
            keys=("backend",),
            read=_read(_hook_backend),
            rows=(
                (
                    "`backend`",
                    one_of(backend_names()),
                    f'`"{DEFAULT_BACKEND}"`',
                    "the default `backend` of every robot that names none (see [The C "
                    "backend](#the-c-backend))",
                ),
            ),
        ),
    )
    specs: tuple[str, ...] = field(
        default=DEFAULT_SPECS,
        metadata=option(
            keys=("specs",),
            read=_read(_globs),
            rows=(
                (
                    "`specs`",
                    "array of globs",
                    "`" + str(list(DEFAULT_SPECS)).replace("'", '"') + "`",
                    "spec files, relative to the project root (`**` allowed); a glob you give "
                    "that matches nothing is an error",
                ),
            ),
        ),
    )
    packages: Packages = field(
        default=(),
        metadata=option(
            keys=("packages",),
            read=lambda table, where, root, values: hook_packages(table, root),
            rows=(
                (
                    "`packages`",
                    "table of paths",
                    "`{}`",
                    "ROS packages for every xacro robot: name -> folder, relative to the "
                    "project root and inside it (see [xacro descriptions]"
                    "(#xacro-descriptions-and-ros-packages))",
                ),
            ),
        ),
    )
    """The table's ROS ``packages`` (name -> folder relative to the project root)."""
    robots: tuple[RobotSpec, ...] = field(
        default=(),
        metadata=option(
            keys=("robots",),
            read=lambda table, where, root, values: (),  # read last, by read_hook_config
            rows=(
                (
                    "`robots`",
                    "array of tables",
                    "`[]`",
                    "inline robots, same keys as a spec file; their paths are relative to the "
                    "project root, messages name them `robots[i]` (from 0)",
                ),
            ),
        ),
    )
    spec_files: tuple[str, ...] = ()

    @property
    def requirements(self) -> tuple[str, ...]:
        """What a wheel build needs besides this plugin: each robot format's requirements,
        MuJoCo for ``verify``, each robot backend's (NumPy >= 2 for the C backend's headers);
        sorted, each once."""
        needed = {req for robot in self.robots for req in robot.format.requirements}
        if self.verify:
            needed.update(VERIFY_REQUIREMENTS)
        for robot in self.robots:
            needed.update(get_backend(robot.backend).requirements)
        return tuple(sorted(needed))


HOOK_KEYS: tuple[str, ...] = keys_of(HookConfig)
"""Every key of the hook table (hatchling's own aside), from the options table."""


def strip_hatchling_keys(config: Mapping[str, Any]) -> dict[str, Any]:
    """The hook table without the keys hatchling itself reads for every build hook."""
    return {k: v for k, v in config.items() if k not in HATCHLING_KEYS}


def read_hook_config(
    config: Mapping[str, Any],
    root: str | os.PathLike[str],
    errors: list[str],
    *,
    package_overrides: Packages = (),
    inside_root: bool = True,
) -> HookConfig:
    """The hook table and its spec files, every problem's line appended to ``errors``.

    Every option is read in field order (one that does not validate keeps its default,
    its problem said); spec files come from the ``specs`` globs (relative to ``root``;
    sorted, each file once), inline ``robots`` follow, each robot that validates kept.
    Robot names must be unique across both. A glob given explicitly that matches nothing
    is a problem, as is a build with no robot at all. ``package_overrides``
    (``--package``) win over every ``packages`` table; ``inside_root`` false accepts
    files outside the project root (the command line).
    """
    root_path = Path(os.path.abspath(root))
    where = HOOK_WHERE
    table = strip_hatchling_keys(config)
    try:
        check_keys(table, HOOK_KEYS, where)
    except SpecError as exc:
        errors.append(str(exc))
    values: dict[str, Any] = {}
    for f, o in options_of(HookConfig):
        try:
            values[f.name] = o.read(table, where, root_path, values)
        except SpecError as exc:
            errors.append(str(exc))
    files = _spec_files(table, values.get("specs", ()), root_path, where, errors)
    robots = _read_robots(
        table,
        files,
        root_path,
        where,
        errors,
        packages=values.get("packages", ()),
        package_overrides=package_overrides,
        inside_root=inside_root,
        backend=values.get("backend", DEFAULT_BACKEND),
    )
    if not errors:  # "no robots" would only repeat what is already said
        _check_robots(robots, values.get("specs", ()), errors)
    values.setdefault("output", "")
    values["robots"] = tuple(robots)
    return HookConfig(spec_files=tuple(files), **values)


def load_hook_config(config: Mapping[str, Any], root: str | os.PathLike[str]) -> HookConfig:
    """:func:`read_hook_config` for the build hook: SpecError with the first problem."""
    errors: list[str] = []
    settings = read_hook_config(config, root, errors)
    if errors:
        raise SpecError(errors[0])
    return settings


def collect_robots(
    config: Mapping[str, Any],
    root: str | os.PathLike[str],
    errors: list[str],
    *,
    package_overrides: Packages = (),
    inside_root: bool = True,
) -> list[RobotSpec]:
    """The robots of :func:`read_hook_config` (each problem appended to ``errors``)."""
    settings = read_hook_config(
        config, root, errors, package_overrides=package_overrides, inside_root=inside_root
    )
    return list(settings.robots)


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
    backend: str = DEFAULT_BACKEND,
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
