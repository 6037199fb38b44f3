"""A content-addressed cache of generated modules, in the user's cache folder.

The key is the sha256 of the canonical spec, the sha256 of every input file, the
generator's fingerprint (its version and the bytes of its own sources, so a changed
generator never serves old text) and the sympy version; for a ``backend = "c"`` robot
also the toolchain (compiler command and version, flags, platform, Python ABI: see
``compile.Toolchain.key``), so a cached extension is never used where it was not
built. An entry is a small JSON file holding the module text, its sha256, the
warnings raised while generating it (so a cached build says them again) and, for the
C backend, the compiled extension (base64) and its sha256; it is written to a
temporary file and renamed, and an entry that does not read back exactly (truncated,
edited, another format) is ignored, removed and regenerated. The folder is
``platformdirs.user_cache_dir("hatch-kinmodels")``, or ``$HATCH_KINMODELS_CACHE_DIR``
when set; never the project root, which would ship in the sdist.
"""

from __future__ import annotations

import base64
import binascii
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


def cache_key(
    spec: dict[str, Any],
    inputs: tuple[tuple[str, str], ...],
    build: dict[str, Any] | None = None,
) -> str:
    """The sha256 naming the module generated from ``spec`` and ``inputs`` (path, sha256),
    and compiled by the toolchain ``build`` (``Toolchain.key()``) when given."""
    payload: dict[str, Any] = {
        "format": ENTRY_FORMAT,
        "generator": generator_fingerprint(),
        "inputs": [list(item) for item in inputs],
        "spec": spec,
        "sympy": sympy_version(),
    }
    if build is not None:
        payload["build"] = build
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
        entry = self.get_build(key)
        return None if entry is None else entry[:2]

    def get_build(self, key: str) -> tuple[str, tuple[str, ...], bytes | None] | None:
        """(module text, warnings, compiled extension or None), or None."""
        path = self._path(key)
        try:
            entry = json.loads(path.read_bytes())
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


def default_cache() -> Cache:
    """The user's cache (``$HATCH_KINMODELS_CACHE_DIR`` or platformdirs' user cache dir)."""
    folder = os.environ.get(CACHE_ENV)
    if not folder:
        from platformdirs import user_cache_dir

        folder = user_cache_dir("hatch-kinmodels", appauthor=False)
    return Cache(Path(folder) / "modules")
