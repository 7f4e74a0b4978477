"""`scripts/demo_figures.py`, which prints the README's demo figures from a run's PLY frames,
on two hand-made frames whose answer is known."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "scripts" / "demo_figures.py"

FIELDS = [
    ("x", "<f4"), ("y", "<f4"), ("z", "<f4"),
    ("vx", "<f4"), ("vy", "<f4"), ("vz", "<f4"),
    ("density", "<f4"), ("pressure", "<f4"), ("eroded_depth", "<f4"),
    ("phase", "u1"), ("id", "<u4"),
]
PLY_TYPE = {"<f4": "float", "u1": "uchar", "<u4": "uint"}


def write_ply(path: Path, rows: list[tuple[int, int, tuple[float, float, float]]]) -> None:
    """Writes (id, phase, position) rows as `spherode run` writes its particle frames."""
    table = np.zeros(len(rows), dtype=np.dtype(FIELDS))
    for k, (ident, phase, (x, y, z)) in enumerate(rows):
        table[k]["x"], table[k]["y"], table[k]["z"] = x, y, z
        table[k]["phase"], table[k]["id"] = phase, ident
    header = ["ply", "format binary_little_endian 1.0", f"element vertex {len(rows)}"]
    header += [f"property {PLY_TYPE[t]} {name}" for name, t in FIELDS]
    header += ["end_header"]
    path.write_bytes(("\n".join(header) + "\n").encode("ascii") + table.tobytes())


#: Spot's particles in the first frame: id → position (legs below 9 cm, head in the front
#: 2.6 cm from x = 0.60, back above 15 cm behind x = 0.8 m).
SPOT = {
    0: (0.60, 0.05, 0.1),  # legs and head
    1: (0.70, 0.05, 0.1),  # legs
    2: (0.70, 0.05, 0.2),  # legs
    3: (0.61, 0.12, 0.1),  # head
    4: (0.85, 0.20, 0.1),  # back
    5: (0.85, 0.16, 0.2),  # back
    6: (0.75, 0.12, 0.1),
    7: (0.75, 0.13, 0.2),
    8: (0.80, 0.10, 0.1),
    9: (0.88, 0.10, 0.2),
}


def run_script(folder: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(SCRIPT), str(folder)], capture_output=True, text=True
    )


def test_it_counts_what_the_wave_wore_away_by_part_and_where_it_went(tmp_path: Path) -> None:
    frames = tmp_path / "particles"
    frames.mkdir()
    water, wall = (100, 0, (0.3, 0.05, 0.1)), (101, 3, (0.0, -0.01, 0.0))
    write_ply(frames / "frame_00000.ply", [water, wall] + [(i, 1, x) for i, x in SPOT.items()])
    end = {i: (1, x) for i, x in SPOT.items()}
    end[0] = (2, (0.9, 0.03, 0.1))  # in suspension, near the bed
    end[1] = (1, (0.95, 0.005, 0.1))  # deposited on the floor
    end[4] = (2, (1.0, 0.10, 0.1))  # in suspension, higher up
    # The last frame lists the particles in another order: they are followed by id.
    rows = [(i, *end[i]) for i in sorted(end, reverse=True)] + [wall, water]
    write_ply(frames / "frame_00045.ply", rows)
    done = run_script(tmp_path)
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert "Spot: 10 particles, worn away 3 (30.0 %)" in out
    assert "legs (below 9 cm): 2 of 3 (67 %)" in out
    assert "head (her front 2.6 cm): 1 of 2 (50 %)" in out
    assert "back (above 15 cm, behind x = 0.8 m): 1 of 2 (50 %)" in out
    assert "deposited again: 1 (on the floor 1, elsewhere 0), mean x 0.95 m" in out
    assert "Spot's centre x 0.74 m" in out
    assert "in suspension: 2, within 5 cm of the bed 1" in out


def test_a_folder_without_frames_is_refused_by_name(tmp_path: Path) -> None:
    done = run_script(tmp_path)
    assert done.returncode == 1
    assert f"{tmp_path}/particles: fewer than two PLY frames" in done.stderr


def test_a_truncated_frame_is_refused_by_name(tmp_path: Path) -> None:
    frames = tmp_path / "particles"
    frames.mkdir()
    rows = [(i, 1, x) for i, x in SPOT.items()]
    write_ply(frames / "frame_00000.ply", rows)
    write_ply(frames / "frame_00001.ply", rows)
    last = frames / "frame_00001.ply"
    last.write_bytes(last.read_bytes()[:-10])
    done = run_script(tmp_path)
    assert done.returncode == 1
    assert f"{last}: 10 vertices announced, fewer stored" in done.stderr
