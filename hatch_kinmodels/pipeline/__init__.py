"""The pipeline stage: validated specs to the files of a build.

``generate`` runs each robot from its spec to module text (cache, parallel processes),
``toolchain`` finds the C compiler and compiles extensions, ``cache`` keeps generated
modules, ``output`` makes the output folder's files and ``atomic`` writes them. The
hatchling hook (``hatch/``) and the command line (``cli/``) are its two doors.
"""
