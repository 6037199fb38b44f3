"""The pipeline from a validated spec to module text, shared by the build hook and the CLI.

    RobotSpec -> input files (+ sha256) -> cache lookup
              -> the format's loader -> ModelRequest -> emit_sources -> text
              (a backend that compiles: -> its native source -> compile_extension -> bytes)

Only ``output.write_output`` (and the cache) write files, always atomically, and only
after every robot generated, so a failed build leaves the output folder as it was.
Several robots generate in parallel processes; results come back in spec order.
Warnings raised while a robot generates (a non-unit axis, a massless link) are
collected into :attr:`Generated.warnings` so the caller can show them once, whatever
process they came from.

Every name kept here is relative to the project root (POSIX): nothing in a module,
manifest or cache key depends on where the project lives or how the spec was named.
"""

from __future__ import annotations

import hashlib
import os
import sys
import time
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_EXCEPTION, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..emit.backends import get_backend
from ..errors import DescriptionError, KinModelsError, KinModelsWarning, SpecError
from ..paths import relative_name, relative_names_in
from ..spec import OUTSIDE_HINT, RobotSpec
from .cache import Cache, cache_key

if TYPE_CHECKING:
    from ..derive import ModelRequest
    from ..describe import Reading
    from ..model import RobotModel
    from .toolchain import Toolchain

JOBS_ENV = "HATCH_KINMODELS_JOBS"


@dataclass(frozen=True)
class Generated:
    """One robot's module text and what it was made from.

    ``inputs`` are (path relative to the project root, sha256) of every file read,
    the description first; ``spec`` the canonical spec (JSON-able); ``cached`` says
    whether the text came from the cache; ``warnings`` the messages of warnings
    raised while generating; ``origin`` where the robot was declared (a spec file
    relative to the project root, or ``pyproject.toml``). For a backend that compiles:
    ``extension`` is the compiled extension's bytes, ``extension_file`` its file name
    beside the module, ``build`` what the manifest records of the toolchain, and
    ``compile_seconds`` the compiler's share of ``seconds``. ``joint_names`` are the
    module's joint variables and ``request`` what it was made from (the model, its chain,
    frames and kinds, as resolved once), for the CLI and verify.
    """

    name: str
    label: str
    text: str
    inputs: tuple[tuple[str, str], ...]
    spec: dict[str, Any] = field(compare=False)
    seconds: float = 0.0
    cached: bool = False
    warnings: tuple[str, ...] = ()
    origin: str = ""
    backend: str = "python"
    extension: bytes | None = field(default=None, repr=False)
    extension_file: str = ""
    build: dict[str, Any] | None = field(default=None, compare=False)
    compile_seconds: float = 0.0
    build_key: dict[str, Any] | None = field(default=None, compare=False)
    joint_names: tuple[str, ...] = ()
    request: ModelRequest | None = field(default=None, compare=False, repr=False)
    versions: tuple[tuple[str, str], ...] = ()
    """(distribution, version) of what the format read the description with (MuJoCo for
    MJCF, xacro for xacro): in the cache key and the manifest."""

    @property
    def sha256(self) -> str:
        return hashlib.sha256(self.text.encode("utf-8")).hexdigest()

    @property
    def key(self) -> str:
        """The cache key of this result."""
        return cache_key(self.spec, self.inputs, self.build_key, self.versions)


def file_sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


# -- inputs ---------------------------------------------------------------------------


def input_files(spec: RobotSpec, reading: Reading | None = None) -> tuple[str, ...]:
    """Every file the robot is made from, relative to the project root, description first.

    The format lists them (URDF: the file, since meshes do not change kinematics or the
    given inertials; xacro: every file xacro read; MJCF: the file, includes, sub-models
    and assets; DH: its TOML file), from ``reading`` when the description was read. A
    description given inline in a spec file lives in that file. SpecError when a file
    lies outside the project root and the spec is the build hook's (it could not ship in
    the sdist); from the command line (``spec.inside_root`` false) such a file is named
    relative to the root (``../``).
    """
    files = (
        spec.format.input_files(spec.source)
        if reading is None
        else tuple(path for path, _ in reading.inputs)
    )
    return tuple(_relative_inputs(spec, files))


