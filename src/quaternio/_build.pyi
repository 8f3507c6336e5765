# What _build.py (generated at build time from _build.py.in by meson.build) holds,
# for type checkers reading the source tree.
COMPILER: str
COMPILER_VERSION: str
CPU_FAMILY: str
