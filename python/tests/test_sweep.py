"""`spherode.sweep` serial and on a dask LocalCluster; `spherode.compare`."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

import spherode
from spherode._sweep import TIMING_KEYS

VARY = {"sph.viscosity": [0.001, 0.002], "sph.neighbor_search.kind": ["sorted_grid", "hash_grid"]}
STEPS = 15


def strip(rows):
    return [{k: v for k, v in r.items() if k not in TIMING_KEYS} for r in rows]


@pytest.fixture(scope="module")
def serial(request):
    p = spherode.Pipeline.load(request.config.rootpath / ".." / "pipelines" / "dam_break.ron")
    return p, spherode.sweep(p, VARY, steps=STEPS)


def test_serial_sweep_has_one_row_per_variant(serial):
    _, rows = serial
    assert len(rows) == 4
    assert [r["sph.viscosity"] for r in rows] == [0.001, 0.001, 0.002, 0.002]
    assert all(r["steps"] == STEPS for r in rows)
    # The neighbour search changes only the summation order; viscosity changes the physics.
    assert rows[0]["kinetic_energy"] == pytest.approx(rows[1]["kinetic_energy"], rel=1e-4)
    assert rows[0]["kinetic_energy"] != rows[2]["kinetic_energy"]


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as c, distributed.Client(c) as client:
        yield c, client


def test_dask_sweep_equals_serial(serial, cluster):
    p, rows = serial
    _, client = cluster
    got = spherode.sweep(p, VARY, client=client, steps=STEPS)
    assert strip(got) == strip(rows)


def test_dask_sweep_survives_a_killed_worker(serial, cluster):
    p, rows = serial
    c, client = cluster
    pids = list(client.run(os.getpid).values())
    assert len(pids) == 2

    def kill_one():
        time.sleep(1.0)
        os.kill(pids[0], signal.SIGKILL)

    killer = threading.Thread(target=kill_one)
    killer.start()
    got = spherode.sweep(p, VARY, client=client, steps=300, retries=3)
    killer.join()
    want = spherode.sweep(p, VARY, steps=300)
    assert strip(got) == strip(want)


def test_compare_rows(serial):
    p, _ = serial
    rows = spherode.compare(p, {"sph.neighbor_search.kind": "sorted_grid,hash_grid"}, steps=5)
    assert [r["label"] for r in rows] == ["sorted_grid", "hash_grid"]
    assert rows[0]["position_rms_vs_first"] == 0.0
    assert rows[1]["position_rms_vs_first"] < 1e-6
    assert rows[0]["ms_per_step"] > 0 and "density_error" in rows[0]


def test_compare_to_a_duration_runs_every_variant_to_the_same_time(serial):
    p, _ = serial
    rows = spherode.compare(p, {"sph.pressure_solver.kind": "wcsph,iisph"}, duration=0.01)
    assert [r["label"] for r in rows] == ["wcsph", "iisph"]
    for r in rows:
        assert 0.01 <= r["time"] < 0.0121, r
        assert r["wall_s_per_sim_s"] > 0
    # The implicit solver's steps are longer: fewer of them for the same simulated time.
    assert rows[1]["steps"] * 5 < rows[0]["steps"], rows
    # Its iterations are timed as a phase of their own; WCSPH has none.
    assert rows[0]["ms_pressure"] == 0.0 and rows[1]["ms_pressure"] > 0.0, rows
    with pytest.raises(ValueError):
        spherode.compare(p, {"sph.pressure_solver.kind": "wcsph"}, duration=0)


def test_errors_come_back_from_workers_as_themselves(serial, cluster):
    import pickle

    p, _ = serial
    _, client = cluster
    with pytest.raises(spherode.BlowUp) as e:
        spherode.sweep(p, {"sph.max_speed": [0.001]}, client=client, steps=50, retries=0)
    assert e.value.step >= 1 and isinstance(e.value.particle, int)
    with pytest.raises(spherode.PipelineError) as e:
        p.with_set({"sph.nokey": 1})
    back = pickle.loads(pickle.dumps(e.value))
    assert type(back) is spherode.PipelineError and back.key == "sph.nokey"
