"""A content-addressed cache of generated modules, in the user's cache folder.

The key is the sha256 of the canonical spec, the sha256 of every input file, the
generator's fingerprint (its version and the bytes of every file of the package, the C
runtime included, so a changed generator never serves old text or an old extension), the
sympy version and the versions of the distributions the description's format depends on
(MuJoCo for MJCF, xacro for xacro); for a ``backend = "c"`` robot also the toolchain
(compiler command and version, flags, platform, Python ABI: see
``toolchain.Toolchain.key``), so a cached extension is never used where it was not built.
An entry is a small JSON file holding the module text, its sha256, the warnings raised
while generating it (so a cached build says them again) and, for the C backend, the
compiled extension (base64) and its sha256; it is written to a temporary file and renamed,
and an entry that does not read back exactly (truncated, edited, another format) is
ignored, removed and regenerated. The folder is
``platformdirs.user_cache_dir("hatch-kinmodels")``, or ``$HATCH_KINMODELS_CACHE_DIR`` when
set; never the project root, which would ship in the sdist.

Housekeeping: an entry's modification time is when it was last used. Writing it sets
it; a read that finds it older than ``TOUCH_AFTER`` (a day) sets it to now, so reads
cost no write on a hot path. :meth:`Cache.prune` (run by every build or ``generate``
that wrote to the cache) deletes the entries unused for more than
``$HATCH_KINMODELS_CACHE_DAYS`` days (default 30; ``0`` keeps every entry). Each entry
is one file, created by an atomic rename and deleted by one ``unlink``, so a build
running at the same time reads either the whole entry or none (then it regenerates):
nothing is ever half-deleted. :meth:`Cache.clear` renames the whole folder away first
and then deletes it.
"""

from __future__ import annotations

import base64
import binascii
import contextlib
import hashlib
import json
import os
import shutil
import time
import uuid
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from ..errors import KinModelsError
from .atomic import write_bytes_atomic

CACHE_ENV = "HATCH_KINMODELS_CACHE_DIR"
DAYS_ENV = "HATCH_KINMODELS_CACHE_DAYS"
DEFAULT_DAYS = 30
TOUCH_AFTER = 24 * 3600.0
"""A read refreshes an entry's "last used" time when it is older than this (seconds)."""
ENTRY_FORMAT = 1
DAY = 24 * 3600.0


