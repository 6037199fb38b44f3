"""The build stage: specs to generated files, and the hatchling hook that ships them.

``pipeline`` generates robots (cache, parallel processes), ``output`` makes the output
folder's files, ``cache`` keeps generated modules, ``verify`` checks them against
MuJoCo or closed forms, ``editable`` (with ``editable_finder``) serves them to
editable installs, and ``plugin`` is the build hook itself.
"""