def _relative_inputs(spec: RobotSpec, files: tuple[Path, ...]) -> dict[str, Path]:
    """Name relative to the root -> absolute path of each input (see ``input_files``)."""
    if not files and spec.source.path is None and spec.origin != "pyproject.toml":
        origin = spec.root / spec.origin
        return {spec.origin: origin} if origin.is_file() else {}
    root = spec.root.resolve()
    out: dict[str, Path] = {}
    for path in files:
        normal = Path(os.path.normpath(path))
        named = relative_name(normal, spec.root)  # through the root as given or as resolved
        try:
            if named is None:
                raise ValueError(normal)
            rel = named
            path.resolve().relative_to(root)
        except ValueError:
            if spec.inside_root:
                label = spec.format.input_label(spec.source, normal)
                raise SpecError(
                    f"{spec.origin}: {spec.source.shown} uses {label}, which lies outside the "
                    f"project root; {OUTSIDE_HINT}"
                ) from None
            rel = Path(os.path.relpath(normal, spec.root)).as_posix()
        out.setdefault(rel, normal)
    return out


def hashed_inputs(spec: RobotSpec, reading: Reading | None = None) -> tuple[tuple[str, str], ...]:
    """``input_files`` with the sha256 of each: the ones the description was read with when
    ``reading`` is given (each file hashed once per robot), else hashed here."""
    if reading is None:
        return tuple(
            (name, file_sha256(Path(os.path.normpath(spec.root / name))))
            for name in input_files(spec)
        )
    known = {Path(os.path.normpath(path)): sha for path, sha in reading.inputs}
    files = tuple(path for path, _ in reading.inputs)
    return tuple(
        (name, known[path] if path in known else file_sha256(path))
        for name, path in _relative_inputs(spec, files).items()
    )


# -- model request ----------------------------------------------------------------------


def load_model(spec: RobotSpec) -> RobotModel:
    """The RobotModel of the spec's description (DescriptionError from the format's loader)."""
    return spec.format.read(spec.source).model(spec.name)


def _key_error(spec: RobotSpec, key: str, exc: DescriptionError) -> DescriptionError:
    return DescriptionError(
        f"{spec.origin}: option `{spec.key}{key}` of robot {spec.name!r}: {exc}"
    )


def resolve_chain(spec: RobotSpec, model: RobotModel) -> tuple[str, str]:
    """(base, tip) with the defaults applied, checked against the model.

    Defaults are the format's: the root link (MJCF: the world body), DH ``base``/``tool``;
    a floating base defaults to the body a free (MJCF) or floating (URDF) joint carries
    from the root, when there is one such joint, else the root.
    Errors name the spec file and key as well as the description's links.
    """
    if spec.base is not None:
        base = spec.base
    elif spec.floating:
        base = floating_body(model)
    else:
        base = spec.format.default_base(model)
    tip = spec.tip if spec.tip is not None else spec.format.default_tip
    assert tip is not None, "specs without a tip are refused for formats without a default"
    for key, link in (("base", base), ("tip", tip)):
        try:
            model.link(link)
        except DescriptionError as exc:
            raise _key_error(spec, key, exc) from None
    try:
        model.chain(base, tip)
    except DescriptionError as exc:
        raise _key_error(spec, "tip", exc) from None
    if spec.floating:
        _refuse_placed_floating_joint(spec, model, base)
    return base, tip


def _refuse_placed_floating_joint(spec: RobotSpec, model: RobotModel, base: str) -> None:
    """A URDF ``floating`` joint above a floating base must sit at the identity: ``q``
    holds the base's pose in the world, so its ``<origin>`` would be dropped silently,
    where Pinocchio composes the free-flyer with it (MJCF's free joint has no placement
    of its own: MuJoCo's qpos is the body's pose in the world)."""
    from ..model.transforms import IDENTITY4

    above = model.parent_joint(base)
    if above is None or above.held != "floating" or above.origin == IDENTITY4:
        return
    raise DescriptionError(
        f"{spec.source.shown}: joint {above.name!r} carries the floating base {base!r} but "
        "has an <origin> that is not the identity (q holds the base's pose in the world); "
        "remove the origin"
    )