def sha256_bytes(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def generator_files(package: Path) -> tuple[Path, ...]:
    """Every file of the package that can change what it generates: its modules and its
    runtime files (``.py``, the C runtime ``.c`` and any header), not bytecode caches."""
    return tuple(
        sorted(
            path
            for path in package.rglob("*")
            if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc"
        )
    )


@lru_cache(maxsize=1)
def generator_fingerprint() -> str:
    """The package version plus a hash of every file of this package (``generator_files``)."""
    from .. import __version__

    digest = hashlib.sha256(__version__.encode())
    package = Path(__file__).resolve().parent.parent
    for path in generator_files(package):
        digest.update(path.relative_to(package).as_posix().encode() + b"\0")
        digest.update(path.read_bytes())
    return f"{__version__}+{digest.hexdigest()[:16]}"


@lru_cache(maxsize=1)
def sympy_version() -> str:
    """The installed sympy version, read from its metadata (sympy is not imported)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("sympy")
    except PackageNotFoundError:  # pragma: no cover - sympy is a dependency
        return "unknown"


def cache_key(
    spec: dict[str, Any],
    inputs: tuple[tuple[str, str], ...],
    build: dict[str, Any] | None = None,
    versions: tuple[tuple[str, str], ...] = (),
) -> str:
    """The sha256 naming the module generated from ``spec`` and ``inputs`` (path, sha256),
    compiled by the toolchain ``build`` (``Toolchain.key()``) when given, from a
    description read with the distributions ``versions`` (name, version: MuJoCo for
    MJCF, xacro for xacro; ``DescriptionFormat.dependency_versions``)."""
    payload: dict[str, Any] = {
        "format": ENTRY_FORMAT,
        "generator": generator_fingerprint(),
        "inputs": [list(item) for item in inputs],
        "spec": spec,
        "sympy": sympy_version(),
    }
    if build is not None:
        payload["build"] = build
    if versions:  # formats that depend on none keep the key they had
        payload["versions"] = [list(item) for item in versions]
    return sha256_bytes(json.dumps(payload, sort_keys=True, separators=(",", ":")).encode())


@dataclass(frozen=True)
class CacheStats:
    """What a cache folder holds: entries (modules) and the bytes of every file in it."""

    entries: int = 0
    bytes: int = 0


@dataclass(frozen=True)
class Cache:
    """Module texts stored under ``folder/<key[:2]>/<key>.json``.

    ``max_age_days``: :meth:`prune` removes entries unused for longer (0: never).
    """

    folder: Path
    max_age_days: int = DEFAULT_DAYS

    def _path(self, key: str) -> Path:
        return self.folder / key[:2] / f"{key}.json"

    def get(self, key: str) -> str | None:
        """The module text stored under ``key``, or None (missing or corrupt entry)."""
        entry = self.get_entry(key)
        return None if entry is None else entry[0]

    def get_entry(self, key: str) -> tuple[str, tuple[str, ...]] | None:
        """(module text, warnings raised when it was generated), or None."""
        entry = self.get_build(key)
        return None if entry is None else entry[:2]

    def get_build(self, key: str) -> tuple[str, tuple[str, ...], bytes | None] | None:
        """(module text, warnings, compiled extension or None), or None."""
        path = self._path(key)
        try:
            with open(path, "rb") as handle:
                data = handle.read()
                used = os.fstat(handle.fileno()).st_mtime
            entry = json.loads(data)
            text = entry["module"]
            warnings = entry.get("warnings", [])
            extension = entry.get("extension")
            if extension is not None:
                extension = base64.b64decode(extension, validate=True)
                if sha256_bytes(extension) != entry.get("extension_sha256"):
                    raise ValueError("extension does not match its sha256")
            if (
                entry.get("format") == ENTRY_FORMAT
                and entry.get("key") == key
                and isinstance(text, str)
                and sha256_bytes(text.encode("utf-8")) == entry.get("sha256")
                and isinstance(warnings, list)
                and all(isinstance(w, str) for w in warnings)
            ):
                if time.time() - used > TOUCH_AFTER:
                    with contextlib.suppress(OSError):  # pruned meanwhile, or read-only
                        os.utime(path)
                return text, tuple(warnings), extension
        except FileNotFoundError:
            return None
        except (OSError, ValueError, KeyError, TypeError, UnicodeError, binascii.Error):
            pass
        with contextlib.suppress(OSError):  # corrupt: drop it, it is regenerated and rewritten
            path.unlink()
        return None

    def put(
        self, key: str, text: str, warnings: tuple[str, ...] = (), extension: bytes | None = None
    ) -> None:
        """Store ``text`` (its warnings, its compiled extension) under ``key`` atomically; a
        cache that cannot be written is skipped."""
        entry: dict[str, Any] = {
            "format": ENTRY_FORMAT,
            "key": key,
            "module": text,
            "sha256": sha256_bytes(text.encode("utf-8")),
            "warnings": list(warnings),
        }
        if extension is not None:
            entry["extension"] = base64.b64encode(extension).decode("ascii")
            entry["extension_sha256"] = sha256_bytes(extension)
        data = json.dumps(entry, sort_keys=True).encode("utf-8")
        with contextlib.suppress(OSError):
            write_bytes_atomic(self._path(key), data)

    # -- housekeeping ---------------------------------------------------------------
    def _files(self, folder: Path | None = None) -> list[os.DirEntry[str]]:
        """Every file in the entry folders (entries and temporary files), in no order."""
        files: list[os.DirEntry[str]] = []
        with contextlib.suppress(OSError), os.scandir(folder or self.folder) as top:
            for sub in top:
                if not sub.is_dir(follow_symlinks=False):
                    continue
                with contextlib.suppress(OSError), os.scandir(sub.path) as inner:
                    files.extend(f for f in inner if f.is_file(follow_symlinks=False))
        return files

    def stats(self, folder: Path | None = None) -> CacheStats:
        """The number of entries and the bytes of all files (0, 0 for a missing folder)."""
        entries = size = 0
        for file in self._files(folder):
            with contextlib.suppress(OSError):
                size += file.stat(follow_symlinks=False).st_size
                entries += file.name.endswith(".json")
        return CacheStats(entries=entries, bytes=size)

    def prune(self, now: float | None = None) -> int:
        """Delete the entries (and leftover temporary files) unused for more than
        ``max_age_days``; the number of entries deleted. Safe beside running builds:
        each file goes with one ``unlink``, and a reader that opened it still reads it."""
        if self.max_age_days <= 0:
            return 0
        cutoff = (time.time() if now is None else now) - self.max_age_days * DAY
        removed = 0
        for file in self._files():
            try:
                if file.stat(follow_symlinks=False).st_mtime < cutoff:
                    os.unlink(file.path)
                    removed += file.name.endswith(".json")
            except OSError:  # another build pruned it first, or it cannot be removed
                continue
        return removed

    def clear(self) -> CacheStats:
        """Empty the cache; what it held. The folder is renamed away first (one atomic
        step: a running build then finds no entry, never part of one) and then deleted."""
        parent, name = self.folder.parent, self.folder.name
        for leftover in parent.glob(f"{name}.trash-*"):  # from a clear that was interrupted
            shutil.rmtree(leftover, ignore_errors=True)
        trash = parent / f"{name}.trash-{uuid.uuid4().hex}"
        try:
            os.rename(self.folder, trash)
        except FileNotFoundError:
            return CacheStats()
        except OSError as exc:
            raise KinModelsError(
                f"{self.folder}: cannot clear the cache ({exc.strerror or exc})"
            ) from None
        held = self.stats(trash)
        shutil.rmtree(trash, ignore_errors=True)
        return held


def cache_days() -> int:
    """``$HATCH_KINMODELS_CACHE_DAYS`` (default 30): days an unused entry is kept, 0 for ever."""
    text = os.environ.get(DAYS_ENV, "").strip()
    if not text:
        return DEFAULT_DAYS
    if not (text.isascii() and text.isdigit()):
        raise KinModelsError(
            f"${DAYS_ENV} is {text!r}; give a whole number of days an unused cache entry is "
            "kept (0 keeps every entry)"
        )
    return int(text)


def default_cache() -> Cache:
    """The user's cache (``$HATCH_KINMODELS_CACHE_DIR`` or platformdirs' user cache dir),
    pruned after ``$HATCH_KINMODELS_CACHE_DAYS``; KinModelsError for a bad value."""
    days = cache_days()
    folder = os.environ.get(CACHE_ENV)
    if not folder:
        from platformdirs import user_cache_dir

        folder = user_cache_dir("hatch-kinmodels", appauthor=False)
    return Cache(Path(folder) / "modules", max_age_days=days)
