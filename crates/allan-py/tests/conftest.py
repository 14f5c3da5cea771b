"""Shared fixtures: the repository, its sample data and the CLI binary the tests compare with."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
SAMPLES = ROOT / "sample_data"
BAGS = ROOT / "tests" / "data" / "bags"


def cli_binary() -> pathlib.Path:
    """The `allan-studio` binary (ALLAN_STUDIO_BIN, else the release build of the workspace)."""
    path = pathlib.Path(os.environ.get("ALLAN_STUDIO_BIN", ROOT / "target" / "release" / "allan-studio"))
    if not path.is_file():
        pytest.fail(f"{path}: build it first (cargo build --release) or set ALLAN_STUDIO_BIN")
    return path


def cli_json(*args: str) -> dict:
    """The JSON document `allan-studio ARGS --format json` writes."""
    out = subprocess.run(
        [str(cli_binary()), *args, "--format", "json"], capture_output=True, text=True, check=False
    )
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def cli_text(*args: str) -> str:
    out = subprocess.run([str(cli_binary()), *args], capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    return out.stdout
