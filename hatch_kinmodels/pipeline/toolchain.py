"""Compiling the C extension of a ``backend = "c"`` robot: compiler, flags, ABI, wheel tag.

The compiler is the one the platform provides: ``$CC`` when set (its words are kept,
e.g. ``CC="ccache gcc"``), else the program Python's ``sysconfig`` names as ``CC``
(without the flags Python itself was built with), else ``cc``. None found: one
:class:`CompilerError` line saying what to install. Windows (MSVC) is not supported yet.

The flags are fixed (:data:`FLAGS`, documented in the README): ``-O2`` (see the README
for the -O1/-O2 measurements), ``-std=c99``, position-independent, no
``-march=native`` (the extension must run on any machine of the platform),
``-ffp-contract=off`` (no fused multiply-add, so the numbers do not depend on the
machine), no ``-ffast-math``, ``-fno-math-errno`` (sqrt inlined; no value changes),
hidden symbols but the module's init function, warnings on (a warning on generated
code is a bug: it is passed on as a KinModelsWarning), stripped, and on ELF platforms
no build id. The source is compiled in a temporary folder under a fixed relative file
name, so two builds of the same source with the same compiler give the same bytes.

The extension uses NumPy's C API (:data:`NUMPY_DEFINES`), compiled against the headers
of the numpy in the build environment (``numpy.get_include()``), which must be NumPy >= 2
(a wheel build's ``dependencies()`` asks for it; an older one is one CompilerError line):
an extension compiled against NumPy 1's headers does not import on NumPy 2, one compiled
against NumPy 2's with ``NPY_TARGET_VERSION`` = 1.24 imports on every NumPy from 1.24 on,
what the plugin itself requires.

Python >= 3.11 compiles against the stable ABI (``Py_LIMITED_API`` = 3.11; NumPy's
headers support it): one ``.abi3.so`` and a ``cp311-abi3-<platform>`` wheel for every
later Python. Python 3.10 compiles against its own API (``cp310-cp310-<platform>``).
The cache keys on :meth:`Toolchain.key`: the compiler's command and ``--version`` text,
its target, the flags, the platform, the ABI, and numpy's version and the sha256 of its
headers (never their folder's path).
"""

from __future__ import annotations

import hashlib
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import warnings
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from ..errors import KinModelsError, KinModelsWarning

__all__ = ["FLAGS", "CompilerError", "Toolchain", "compile_extension", "find_toolchain"]

CC_ENV = "CC"
LIMITED_API = 0x030B0000
"""The stable ABI version an extension is compiled against on Python >= 3.11."""

FLAGS: tuple[str, ...] = (
    "-O2",
    "-std=c99",
    "-fPIC",
    "-shared",
    "-pthread",
    "-ffp-contract=off",
    "-fno-math-errno",
    "-fvisibility=hidden",
    "-DNDEBUG",
    "-Wall",
    "-Wextra",
)
"""Compile flags of every extension, on every platform."""

NUMPY_DEFINES: tuple[str, ...] = (
    "-DNPY_NO_DEPRECATED_API=NPY_1_7_API_VERSION",
    "-DNPY_TARGET_VERSION=NPY_1_24_API_VERSION",
)
"""NumPy's C API without its deprecated parts, for every NumPy from 1.24 on at run time."""

NUMPY_MIN_HEADERS = 2
"""The oldest NumPy major version whose headers an extension is compiled against."""

ELF_FLAGS: tuple[str, ...] = ("-s", "-Wl,--build-id=none")
"""Linux and other ELF platforms: stripped, no build id."""

DARWIN_FLAGS: tuple[str, ...] = ("-undefined", "dynamic_lookup", "-Wl,-S,-x")
"""macOS: Python's symbols resolved at load time, local symbols stripped."""

INSTALL_HINT = (
    "install one (Debian/Ubuntu: apt install gcc; Fedora: dnf install gcc; macOS: "
    "xcode-select --install; or from PyPI: pip install ziglang, then "
    'CC="/that/python -m ziglang cc"), set CC to it, or use backend = "python"'
)


class CompilerError(KinModelsError):
    """No usable C compiler, or the compiler refused the generated extension."""


