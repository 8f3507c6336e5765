# Publishing is one tag away: pushing a tag vX.Y.Z (the version in meson.build,
# the project's only version number) builds the sdist and every wheel, tests each
# wheel, and uploads them all to PyPI through trusted publishing. A manual run
# (workflow_dispatch) builds and tests without uploading.
name: release

on:
  push:
    tags: ["v*"]
  workflow_dispatch:

permissions:
  contents: read

jobs:
  version:
    name: the tag names meson.build's version
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - name: compare
        if: startsWith(github.ref, 'refs/tags/')
        run: |
          version="$(sed -n "s/^  version: '\(.*\)',$/\1/p" meson.build)"
          if [ "v$version" != "$GITHUB_REF_NAME" ]; then
            echo "tag $GITHUB_REF_NAME does not match meson.build's version $version" >&2
            exit 1
          fi

  sdist:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.12"
      - run: python -m pip install build
      - run: python -m build --sdist
      - uses: actions/upload-artifact@v4
        with:
          name: sdist
          path: dist/*.tar.gz

  wheels:
    name: wheels (${{ matrix.os }}, ${{ matrix.arch }})
    runs-on: ${{ matrix.os }}
    strategy:
      fail-fast: false
      matrix:
        include:
          - { os: ubuntu-latest, arch: x86_64 }
          - { os: ubuntu-24.04-arm, arch: aarch64 }
          - { os: macos-13, arch: x86_64 }
          - { os: macos-14, arch: arm64 }
          - { os: windows-latest, arch: AMD64 }
    steps:
      - uses: actions/checkout@v4
      # The configuration is [tool.cibuildwheel] in pyproject.toml; each runner
      # builds its own architecture natively, so every wheel's tests run.
      - uses: pypa/cibuildwheel@v4.4.0
        env:
          CIBW_ARCHS: ${{ matrix.arch }}
      - uses: actions/upload-artifact@v4
        with:
          name: wheels-${{ matrix.os }}-${{ matrix.arch }}
          path: wheelhouse/*.whl

  publish:
    needs: [version, sdist, wheels]
    if: startsWith(github.ref, 'refs/tags/')
    runs-on: ubuntu-latest
    environment: pypi
    permissions:
      id-token: write  # trusted publishing: no token is stored
    steps:
      - uses: actions/download-artifact@v4
        with:
          path: dist
          merge-multiple: true
      - uses: pypa/gh-action-pypi-publish@release/v1
