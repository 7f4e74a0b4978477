#!/usr/bin/env python3
"""The main demo's erosion figures, as the README quotes them, from a run's PLY frames.

    python3 scripts/demo_figures.py out/spot_erosion

Reads the first and last `particles/frame_*.ply` (binary, as `spherode run` writes them with
`export.ply`), follows Spot's particles (phase 1 in the first frame) by id, and prints how many
the wave wore away (no longer solid, or solid again somewhere else: eroded and deposited), in
her legs, head and back, and where what it took ended up. Needs numpy.
"""

import sys
from pathlib import Path

import numpy as np

FLUID, SOLID, SEDIMENT = 0, 1, 2
TYPES = {"float": "<f4", "uchar": "u1", "uint": "<u4", "int": "<i4"}


def load(path):
    """The vertex table of a binary little-endian PLY as a numpy record array."""
    data = path.read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").splitlines()
    if "format binary_little_endian 1.0" not in header:
        sys.exit(f"{path}: not a binary little-endian PLY")
    count, fields = 0, []
    for line in header:
        words = line.split()
        if words[:2] == ["element", "vertex"]:
            count = int(words[2])
        elif words[:1] == ["property"] and count:
            fields.append((words[2], TYPES[words[1]]))
    dtype = np.dtype(fields)
    if len(data) - end < count * dtype.itemsize:
        sys.exit(f"{path}: {count} vertices announced, fewer stored")
    return np.frombuffer(data[end : end + count * dtype.itemsize], dtype=dtype)


def share(worn, part):
    return f"{worn[part].sum()} of {part.sum()} ({100 * worn[part].mean():.0f} %)"


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    frames = sorted((Path(sys.argv[1]) / "particles").glob("frame_*.ply"))
    if len(frames) < 2:
        sys.exit(f"{sys.argv[1]}/particles: fewer than two PLY frames")
    first, last = load(frames[0]), load(frames[-1])
    spot = first[first["phase"] == SOLID]
    slot = {int(i): k for k, i in enumerate(last["id"])}
    end = last[[slot[int(i)] for i in spot["id"]]]
    moved = np.sqrt(sum((end[a] - spot[a]) ** 2 for a in "xyz"))
    worn = (end["phase"] != SOLID) | (moved > 1e-3)
    x, y = spot["x"], spot["y"]
    legs, head, back = y < 0.09, x < x.min() + 0.026, (y > 0.15) & (x > 0.8)
    print(f"Spot: {len(spot)} particles, worn away {worn.sum()} ({100 * worn.mean():.1f} %)")
    print(f"  legs (below 9 cm): {share(worn, legs)}")
    print(f"  head (her front 2.6 cm): {share(worn, head)}")
    print(f"  back (above 15 cm, behind x = 0.8 m): {share(worn, back)}")
    taken = end[worn]
    deposited, suspended = taken[taken["phase"] == SOLID], taken[taken["phase"] == SEDIMENT]
    print(
        f"deposited again: {len(deposited)} (on the floor {(deposited['y'] < 0.02).sum()}, "
        f"elsewhere {(deposited['y'] >= 0.02).sum()}), mean x {deposited['x'].mean():.2f} m; "
        f"Spot's centre x {(x.min() + x.max()) / 2:.2f} m"
    )
    print(
        f"in suspension: {len(suspended)}, within 5 cm of the bed {(suspended['y'] < 0.05).sum()}"
    )


if __name__ == "__main__":
    main()
