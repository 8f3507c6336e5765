py.install_sources(
  '__init__.py',
  '__main__.py',
  '_algebra.py',
  '_batch.py',
  '_cli.py',
  '_conversions.py',
  '_docstrings.py',
  '_dual_quaternion.py',
  '_errors.py',
  '_estimation.py',
  '_euler.py',
  '_explain.py',
  '_files.py',
  '_interpolation.py',
  '_keyframes.py',
  '_kinematics.py',
  '_notation.py',
  '_quaternion.py',
  '_render.py',
  '_rotation.py',
  '_symmetry.py',
  '_typing.py',
  '_validation.py',
  'dual.py',
  '_gufuncs.pyi',
  'py.typed',
  subdir: 'quaternio',
)

configure_file(
  input: '_version.py.in',
  output: '_version.py',
  configuration: {'VERSION': meson.project_version()},
  install_dir: py.get_install_dir() / 'quaternio',
)

cpp = meson.get_compiler('cpp')
# The NumPy C API of 2.0, in every translation unit alike.
core_args = ['-DNPY_NO_DEPRECATED_API=NPY_2_0_API_VERSION', '-DNPY_TARGET_VERSION=NPY_2_0_API_VERSION']
# One table of NumPy's C API for all files; module.cpp imports it, the rest use it.
core_args += ['-DPY_ARRAY_UNIQUE_SYMBOL=quaternio_ARRAY_API', '-DNO_IMPORT_ARRAY']
# errno is never read, and without it sqrt is one instruction the vectorizer can use.
# -ffp-contract=off: no fused multiply-add, whatever the compiler's default, so
# the gufunc loops and the single-item paths give the same bits on every machine.
core_args += cpp.get_supported_arguments('-fno-math-errno', '-ffp-contract=off')

py.extension_module(
  '_gufuncs',
  '_core/module.cpp',
  '_core/algebra.cpp',
  '_core/rotation.cpp',
  '_core/conversions.cpp',
  '_core/euler.cpp',
  '_core/interpolation.cpp',
  '_core/kinematics.cpp',
  '_core/keyframes.cpp',
  '_core/estimation.cpp',
  '_core/symmetry.cpp',
  '_core/dual.cpp',
  '_core/testing.cpp',
  '_core/quaternion_type.cpp',
  '_core/dual_quaternion_type.cpp',
  cpp_args: core_args,
  dependencies: numpy_dep,
  install: true,
  subdir: 'quaternio',
)

# The model `quaternio render` draws when it is given none (made by data/make_airplane.py).
py.install_sources('data/airplane.npz', subdir: 'quaternio/data')
