"""Editable installs: the files that make generated models importable from ``pip install -e``.

In an editable install hatchling puts the project's packages on ``sys.path`` from the
source tree, while force-included files land in site-packages, where the source-tree
package shadows them. So an editable wheel gets, instead of ``<output>/...``:

- ``_kinmodels_<dist>/models/``: the generated modules (and the compiled extensions of
  ``backend = "c"`` robots, which their modules load from beside them), manifest and
  ``__init__.py``;
- ``_kinmodels_<dist>/__init__.py``: a small import hook (stdlib only) that serves the
  dotted names ``<output>`` and ``<output>.<robot>`` from that folder, ahead of the
  source tree, and warns once per module (``StaleModelWarning``) when a description it
  was generated from changed since the install;
- ``_kinmodels_<dist>/_editable.json``: module names, the absolute paths and sha256 of
  their inputs, and the command that regenerates them;
- ``_kinmodels_<dist>.pth``: ``import _kinmodels_<dist>`` at interpreter start.

Absolute paths appear only here, in editable wheels, which never leave the machine.
"""

from __future__ import annotations

import json
import re
from typing import Any

FINDER = "editable_finder.py"
"""The import hook's source, a real module of this package (linted and tested as code)."""


def finder_source() -> str:
    """The text of ``_kinmodels_<dist>/__init__.py``: ``editable_finder.py`` verbatim."""
    from importlib import resources

    return resources.files(__package__).joinpath(FINDER).read_text(encoding="utf-8")


def support_name(distribution: str) -> str:
    """The private top-level package of an editable install of ``distribution``."""
    return "_kinmodels_" + re.sub(r"[^0-9A-Za-z]+", "_", distribution).lower()


def editable_files(
    *,
    distribution: str,
    package: str,
    files: dict[str, str | bytes],
    inputs: dict[str, list[tuple[str, str]]],
    init: bool,
    source_dirs: list[str],
    regenerate: str,
) -> dict[str, str | bytes]:
    """Wheel path -> text (bytes: a compiled extension) of every file of the editable
    support (see the module docstring).

    ``package`` is the dotted output package, ``files`` the output folder's files
    (name -> text), ``inputs`` robot name -> [(absolute path, sha256)], ``init``
    whether ``files`` holds the package's ``__init__.py`` (else the project has its
    own), ``source_dirs`` folders of the source-tree package to keep on its path.
    """
    name = support_name(distribution)
    config: dict[str, Any] = {
        "init": init,
        "modules": {
            f"{package}.{robot}": {"file": f"{robot}.py", "inputs": [list(i) for i in ins]}
            for robot, ins in sorted(inputs.items())
        },
        "package": package,
        "regenerate": regenerate,
        "source_dirs": source_dirs,
    }
    out: dict[str, str | bytes] = {f"{name}/models/{file}": data for file, data in files.items()}
    out[f"{name}/__init__.py"] = finder_source()
    out[f"{name}/_editable.json"] = json.dumps(config, sort_keys=True, indent=2) + "\n"
    out[f"{name}.pth"] = f"import {name}\n"
    return dict(sorted(out.items()))