def floating_body(model: RobotModel) -> str:
    """The default floating base: the child of the one free or floating joint on the root
    (the description's own floating base), else the root link."""
    held = [j for j in model.child_joints(model.root) if j.held in ("free", "floating")]
    return held[0].child if len(held) == 1 else model.root


def resolve_frames(spec: RobotSpec, model: RobotModel, base: str, tip: str) -> tuple[str, ...]:
    """The spec's frames checked against the model; ``"all"``: every link below ``base``
    (depth first, in the description's order) but those behind a joint that cannot move
    on a chain (floating, planar, ball, free)."""
    if spec.frames == "all":
        out = []
        for name in model.subtree(base)[1:]:
            if all(j.held is None for j in model.path(base, name)):
                out.append(name)
        return tuple(out)
    for name in spec.frames:
        try:
            model.link(name)
            model.select(base, tip, (name,))
        except DescriptionError as exc:
            raise _key_error(spec, "frames", exc) from None
    return tuple(spec.frames)


def model_kinds(spec: RobotSpec, model: RobotModel) -> frozenset[str]:
    """The model kinds of the robot: as given, with what each requires ("dynamics" brings
    gravity), or else kinematics, plus gravity when there are masses."""
    from ..derive.kinds import closure

    if spec.models is not None:
        return closure(spec.models)
    masses = any(link.mass > 0 for link in model.links)
    return frozenset({"kinematics", "gravity"} if masses else {"kinematics"})


def _armature(spec: RobotSpec, variables: tuple[str, ...]) -> tuple[float, ...]:
    """The spec's armature, checked to hold one number per joint variable."""
    if spec.armature is None:
        return ()
    if len(spec.armature) != len(variables):
        raise DescriptionError(
            f"{spec.origin}: option `{spec.key}dynamics.armature` of robot {spec.name!r} has "
            f"{len(spec.armature)} numbers, but the chain has {len(variables)} joint "
            f"variables: {', '.join(variables)}"
        )
    return spec.armature


def _warn_massless(model: RobotModel, base: str, tip: str, frames: tuple[str, ...]) -> None:
    """Warn once for each moving joint that carries no mass: its gravity torque is always 0."""
    for joint in model.select(base, tip, frames).moving:
        if not any(model.link(name).mass > 0 for name in model.subtree(joint.child)):
            warnings.warn(
                f"{model.source}: joint {joint.name!r} carries no mass (link {joint.child!r} "
                "and every link below it are massless); its gravity torque is always 0",
                KinModelsWarning,
                stacklevel=3,
            )


def _warn_inertia_without_mass(model: RobotModel, base: str, tip: str, frames) -> None:
    """Warn once for each link of the model with mass 0 but a rotational inertia: it
    counts in the dynamics (as in Pinocchio and MuJoCo), which a user may not expect."""
    moved = {n for j in model.select(base, tip, frames).moving for n in model.subtree(j.child)}
    for link in model.links:
        if link.name in moved and link.mass == 0.0 and not link.inert:
            warnings.warn(
                f"{model.source}: link {link.name!r} has mass 0 but a nonzero rotational inertia "
                f"{link.inertia}; it counts in the mass matrix and the dynamics, as in "
                "Pinocchio and MuJoCo",
                KinModelsWarning,
                stacklevel=3,
            )


