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

Python >= 3.11 compiles against the stable ABI (``Py_LIMITED_API`` = 3.11, the first
with the buffer protocol in it): one ``.abi3.so`` and a ``cp311-abi3-<platform>``
wheel for every later Python. Python 3.10 compiles against its own API
(``cp310-cp310-<platform>``). The cache keys on :meth:`Toolchain.key`: the compiler's
command and ``--version`` text, its target, the flags, the platform and the ABI.
"""

from __future__ import annotations

import hashlib
import os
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
    the extension's file suffix; ``include`` Python's header folder.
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

    @property
    def abi(self) -> str:
        """``abi3`` (stable ABI) or this Python's ABI tag, e.g. ``cp310``."""
        return "abi3" if self.limited_api is not None else sys.implementation.cache_tag

    def key(self) -> dict[str, Any]:
        """What the cache keys an extension on: compiler, flags, platform, Python ABI."""
        return {
            "abi": self.abi,
            "command": list(self.command),
            "flags": list(self.flags),
            "limited_api": self.limited_api,
            "platform": self.platform,
            "python": sys.implementation.cache_tag if self.limited_api is None else "",
            "suffix": self.suffix,
            "target": self.target,
            "version_sha256": self.version_sha256,
        }

    def manifest(self) -> dict[str, Any]:
        """What the manifest records of the build: compiler, flags, ABI."""
        return {
            "abi": self.abi,
            "compiler": self.version,
            "flags": list(self.flags),
            "target": self.target,
        }

    def arguments(self, source: str, output: str) -> list[str]:
        """The compiler's command line for ``source`` -> ``output`` (names relative)."""
        defines = [] if self.limited_api is None else [f"-DPy_LIMITED_API=0x{self.limited_api:08X}"]
        return [*self.command, *self.flags, *defines, f"-I{self.include}", "-o", output, source]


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
    limited = LIMITED_API if sys.version_info >= (3, 11) else None
    suffix = ".abi3.so" if limited is not None else str(sysconfig.get_config_var("EXT_SUFFIX"))
    return Toolchain(
        command=tuple(command),
        version=(version_text.strip().splitlines() or [command[0]])[0],
        version_sha256=hashlib.sha256(version_text.encode()).hexdigest(),
        target=target,
        flags=FLAGS + _platform_flags(),
        limited_api=limited,
        suffix=suffix,
        include=sysconfig.get_paths()["include"],
        platform=sysconfig.get_platform(),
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
