# The version, for type checkers reading the source tree: _version.py itself is
# generated at build time from _version.py.in (meson.build).
__version__: str