@dataclass(frozen=True)
class Toolchain:
    """A C compiler, the flags and the Python ABI an extension is built for.

    ``command`` runs the compiler; ``version`` is the first line of its ``--version``
    and ``version_sha256`` the hash of all of it; ``target`` its ``-dumpmachine``;
    ``limited_api`` the stable ABI version (None: this Python's own ABI); ``suffix``
    the extension's file suffix; ``include`` Python's header folder; ``numpy`` the
    version of the numpy whose headers are in ``numpy_include``, ``numpy_sha256`` the
    hash of those headers (names and bytes).
    """

    command: tuple[str, ...]
    version: str
    version_sha256: str
    target: str
    flags: tuple[str, ...]
    limited_api: int | None
    suffix: str
    include: str
    platform: str
    numpy: str
    numpy_include: str
    numpy_sha256: str

    @property
    def abi(self) -> str:
        """``abi3`` (stable ABI) or this Python's ABI tag, e.g. ``cp310``."""
        return "abi3" if self.limited_api is not None else sys.implementation.cache_tag

    def key(self) -> dict[str, Any]:
        """What the cache keys an extension on: compiler, flags, platform, Python ABI,
        numpy's headers (version and hash; not their folder)."""
        return {
            "abi": self.abi,
            "command": list(self.command),
            "flags": list(self.flags),
            "limited_api": self.limited_api,
            "numpy": self.numpy,
            "numpy_sha256": self.numpy_sha256,
            "platform": self.platform,
            "python": sys.implementation.cache_tag if self.limited_api is None else "",
            "suffix": self.suffix,
            "target": self.target,
            "version_sha256": self.version_sha256,
        }

    def manifest(self) -> dict[str, Any]:
        """What the manifest records of the build: compiler, flags, ABI, numpy's headers."""
        return {
            "abi": self.abi,
            "compiler": self.version,
            "flags": list(self.flags),
            "numpy": self.numpy,
            "target": self.target,
        }

    def arguments(self, source: str, output: str) -> list[str]:
        """The compiler's command line for ``source`` -> ``output`` (names relative; the
        header folders are absolute, and reach no binary)."""
        defines = [] if self.limited_api is None else [f"-DPy_LIMITED_API=0x{self.limited_api:08X}"]
        includes = [f"-I{self.include}", f"-I{self.numpy_include}"]
        return [*self.command, *self.flags, *defines, *includes, "-o", output, source]


def _platform_flags() -> tuple[str, ...]:
    return DARWIN_FLAGS if sys.platform == "darwin" else ELF_FLAGS


def _compiler_command(env: dict[str, str]) -> tuple[list[str], str]:
    """The compiler's words and how it was chosen (for messages)."""
    given = env.get(CC_ENV, "").strip()
    if given:
        return shlex.split(given), f"{CC_ENV}={given!r}"
    configured = sysconfig.get_config_var("CC") or ""
    words = shlex.split(configured)
    if words and shutil.which(words[0]) is not None:
        return [words[0]], f"{words[0]} (Python's sysconfig CC)"
    return ["cc"], f"cc{f' (sysconfig CC {words[0]!r} not found)' if words else ''}"


def _run(command: list[str], timeout: float = 60.0) -> str:
    done = subprocess.run(
        command, capture_output=True, text=True, timeout=timeout, check=True, errors="replace"
    )
    return done.stdout


def _numpy_headers() -> tuple[str, str]:
    """The version of the numpy in this environment and its header folder."""
    import numpy

    return numpy.__version__, numpy.get_include()


def _headers_sha256(include: str) -> str:
    """The sha256 of the headers under ``include`` (relative names and bytes, sorted)."""
    digest = hashlib.sha256()
    root = Path(include)
    for path in sorted(root.rglob("*.h")):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()


def _numpy_for_headers() -> tuple[str, str, str]:
    """(version, header folder, headers' sha256) of this environment's numpy; a
    CompilerError line when it is older than NumPy 2."""
    version, include = _numpy_headers()
    major = re.match(r"\d+", version)
    if major is None or int(major.group()) < NUMPY_MIN_HEADERS:
        raise CompilerError(
            f'backend = "c" compiles against the headers of NumPy >= {NUMPY_MIN_HEADERS} (an '
            "extension compiled against NumPy 1's does not import on NumPy 2; one compiled "
            f"against NumPy 2's runs on NumPy >= 1.24), and the build environment has numpy "
            f"{version}; install numpy>={NUMPY_MIN_HEADERS} there (a wheel build's "
            'environment gets it by itself) or use backend = "python"'
        )
    return version, include, _headers_sha256(include)