def build_request(
    spec: RobotSpec,
    inputs: tuple[tuple[str, str], ...] | None = None,
    reading: Reading | None = None,
) -> ModelRequest:
    """Make the ModelRequest for ``spec`` from its description (``reading``: read here when
    not given): the model, the chain and frames checked against it, the model kinds."""
    from ..derive import ModelRequest

    if reading is None:
        reading = spec.format.read(spec.source)
    if inputs is None:
        inputs = hashed_inputs(spec, reading)
    model = reading.model(spec.name)
    base, tip = resolve_chain(spec, model)
    frames = resolve_frames(spec, model, base, tip)
    kinds = model_kinds(spec, model)
    if "gravity" in kinds:  # a joint that carries no mass has no gravity torque
        _warn_massless(model, base, tip, frames)
    if "dynamics" in kinds:  # a massless link's inertia counts in M
        _warn_inertia_without_mass(model, base, tip, frames)
    armature = _armature(spec, model.select(base, tip, frames).variables)
    sources = inputs
    if spec.source.path is None and spec.source.table is not None:  # the table is the description
        sources = ((spec.origin, spec.source.table.sha256()),)
    return ModelRequest(
        name=spec.name,
        model=model,
        base=base,
        tip=tip,
        description=spec.description,
        kinds=kinds,
        gravity_vector=spec.gravity,
        tcp=None if spec.tcp is None else spec.tcp.matrix(),
        sources=tuple(sources),
        armature=armature,
        frames=frames,
        ik_free=spec.ik_free,
        floating=spec.floating,
    )


# -- one robot, many robots -----------------------------------------------------------------


def _with_origin(spec: RobotSpec, exc: KinModelsError) -> KinModelsError:
    """The error with the spec file in front, unless it already names it."""
    message = relative_names_in(str(exc), spec.root)  # MuJoCo names files absolutely
    if not (message.startswith(spec.origin) or f" {spec.origin}" in message):
        message = f"{spec.origin}: robot {spec.name!r}: {message}"
    return exc if message == str(exc) else type(exc)(message)


def generate_one(
    spec: RobotSpec,
    cache: Cache | None = None,
    *,
    store: bool = True,
    toolchain: Toolchain | None = None,
) -> Generated:
    """The module of one robot, from the cache when the same inputs made it before.

    A new module goes into the cache when ``store`` (``generate_all`` stores only once
    every robot has generated, so a failed build leaves the cache as it was). A
    robot whose backend compiles is compiled with ``toolchain`` (found here when None).

    Raises DescriptionError / SpecError (one line naming the spec file and the
    description's link, joint or key), CompilerError when the extension cannot be built.
    """
    start = time.perf_counter()
    caught: list[str] = []
    extension: bytes | None = None
    compile_seconds = 0.0
    backend = get_backend(spec.backend)
    try:
        if backend.toolchain and toolchain is None:
            from .toolchain import find_toolchain

            toolchain = find_toolchain()
        build_key = backend.cache_parts(toolchain.key() if toolchain is not None else None)
        with warnings.catch_warnings(record=True) as records:
            warnings.simplefilter("always")
            reading = spec.format.read(spec.source)  # the only read of the description
            inputs = hashed_inputs(spec, reading)
            canonical = spec.canonical(reading.canonical)
            versions = spec.format.dependency_versions()
            key = cache_key(canonical, inputs, build_key, versions)
            entry = cache.get_build(key) if cache is not None else None
            if entry is not None and (entry[2] is None) != (build_key is None):
                entry = None  # cannot happen short of a hash collision: regenerate
            cached = entry is not None
            if entry is not None:
                text, caught, extension = entry[0], list(entry[1]), entry[2]
            request = build_request(spec, inputs, reading)  # the joint names, the chain
            if entry is None:
                from ..routines.model import model_module

                module = model_module(request)  # derived once, its routines built once
                printed = backend.print(module)
                text = printed.module
                if printed.native is not None:
                    assert toolchain is not None
                    from .toolchain import compile_extension

                    compiled = time.perf_counter()
                    name = backend.extension_name(spec.name)
                    assert name is not None
                    extension = compile_extension(toolchain, name, printed.native)
                    compile_seconds = time.perf_counter() - compiled
        for record in records:
            message = relative_names_in(str(record.message), spec.root)
            if message not in caught:
                caught.append(message)
        if cache is not None and store and not cached:
            cache.put(key, text, tuple(caught), extension)
    except KinModelsError as exc:
        raise _with_origin(spec, exc) from None
    extension_file = ""
    name = backend.extension_name(spec.name)
    if toolchain is not None and name is not None:
        extension_file = name + toolchain.suffix
    return Generated(
        name=spec.name,
        label=spec.label,
        text=text,
        inputs=inputs,
        spec=canonical,
        seconds=time.perf_counter() - start,
        cached=cached,
        warnings=tuple(caught),
        origin=spec.origin,
        backend=spec.backend,
        extension=extension,
        extension_file=extension_file,
        build=toolchain.manifest() if extension_file and toolchain is not None else None,
        compile_seconds=compile_seconds,
        build_key=build_key,
        joint_names=request.variables,
        request=request,
        versions=versions,
    )


