"""Shared fixtures: the repository, the CLI binary, small pipelines, a PLY reader."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import spherode

REPO = Path(__file__).resolve().parents[2]
BUNNY = REPO / "assets" / "bunny.obj"
DAM_BREAK = REPO / "pipelines" / "dam_break.ron"

#: A small dam break: 1,800 fluid particles, a few ms per step.
SMALL = {"scene.spacing": 0.00381}


def _target_dir() -> Path:
    return Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `spherode` binary of this checkout (`SPHERODE_CLI`, or the debug build in the
    cargo target folder, built if missing)."""
    env = os.environ.get("SPHERODE_CLI")
    if env:
        return Path(env)
    exe = _target_dir() / "debug" / "spherode"
    if not exe.exists():
        cargo = shutil.which("cargo")
        assert cargo, "no spherode binary and no cargo to build one"
        subprocess.run([cargo, "build", "-q", "-p", "spherode"], cwd=REPO, check=True)
    assert exe.exists(), exe
    return exe


@pytest.fixture
def dam_break() -> spherode.Pipeline:
    """The Martin-Moyce dam break, as shipped."""
    return spherode.Pipeline.load(DAM_BREAK)


def read_ply(path: Path) -> dict:
    """A small reader for the binary little-endian PLY the CLI writes (vertex element only,
    scalar properties)."""
    data = path.read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").splitlines()
    assert header[0] == "ply"
    assert header[1] == "format binary_little_endian 1.0", header[1]
    types = {"float": "<f4", "double": "<f8", "uchar": "u1", "uint": "<u4", "int": "<i4",
             "ushort": "<u2", "short": "<i2", "char": "i1"}
    count, fields = 0, []
    for line in header:
        parts = line.split()
        if parts[:2] == ["element", "vertex"]:
            count = int(parts[2])
        elif parts[0] == "property":
            assert parts[1] != "list", "list properties are not read here"
            fields.append((parts[2], types[parts[1]]))
    rec = np.frombuffer(data, dtype=np.dtype(fields), count=count, offset=end)
    return {name: rec[name].copy() for name, _ in fields}