@lru_cache(maxsize=8)
def _find_toolchain(cc: str | None) -> Toolchain:
    env = {CC_ENV: cc} if cc is not None else {}
    if sys.platform == "win32":
        raise CompilerError(
            'backend = "c" is not supported on Windows yet (MSVC); use backend = "python"'
        )
    command, chosen = _compiler_command(env)
    if not command or shutil.which(command[0]) is None:
        raise CompilerError(
            f'backend = "c" needs a C compiler, and none was found ({chosen}: no such '
            f"program); {INSTALL_HINT}"
        )
    try:
        version_text = _run([*command, "--version"])
        target = _run([*command, "-dumpmachine"]).strip()
    except (OSError, subprocess.SubprocessError) as exc:
        raise CompilerError(
            f'backend = "c": the C compiler {chosen} does not run ({exc}); {INSTALL_HINT}'
        ) from None
    numpy_version, numpy_include, numpy_sha256 = _numpy_for_headers()
    limited = LIMITED_API if sys.version_info >= (3, 11) else None
    suffix = ".abi3.so" if limited is not None else str(sysconfig.get_config_var("EXT_SUFFIX"))
    return Toolchain(
        command=tuple(command),
        version=(version_text.strip().splitlines() or [command[0]])[0],
        version_sha256=hashlib.sha256(version_text.encode()).hexdigest(),
        target=target,
        flags=FLAGS + NUMPY_DEFINES + _platform_flags(),
        limited_api=limited,
        suffix=suffix,
        include=sysconfig.get_paths()["include"],
        platform=sysconfig.get_platform(),
        numpy=numpy_version,
        numpy_include=numpy_include,
        numpy_sha256=numpy_sha256,
    )


def find_toolchain() -> Toolchain:
    """The toolchain of this machine and Python (CompilerError, one line, when none)."""
    return _find_toolchain(os.environ.get(CC_ENV))


def compile_extension(toolchain: Toolchain, name: str, source: str) -> bytes:
    """The compiled extension module ``name`` of C ``source`` (its bytes).

    Compiled in a temporary folder under fixed relative names (no absolute path or
    time reaches the binary). A failure is a CompilerError naming the first error;
    compiler output on success (a warning) is a KinModelsWarning: both are bugs of
    the generator, to be reported.
    """
    with tempfile.TemporaryDirectory(prefix="hatch-kinmodels-cc-") as folder:
        src, out = f"{name}.c", f"{name}{toolchain.suffix}"
        Path(folder, src).write_text(source, encoding="utf-8")
        try:
            done = subprocess.run(
                toolchain.arguments(src, out),
                cwd=folder,
                capture_output=True,
                text=True,
                errors="replace",
                check=False,
            )
        except OSError as exc:
            raise CompilerError(
                f"the C compiler {toolchain.command[0]} does not run ({exc}); {INSTALL_HINT}"
            ) from None
        messages = [line for line in done.stderr.splitlines() if line.strip()]
        if done.returncode != 0:
            first = next((m for m in messages if "error" in m), messages[0] if messages else "")
            raise CompilerError(
                f"the C compiler {toolchain.command[0]} failed on extension {name} (exit "
                f"{done.returncode}): {first.strip()}; please report it"
            )
        if messages:
            first = next((m for m in messages if "warning" in m), messages[0])
            warnings.warn(
                f"the C compiler {toolchain.command[0]} warned on extension {name}: "
                f"{first.strip()} (please report it)",
                KinModelsWarning,
                stacklevel=2,
            )
        return Path(folder, out).read_bytes()


def wheel_tag(toolchain: Toolchain, macos_max_compat: bool = False) -> str:
    """The wheel tag of extensions built by ``toolchain``: ``cp311-abi3-<platform>`` or
    this Python's ``cp310-cp310-<platform>`` (the platform as hatchling infers it)."""
    from packaging.tags import sys_tags

    tag = next(
        t for t in sys_tags() if "manylinux" not in t.platform and "musllinux" not in t.platform
    )
    platform = tag.platform
    if sys.platform == "darwin":
        from hatchling.builders.macos import process_macos_plat_tag

        platform = process_macos_plat_tag(platform, compat=macos_max_compat)
    if toolchain.limited_api is not None:
        major, minor = toolchain.limited_api >> 24, (toolchain.limited_api >> 16) & 0xFF
        return f"cp{major}{minor}-abi3-{platform}"
    return f"{tag.interpreter}-{tag.abi}-{platform}"
