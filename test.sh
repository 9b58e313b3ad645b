#!/usr/bin/env bash
# The test suite, Rust and Python: `cargo test`, then the Python package built as a wheel,
# installed into a fresh virtual environment with its test dependencies, and `pytest python/tests`
# (which compares with the `lacs` binary and runs examples/python/quickstart.py headless).
# PYTHON picks the interpreter (3.9 or newer, default python3).
set -euo pipefail
cd "$(dirname "$0")"
# (the tests build target/release/lacs, the binary the Python tests compare with, with the
# workspace's features; `cargo build -p lacs-cli` alone would rebuild its dependencies)
cargo test --workspace --release --locked
venv=target/python-test-venv
rm -rf "$venv" target/wheels
"${PYTHON:-python3}" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip wheel --quiet --no-deps --wheel-dir target/wheels ./python
"$venv/bin/python" -m pip install --quiet target/wheels/lacs-*.whl pytest numpy scipy "dask[distributed]" matplotlib pandas
LACS_CLI="$PWD/target/release/lacs" "$venv/bin/python" -m pytest -q python/tests
