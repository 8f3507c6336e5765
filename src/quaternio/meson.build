py.install_sources(
  '__init__.py',
  '_functions.py',
  '_notation.py',
  '_quaternion.py',
  '_validation.py',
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
# -fno-trapping-math lets the compiler turn the kernels' branches into selects
# (normalize and inv run in about 40% of the time). The kernels are written for
# it: their comparisons read bits, so none can signal on NaN, and no division can
# be evaluated early by a zero divisor (see is_zero and guarded_quotient in
# kernels.hpp); the tests check the IEEE flags of every function.
# -ffp-contract=off: no fused multiply-add, whatever the compiler's default, so
# the gufunc loops and the single-item paths give the same bits on every machine.
core_args += cpp.get_supported_arguments('-fno-math-errno', '-fno-trapping-math', '-ffp-contract=off')

py.extension_module(
  '_gufuncs',
  '_core/module.cpp',
  '_core/algebra.cpp',
  '_core/rotation.cpp',
  '_core/conversions.cpp',
  '_core/quaternion_type.cpp',
  cpp_args: core_args,
  dependencies: numpy_dep,
  install: true,
  subdir: 'quaternio',
)
