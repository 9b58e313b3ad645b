"""Shared fixtures: the repository root and the `lacs` command-line binary the tests compare with."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    """The repository root."""
    return ROOT


@pytest.fixture(scope="session")
def cli() -> str:
    """Path of the `lacs` binary (``LACS_CLI``, default ``target/release/lacs``; built by ./test.sh)."""
    path = os.environ.get("LACS_CLI", str(ROOT / "target" / "release" / "lacs"))
    if not os.access(path, os.X_OK):
        pytest.fail(f"no lacs binary at {path}: run `cargo build --release` or set LACS_CLI")
    return path


@pytest.fixture(scope="session")
def run_cli(cli):
    """Runs the CLI with arguments; returns stdout (and fails the test on a non-zero exit)."""

    def go(*args, ok_codes=(0,), env=None):
        p = subprocess.run([cli, *map(str, args)], capture_output=True, text=True, env=env)
        assert p.returncode in ok_codes, f"lacs {' '.join(map(str, args))}: {p.returncode}\n{p.stderr}"
        return p.stdout

    return go


def read_json(path) -> dict:
    """A JSON file as a dict."""
    with open(path, encoding="utf-8") as f:
        return json.load(f)
