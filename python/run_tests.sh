#!/usr/bin/env bash
# The Python package's tests, from a clean checkout: a virtual environment of their own
# (target/python-venv), the packages they need installed by name from PyPI, the package
# built into it from this checkout (maturin's debug build: a test profile build of a library
# is a test harness, which Python cannot load), then pytest, comparing against the `exo`
# binary that `cargo test --workspace` builds. It is built here the same way, so that after
# CI's test run nothing is compiled again: `cargo build --bin exo` resolves the dependencies'
# features without the workspace's dev-dependencies and recompiled them (4 min 41 s of CI).
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/python-venv
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check \
    "maturin>=1.9,<2" numpy pytest "dask[distributed]" matplotlib mypy
cargo test --workspace --locked --no-run
VIRTUAL_ENV="$PWD/$venv" PATH="$PWD/$venv/bin:$PATH" \
    maturin develop --locked --quiet --manifest-path python/Cargo.toml
EXO="$PWD/target/debug/exo" "$venv/bin/python" -m pytest -q python/tests "$@"
# The stubs against the built module, and the package's own annotations against the stubs.
export MYPY_CACHE_DIR="$PWD/target/mypy-cache"
"$venv/bin/python" -m mypy.stubtest --mypy-config-file python/pyproject.toml exo_dynamics._native
"$venv/bin/python" -m mypy --config-file python/pyproject.toml python/exo_dynamics
