"""Loading the compiled extension of a ``backend = "c"`` module (pasted below the mark).

The extension ``_kinmodels_<name>`` lies beside the module (in the wheel, the output
folder or an editable install's folder); it is loaded from that file, whatever the
module's own name or package, and kept out of ``sys.modules``.
"""

import importlib.machinery as _machinery
import importlib.util as _util
import os as _os

# -- pasted into generated modules below this line --


def _load_extension(name):
    """The compiled extension ``name`` from the folder of this module."""
    folder = _os.path.dirname(_os.path.abspath(__file__))
    for suffix in _machinery.EXTENSION_SUFFIXES:
        path = _os.path.join(folder, name + suffix)
        if _os.path.isfile(path):
            loader = _machinery.ExtensionFileLoader(name, path)
            spec = _util.spec_from_file_location(name, path, loader=loader)
            module = _util.module_from_spec(spec)
            loader.exec_module(module)
            return module
    raise ImportError(
        f"the compiled extension {name} of this model is missing from {folder} (or was built "
        "for another Python); rebuild the package that holds it"
    )
