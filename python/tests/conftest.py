"""Shared fixtures: the repository root, and the command line built by the
Rust tests (the README's test command builds it before the Python tests
run), whose output the bindings must reproduce."""

import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
EXAMPLES = os.path.join(ROOT, "examples")


def aux(name: str) -> str:
    return os.path.join(EXAMPLES, "constraints", name)


def blade(name: str) -> str:
    return os.path.join(EXAMPLES, "blades", name)


@pytest.fixture(scope="session")
def cli():
    """Run the `auxblade` binary (AUXBLADE_BIN, else target/debug/auxblade)
    and return its stdout; a missing binary is a failure, not a skip."""
    exe = os.environ.get("AUXBLADE_BIN") or os.path.join(ROOT, "target", "debug", "auxblade")
    if not os.path.exists(exe):
        pytest.fail(f"the auxblade binary is missing at {exe}: run `cargo build -p auxblade-cli` (scripts/test does)")

    def run(*args: str, json_out: bool = False):
        p = subprocess.run([exe, *args], cwd=ROOT, capture_output=True, text=True)
        if p.returncode != 0:
            raise AssertionError(f"auxblade {' '.join(args)} exited {p.returncode}:\n{p.stderr}")
        return json.loads(p.stdout) if json_out else p.stdout

    return run


@pytest.fixture(scope="session")
def cli_fails():
    """Run the `auxblade` binary on bad input: it must exit 1; its stderr."""
    exe = os.environ.get("AUXBLADE_BIN") or os.path.join(ROOT, "target", "debug", "auxblade")

    def run(*args: str):
        p = subprocess.run([exe, *args], cwd=ROOT, capture_output=True, text=True)
        assert p.returncode == 1, f"auxblade {' '.join(args)} exited {p.returncode}:\n{p.stderr}"
        return p.stderr

    return run


sys.path.insert(0, os.path.join(ROOT, "examples", "python"))
