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
