"""`spherode.Simulation` stepped from Python against the Rust loop; checkpoints, metrics,
blow-ups and Ctrl-C."""

from __future__ import annotations

import os
import signal
import threading

import numpy as np
import pytest

import spherode
from spherode import _spherode

STEPS = 30


def by_id(positions, ids):
    return positions[np.argsort(ids)]


def test_python_steps_match_the_rust_loop_bit_for_bit(dam_break):
    sim = spherode.Simulation(dam_break)
    for _ in range(STEPS):
        sim.step()
    assert sim.steps == STEPS
    parts = sim.particles
    pos, ids, _, _ = _spherode.rust_loop(dam_break, STEPS)
    got = by_id(parts["position"], parts["id"])
    want = by_id(pos, ids)
    assert np.array_equal(got.view(np.uint32), want.view(np.uint32))
    # step(n) is the same as n step() calls.
    other = spherode.Simulation(dam_break)
    other.step(STEPS)
    o = other.particles
    assert np.array_equal(by_id(o["position"], o["id"]).view(np.uint32), got.view(np.uint32))


def test_particles_and_metrics(dam_break):
    sim = spherode.Simulation(str(dam_break.path))
    sim.step(3)
    p = sim.particles
    n = p["position"].shape[0]
    assert p["position"].shape == (n, 3) and p["position"].dtype == np.float32
    assert p["velocity"].shape == (n, 3)
    for k, dt in [("density", np.float32), ("pressure", np.float32), ("phase", np.uint8),
                  ("id", np.uint32), ("eroded_depth", np.float32)]:
        assert p[k].shape == (n,) and p[k].dtype == dt, k
    assert sorted(p["id"].tolist()) == list(range(n))
    m = sim.metrics
    assert list(m) == _spherode.METRICS_HEADER.split(",")
    assert m["steps"] == 3 and m["time"] == pytest.approx(sim.time)
    assert m["n_fluid"] == int((p["phase"] == 0).sum()) == sim.counts["fluid"]
    assert sim.rows[0]["frame"] == 0


def test_run_until_calls_every_frame(dam_break):
    sim = spherode.Simulation(dam_break.with_set({"run.fps": 500.0}))
    frames = []
    sim.run(until=0.01, every_frame=lambda s: frames.append(s.time))
    assert sim.time >= 0.01 and len(frames) >= 5
    assert frames[0] == 0.0 and frames == sorted(frames)
    assert len(sim.rows) == len(frames)
    short = spherode.Simulation(dam_break.with_set({"run.max_steps": 4}))
    assert short.run() == 4 and not short.running


def test_checkpoint_resume_is_bit_exact(dam_break, tmp_path):
    a = spherode.Simulation(dam_break)
    a.step(10)
    a.checkpoint(tmp_path / "ck")
    assert (tmp_path / "ck" / "checkpoint.json").exists()
    assert (tmp_path / "ck" / "pipeline.ron").exists()
    a.step(10)
    b = spherode.Simulation.resume(tmp_path / "ck")
    assert b.steps == 10
    b.step(10)
    pa, pb = a.particles, b.particles
    assert np.array_equal(by_id(pa["position"], pa["id"]).view(np.uint32),
                          by_id(pb["position"], pb["id"]).view(np.uint32))
    assert a.time == b.time
    with pytest.raises(FileNotFoundError):
        spherode.Simulation.resume(tmp_path / "nowhere", dam_break)
    # Another pipeline than the checkpoint's is refused; a longer duration is not.
    with pytest.raises(spherode.SpherodeError, match="another pipeline"):
        spherode.Simulation.resume(tmp_path / "ck", dam_break.with_set({"sph.viscosity": 0.5}))
    spherode.Simulation.resume(tmp_path / "ck", dam_break.with_set({"run.duration": 9.0}))


def test_blow_up_raises_blowup_with_step_time_particle(dam_break):
    sim = spherode.Simulation(dam_break.with_set({"sph.max_speed": 0.001}))
    with pytest.raises(spherode.BlowUp) as e:
        sim.step(1000)
    err = e.value
    assert isinstance(err, spherode.SpherodeError)
    assert err.step >= 1 and err.time > 0 and isinstance(err.particle, int)
    assert "blew up" in str(err)


def test_ctrl_c_raises_keyboard_interrupt_after_the_step(dam_break):
    sim = spherode.Simulation(dam_break)
    sim.step()  # set-up and the first step out of the way
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sim.step(10**7)
    finally:
        timer.cancel()
    stopped = sim.steps
    assert 1 < stopped < 10**7
    sim.step(2)  # still usable
    assert sim.steps == stopped + 2


def test_gil_is_released_while_stepping(dam_break):
    sim = spherode.Simulation(dam_break)
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.001)

    t = threading.Thread(target=tick)
    t.start()
    sim.step(40)
    stop.set()
    t.join()
    assert len(ticks) > 5


def test_an_eroding_run_on_the_gpu_from_python():
    """The demo's erosion on the wgpu backend, driven from Python: water thrown at Spot
    wears her at once, and the mass she loses stays in the tank."""
    from conftest import REPO

    p = spherode.Pipeline.load(REPO / "pipelines" / "spot_erosion.ron").with_set([
        "scene.spacing=0.03",
        "scene.fluid[0].min=(0.4, 0.0, 0.0)",
        "scene.fluid[0].max=(0.55, 0.2, 0.3)",
        "scene.fluid[0].velocity=(3.0, 0.0, 0.0)",
        'sph.backend="wgpu"',
    ])
    try:
        sim = spherode.Simulation(p)
    except spherode.SpherodeError as e:
        if "adapter" in str(e) and not os.environ.get("SPHERODE_REQUIRE_GPU"):
            pytest.skip(f"no GPU adapter: {e}")
        raise
    m0 = sim.metrics["total_mass"]
    sim.step(40)
    m = sim.metrics
    assert m["eroded_mass_fraction"] > 0.0, m
    assert m["total_mass"] == pytest.approx(m0, rel=1e-5)
    parts = sim.particles
    assert int((parts["phase"] == 1).sum()) == sim.counts["solid"] > 0
