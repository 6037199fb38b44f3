"""The hatchling build hook ``kinmodels`` (``plugin``) and the editable installs' import
hook (``editable``, which pastes ``editable_finder.py``), as scikit-build-core's ``hatch/``."""
