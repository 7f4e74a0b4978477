"""`spherode.render` and `Simulation.render`: images with fluid in them."""

from __future__ import annotations

import warnings

import numpy as np

import spherode

from conftest import BUNNY


def test_render_points_gives_rgba():
    s = spherode.sample(BUNNY, n=20000, seed=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a fallback to cpu_splat
        img = spherode.render(s["points"], s["normals"], width=160, height=120)
    assert img.shape == (120, 160, 4) and img.dtype == np.uint8
    background = img[0, 0]
    covered = np.any(img != background, axis=2).mean()
    assert 0.05 < covered < 0.95


def test_cpu_splat_with_colors_and_camera():
    s = spherode.sample(BUNNY, n=5000, seed=1)
    c = np.tile(np.array([[1.0, 0.0, 0.0]]), (5000, 1))
    center = s["points"].mean(axis=0)
    img = spherode.render(s["points"], s["normals"], colors=c, width=64, height=48,
                          renderer="cpu_splat",
                          camera={"eye": center + [0, 0, 0.5], "target": center})
    red = (img[..., 0].astype(int) > img[..., 1].astype(int) + 40).mean()
    assert red > 0.05


def test_simulation_frame_has_fluid_pixels(dam_break):
    sim = spherode.Simulation(dam_break)
    sim.step(5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        img = sim.render(width=200, height=100)
    assert img.shape == (100, 200, 4)
    # Fluid is drawn blue by default (phase colours): more blue than red somewhere.
    blue = (img[..., 2].astype(int) > img[..., 0].astype(int) + 30)
    assert blue.mean() > 0.01


def _read_png_rgba(path) -> np.ndarray:
    """A small decoder for the 8-bit RGB/RGBA, non-interlaced PNGs the CLI writes."""
    import struct
    import zlib

    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, w, h, ctype = 8, b"", 0, 0, 0
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and ctype in (2, 6)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    ch = 4 if ctype == 6 else 3
    raw = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(h, 1 + w * ch)
    out = np.zeros((h, w * ch), np.int32)
    for y in range(h):
        f, line = raw[y, 0], raw[y, 1:].astype(np.int32)
        up = out[y - 1] if y > 0 else np.zeros(w * ch, np.int32)
        row = np.zeros(w * ch, np.int32)
        for x in range(w * ch):
            a = row[x - ch] if x >= ch else 0
            b = up[x]
            c = up[x - ch] if x >= ch else 0
            if f == 0:
                pred = 0
            elif f == 1:
                pred = a
            elif f == 2:
                pred = b
            elif f == 3:
                pred = (a + b) // 2
            else:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            row[x] = (line[x] + pred) & 0xFF
        out[y] = row
    img = out.reshape(h, w, ch).astype(np.uint8)
    if ch == 3:
        img = np.concatenate([img, np.full((h, w, 1), 255, np.uint8)], axis=2)
    return img


def test_render_gives_the_pixels_spherode_render_gives(cli, tmp_path):
    import subprocess

    cloud, png = tmp_path / "bunny.ply", tmp_path / "bunny.png"
    subprocess.run([str(cli), "sample", str(BUNNY), "-n", "20000", "--seed", "1",
                    "-o", str(cloud), "-q"], check=True)
    subprocess.run([str(cli), "render", str(cloud), "--renderer", "cpu_splat",
                    "--width", "96", "--height", "72", "-o", str(png), "-q"], check=True)
    s = spherode.sample(BUNNY, n=20000, seed=1)
    img = spherode.render(s["points"], s["normals"], width=96, height=72, renderer="cpu_splat")
    want = _read_png_rgba(png)
    assert img.shape == want.shape
    assert np.array_equal(img, want), f"{np.count_nonzero(img != want)} channel values differ"
