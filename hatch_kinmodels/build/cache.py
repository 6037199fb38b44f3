"""A content-addressed cache of generated modules, in the user's cache folder.

The key is the sha256 of the canonical spec, the sha256 of every input file, the
generator's fingerprint (its version and the bytes of its own sources, so a changed
generator never serves old text) and the sympy version. An entry is a small JSON file
holding the module text, its sha256 and the warnings raised while generating it (so a
cached build says them again); it is written to a temporary file and renamed,
and an entry that does not read back exactly (truncated, edited, another format) is
ignored, removed and regenerated. The folder is ``platformdirs.user_cache_dir
("hatch-kinmodels")``, or ``$HATCH_KINMODELS_CACHE_DIR`` when set; never the project
root, which would ship in the sdist.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from .atomic import write_bytes_atomic

CACHE_ENV = "HATCH_KINMODELS_CACHE_DIR"
ENTRY_FORMAT = 1


def sha256_bytes(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


@lru_cache(maxsize=1)
def generator_fingerprint() -> str:
    """The package version plus a hash of every module of this package."""
    from .. import __version__

    digest = hashlib.sha256(__version__.encode())
    package = Path(__file__).resolve().parent.parent
    for path in sorted(package.rglob("*.py")):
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


def cache_key(spec: dict[str, Any], inputs: tuple[tuple[str, str], ...]) -> str:
    """The sha256 naming the module generated from ``spec`` and ``inputs`` (path, sha256)."""
    payload = {
        "format": ENTRY_FORMAT,
        "generator": generator_fingerprint(),
        "inputs": [list(item) for item in inputs],
        "spec": spec,
        "sympy": sympy_version(),
    }
    return sha256_bytes(json.dumps(payload, sort_keys=True, separators=(",", ":")).encode())


@dataclass(frozen=True)
class Cache:
    """Module texts stored under ``folder/<key[:2]>/<key>.json``."""

    folder: Path

    def _path(self, key: str) -> Path:
        return self.folder / key[:2] / f"{key}.json"

    def get(self, key: str) -> str | None:
        """The module text stored under ``key``, or None (missing or corrupt entry)."""
        entry = self.get_entry(key)
        return None if entry is None else entry[0]

    def get_entry(self, key: str) -> tuple[str, tuple[str, ...]] | None:
        """(module text, warnings raised when it was generated), or None."""
        path = self._path(key)
        try:
            entry = json.loads(path.read_bytes())
            text = entry["module"]
            warnings = entry.get("warnings", [])
            if (
                entry.get("format") == ENTRY_FORMAT
                and entry.get("key") == key
                and isinstance(text, str)
                and sha256_bytes(text.encode("utf-8")) == entry.get("sha256")
                and isinstance(warnings, list)
                and all(isinstance(w, str) for w in warnings)
            ):
                return text, tuple(warnings)
        except FileNotFoundError:
            return None
        except (OSError, ValueError, KeyError, TypeError, UnicodeError):
            pass
        with contextlib.suppress(OSError):  # corrupt: drop it, it is regenerated and rewritten
            path.unlink()
        return None

    def put(self, key: str, text: str, warnings: tuple[str, ...] = ()) -> None:
        """Store ``text`` (and its warnings) under ``key`` atomically; a cache that cannot
        be written is skipped."""
        entry = {
            "format": ENTRY_FORMAT,
            "key": key,
            "module": text,
            "sha256": sha256_bytes(text.encode("utf-8")),
            "warnings": list(warnings),
        }
        data = json.dumps(entry, sort_keys=True).encode("utf-8")
        with contextlib.suppress(OSError):
            write_bytes_atomic(self._path(key), data)


def default_cache() -> Cache:
    """The user's cache (``$HATCH_KINMODELS_CACHE_DIR`` or platformdirs' user cache dir)."""
    folder = os.environ.get(CACHE_ENV)
    if not folder:
        from platformdirs import user_cache_dir

        folder = user_cache_dir("hatch-kinmodels", appauthor=False)
    return Cache(Path(folder) / "modules")