def default_jobs(count: int) -> int:
    """Worker processes for ``count`` robots: ``$HATCH_KINMODELS_JOBS`` or the CPU count."""
    env = os.environ.get(JOBS_ENV, "")
    jobs = int(env) if env.isdigit() and int(env) > 0 else (os.cpu_count() or 1)
    return max(1, min(jobs, count))


def _pool(jobs: int) -> ProcessPoolExecutor:
    import multiprocessing

    # fork on Linux: the workers need no importable __main__ and no second import of this
    # package; elsewhere (macOS, Windows) fork is unsafe or missing, so spawn.
    context = multiprocessing.get_context("fork" if sys.platform == "linux" else "spawn")
    return ProcessPoolExecutor(max_workers=jobs, mp_context=context)


def generate_all(
    specs: Sequence[RobotSpec],
    *,
    cache: Cache | None = None,
    jobs: int | None = None,
    on_done: Callable[[Generated], None] | None = None,
) -> tuple[Generated, ...]:
    """Generate every robot, in parallel processes when there are several; spec order.

    ``on_done`` is called for each robot as it finishes (in finishing order). The
    first error stops the rest and is raised. When new modules went into ``cache``, its
    entries unused for longer than its ``max_age_days`` are removed (``Cache.prune``).
    The C compiler is looked for first, when a robot's backend needs the toolchain, so a
    missing one stops the build before any work.
    """
    toolchain = None
    compiled = [spec for spec in specs if get_backend(spec.backend).toolchain]
    if compiled:
        from .toolchain import find_toolchain

        try:
            toolchain = find_toolchain()
        except KinModelsError as exc:
            raise _with_origin(compiled[0], exc) from None
    results = _generate_each(specs, cache, jobs, on_done, toolchain)
    if cache is not None:  # only now: a failed robot leaves the cache as it was
        new = [result for result in results if not result.cached]
        for result in new:
            cache.put(result.key, result.text, result.warnings, result.extension)
        if new:  # a build that wrote to the cache removes the entries unused for long
            cache.prune()
    return results


def _generate_each(
    specs: Sequence[RobotSpec],
    cache: Cache | None,
    jobs: int | None,
    on_done: Callable[[Generated], None] | None,
    toolchain: Toolchain | None = None,
) -> tuple[Generated, ...]:
    """The modules of ``specs`` in spec order, none stored in the cache yet."""
    jobs = default_jobs(len(specs)) if jobs is None else max(1, min(jobs, len(specs)))
    if jobs <= 1 or len(specs) <= 1:
        out = []
        for spec in specs:
            result = generate_one(spec, cache, store=False, toolchain=toolchain)
            if on_done is not None:
                on_done(result)
            out.append(result)
        return tuple(out)
    with _pool(jobs) as pool, warnings.catch_warnings():
        # Python >= 3.12 warns about fork() once a thread exists (numpy's BLAS pool, say);
        # the workers only run this module's pure code, so that is safe here.
        warnings.filterwarnings("ignore", message=r".*fork\(\)", category=DeprecationWarning)
        futures: dict[Future[Generated], int] = {
            pool.submit(generate_one, spec, cache, store=False, toolchain=toolchain): i
            for i, spec in enumerate(specs)
        }
        results: list[Generated | None] = [None] * len(specs)
        pending = set(futures)
        try:
            while pending:
                done, pending = wait(pending, return_when=FIRST_EXCEPTION)
                for future in sorted(done, key=futures.__getitem__):
                    result = future.result()
                    results[futures[future]] = result
                    if on_done is not None:
                        on_done(result)
        except BaseException:
            for future in pending:
                future.cancel()
            raise
    return tuple(r for r in results if r is not None)
