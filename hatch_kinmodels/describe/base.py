"""What every description format provides, and the description a spec points at.

A format (``urdf.URDF``, ``mjcf.MJCF``, ``dh.DH``) is the only place that knows its
files: how a spec names them, how to read them into a RobotModel, which files a model
is made from (so the cache, the manifest, ``SOURCES`` and the sdist see every one),
the default base and tip, and how MuJoCo compiles them (for ``verify``). The registry
in ``describe/__init__.py`` dispatches on the spec key; nothing else asks which format
a robot has.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, ClassVar

from ..errors import SpecError
from ..model import RobotModel
from ..options import Where, describe_type


def distribution_version(name: str) -> str:
    """The installed version of distribution ``name`` (``"not installed"`` when missing),
    from its metadata: nothing is imported."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(name)
    except PackageNotFoundError:
        return "not installed"


@dataclass(frozen=True)
class Description:
    """Where one robot's description is, as a spec gives it.

    ``format`` is the registry name of its format (``urdf``, ``xacro``, ``mjcf``, ``dh``);
    ``path`` is the main file, POSIX and relative to the project ``root`` (None for a
    table given inline; it starts with ``..`` only for a file outside the root, which
    the command line accepts); ``table`` is a format's own validated inline data (a DH
    table); ``options`` the format's validated options from the spec (hashable: xacro's
    arguments and ROS packages); ``shown`` is how messages and the model name the
    description (default: the path). ``root`` only opens files: it never enters a
    module, manifest or cache key.
    """

    format: str
    path: str | None
    root: Path = field(compare=False, repr=False)
    table: Any = None
    shown: str = ""
    options: Any = None

    def __post_init__(self) -> None:
        if not self.shown:
            object.__setattr__(self, "shown", self.path or self.format)

    @property
    def file(self) -> Path | None:
        """The main file's absolute path (None when the description is inline)."""
        return None if self.path is None else self.root / self.path


