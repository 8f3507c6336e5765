py.install_sources(
  '__init__.py',
  '__main__.py',
  '_algebra.py',
  '_config.py',
  '_cpu.pyi',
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
  '_gufuncs.py',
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

configure_file(
  input: '_build.py.in',
  output: '_build.py',
  configuration: {
    'COMPILER': cpp.get_id(),
    'COMPILER_VERSION': cpp.version(),
    'CPU_FAMILY': host_machine.cpu_family(),
  },
  install_dir: py.get_install_dir() / 'quaternio',
)
# The NumPy C API of 2.0, in every translation unit alike.
core_args = ['-DNPY_NO_DEPRECATED_API=NPY_2_0_API_VERSION', '-DNPY_TARGET_VERSION=NPY_2_0_API_VERSION']
# One table of NumPy's C API for all files; module.cpp imports it, the rest use it.
core_args += ['-DPY_ARRAY_UNIQUE_SYMBOL=quaternio_ARRAY_API', '-DNO_IMPORT_ARRAY']
# errno is never read, and without it sqrt is one instruction the vectorizer can use.
# -ffp-contract=off: no fused multiply-add, whatever the compiler's default, so
# the gufunc loops and the single-item paths give the same bits on every machine.
core_args += cpp.get_supported_arguments('-fno-math-errno', '-ffp-contract=off')

core_sources = files(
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
)

# CPU dispatch: the core is compiled once per instruction-set target, each into
# an extension module of its own (_gufuncs_baseline, _gufuncs_x86_64_v3, ...),
# and _gufuncs.py imports the best one the CPU runs (QUATERNIO_CPU_TARGET
# forces a lower one). Separate modules, each linked with hidden symbols, so
# that no inline function compiled for one target can stand in for another's
# copy (the linker would keep one of them). The baseline is what the compiler
# targets by default: SSE2 on x86-64, NEON (ASIMD) on arm64. The wider x86-64
# levels need a compiler that takes GCC's options; the option cpu_dispatch lists
# them (-Dcpu_dispatch= builds the baseline alone).
targets = [['baseline', []]]
if host_machine.cpu_family() == 'x86_64' and cpp.get_argument_syntax() == 'gcc'
  foreach level : get_option('cpu_dispatch')
    # -mno-fma: GCC's vectorizer fuses a product and an alternating add and
    # subtract into one vfmaddsub even under -ffp-contract=off (GCC 12), which
    # changes the last bit of rotate's matrix products; without the instruction
    # every target gives the baseline's bits. fma() calls stay correctly rounded
    # (the C library's, which uses the instruction where the CPU has it).
    # -mprefer-vector-width=128: the compiler's own vectorization of the
    # one-item loops stays at the baseline's width, which measured faster than
    # 256 bits (mul, conj: 2x slower at 256 on the development machine, an AMD
    # Zen 1 that splits 256-bit operations in two); the lane types of
    # kernels/lanes.hpp set their own width.
    flags = ['-march=' + level, '-mno-fma', '-mprefer-vector-width=128']
    if cpp.has_multi_arguments(flags)
      targets += [[level, flags]]
    endif
  endforeach
endif
target_names = []
foreach target : targets
  target_names += target[0]
endforeach

# Which of the builds this CPU runs (_gufuncs.py asks before it imports one).
py.extension_module(
  '_cpu',
  '_core/cpu.cpp',
  cpp_args: core_args + ['-DQIO_COMPILED_TARGETS="' + ','.join(target_names) + '"'],
  gnu_symbol_visibility: 'hidden',
  install: true,
  subdir: 'quaternio',
)

foreach target : targets
  module = '_gufuncs_' + target[0].replace('-', '_')
  defines = ['-DQIO_MODULE=' + module, '-DQIO_TARGET_NAME="' + target[0] + '"']
  # The entry point and its CPU check, compiled for the baseline in every module.
  entry = static_library(
    module + '_entry',
    '_core/entry.cpp',
    cpp_args: core_args + defines,
    dependencies: [numpy_dep, py.dependency()],
    gnu_symbol_visibility: 'hidden',
    pic: true,
  )
  py.extension_module(
    module,
    core_sources,
    cpp_args: core_args + defines + target[1],
    link_whole: entry,
    dependencies: numpy_dep,
    gnu_symbol_visibility: 'hidden',
    install: true,
    subdir: 'quaternio',
  )
endforeach

# The model `quaternio render` draws when it is given none (made by data/make_airplane.py).
py.install_sources('data/airplane.npz', subdir: 'quaternio/data')
