project(
  'quaternio',
  'cpp',
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>=1.4.0',
  default_options: ['buildtype=release', 'b_ndebug=if-release', 'cpp_std=c++17', 'warning_level=2'],
)

py = import('python').find_installation(pure: false)
numpy_dep = dependency('numpy')

subdir('src/quaternio')