class DescriptionFormat:
    """Base of the formats; a subclass sets the class attributes and ``load``."""

    key: ClassVar[str]
    """The spec key (``urdf = "arm.urdf"``)."""
    title: ClassVar[str]
    """The format's name in messages."""
    suffixes: ClassVar[tuple[str, ...]] = ()
    """File name endings that say a loose file (``hatch-kinmodels show``) is this format."""
    root_tag: ClassVar[str | None] = None
    """The XML root element that says the same of any other file."""
    requirements: ClassVar[tuple[str, ...]] = ()
    """Distributions a wheel build with a robot of this format needs (``dependencies()``)."""
    default_tip: ClassVar[str | None] = None
    """The chain's tip when a spec gives none (None: the spec must give one)."""
    accepts_table: ClassVar[bool] = False
    option_rows: ClassVar[tuple[tuple[str, str, str, str], ...]] = ()
    """The README spec-table rows of its option keys (key, type, default, rules): the
    options table (``spec.robot``) lists them under the description."""
    """Whether a spec may give the description inline as a table."""
    can_float: ClassVar[bool] = True
    """Whether a spec may make its base floating (``floating = true``; DH: no)."""
    own_armature: ClassVar[bool] = False
    """Whether the description gives each joint's rotor inertia (then a spec may not)."""
    option_keys: ClassVar[tuple[str, ...]] = ()
    """Spec keys besides its own that the format reads (xacro: ``xacro``)."""
    uses_packages: ClassVar[bool] = False
    """Whether the format resolves ROS packages (``packages``, ``$(find NAME)``)."""
    output_dependencies: ClassVar[tuple[str, ...]] = ()
    """Distributions whose output reaches a module (MJCF: MuJoCo's compiler; xacro: its
    expansion): their versions enter the cache key and the manifest."""

    @property
    def name(self) -> str:
        """The registry name (``Description.format``): the key, unless a variant of a format
        (xacro, read under the ``urdf`` key) sets its own."""
        return self.key

    def dependency_versions(self) -> tuple[tuple[str, str], ...]:
        """(distribution, installed version) of each of ``output_dependencies``."""
        return tuple((name, distribution_version(name)) for name in self.output_dependencies)

    def default_base(self, model: RobotModel) -> str:
        """The chain's base when a spec gives none: the root link."""
        return model.root

    def from_file(
        self,
        path: str,
        root: Path,
        *,
        table: Mapping[str, Any] | None = None,
        where: Where | None = None,
        packages: tuple[tuple[str, str], ...] = (),
        shown: str = "",
    ) -> Description:
        """The description of the file ``path`` (relative to ``root``, checked to exist).

        ``table`` is the robot's spec table, for the format's ``option_keys`` (named by
        ``where`` in messages); ``packages`` the ROS packages (name -> folder relative to
        the root) for formats that use them; ``shown`` how messages name the file.
        """
        options = None if table is None else self.read_options(table, where or Where(path))
        return Description(self.name, path, root, shown=shown, options=options)

    def read_options(self, table: Mapping[str, Any], where: Where) -> Any:
        """The format's validated options (hashable) from the robot's spec ``table``: the
        keys in ``option_keys``; None when it has none."""
        return None

    def from_table(self, table: Mapping[str, Any], where: Where, root: Path) -> Description:
        """The description given inline as ``table``; formats that take none refuse it."""
        raise SpecError(f"{where.option(self.key)} must be a string, not {describe_type(table)}")

    def load(self, description: Description, *, name: str = "robot") -> RobotModel:
        """The RobotModel of ``description`` (DescriptionError naming the file and element)."""
        raise NotImplementedError

    def load_file(
        self,
        path: str | Path,
        *,
        shown: str | None = None,
        table: Mapping[str, Any] | None = None,
        packages: tuple[tuple[str, str], ...] = (),
    ) -> RobotModel:
        """The RobotModel of a loose file (command line, seed API), named ``shown``.

        ``table`` holds the format's options as a spec would (``{"xacro": {"args": ...}}``),
        ``packages`` ROS packages with folders relative to the file's folder.
        """
        p = Path(path)
        text = str(path) if shown is None else shown
        description = self.from_file(
            p.name, p.parent, table=table, where=Where("the command line"), packages=packages
        )
        description = replace(description, shown=text)
        return self.load(description, name=p.stem)

    def input_files(self, description: Description) -> tuple[Path, ...]:
        """Every file the model is made from (absolute paths), the main file first."""
        return () if description.file is None else (description.file,)

    def input_label(self, description: Description, path: Path) -> str:
        """How messages name an input file that lies outside the project root."""
        return Path(path).name

    def canonical(self, description: Description) -> dict[str, Any]:
        """The spec entries that name the description (JSON-able, no absolute path)."""
        return {self.key: description.path}

    def read(self, description: Description) -> Reading:
        """The description read once: its input files with their sha256, its canonical
        spec entries and its model (made on first use). A format that expands its files
        (xacro) overrides it, so that one expansion gives all three."""
        import hashlib

        def sha256(path: Path) -> str:
            return hashlib.sha256(Path(path).read_bytes()).hexdigest()

        files = self.input_files(description)
        return Reading(
            inputs=tuple((path, sha256(path)) for path in files),
            canonical=self.canonical(description),
            loader=lambda name: self.load(description, name=name),
        )

    def reference(self, description: Description) -> Reference:
        """The independent reference ``verify`` checks a module of this format against;
        a format without one says why in one line."""
        return Reference(
            "none", reason=f"no independent reference reads {self.title} descriptions yet"
        )

    def mujoco_model(self, description: Description) -> Any:
        """MuJoCo's compiled model of the description (formats MuJoCo reads override it)."""
        raise NotImplementedError(f"MuJoCo does not read {self.title} descriptions")


@dataclass(frozen=True)
class Reference:
    """What a generated module is verified against, as the description's format supplies
    it: ``kind`` "mujoco" (MuJoCo's compiled model of the same description: ``model``),
    "closed-form" (a closed-form product of the format's own table, as for DH) or
    "none" (``reason`` says why, in one line). ``title`` is how messages name it."""

    kind: str
    title: str = ""
    model: Any = field(default=None, repr=False, compare=False)
    reason: str = ""


@dataclass(frozen=True)
class Reading:
    """One read of a description: ``inputs`` (absolute path, sha256 of the bytes read) of
    every file, the main file first; ``canonical`` its spec entries (``canonical()``); the
    model comes from :meth:`model` (``loader`` runs once per name asked for)."""

    inputs: tuple[tuple[Path, str], ...]
    canonical: dict[str, Any]
    loader: Callable[[str], RobotModel] = field(repr=False, compare=False)
    _models: dict[str, RobotModel] = field(default_factory=dict, repr=False, compare=False)

    def model(self, name: str = "robot") -> RobotModel:
        """The RobotModel of the description (DescriptionError from the format's loader)."""
        if name not in self._models:
            self._models[name] = self.loader(name)
        return self._models[name]
