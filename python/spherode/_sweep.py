"""Variants of one pipeline: ``compare`` (measured against the first) and ``sweep`` (each
variant an independent task, serial or on a dask cluster).

Both run on :class:`spherode.Simulation`, so a row means what a ``spherode run`` of that
variant would measure; the row's metrics are the columns of ``metrics.csv``.
"""

from __future__ import annotations

import itertools
import time
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

from ._convert import ron_value

#: Row keys that depend on the machine and the moment, not on the variant.
TIMING_KEYS = ("wall_seconds", "ms_per_step", "step_ms")


def variants(vary: Mapping[str, Union[Sequence[Any], Any]]) -> List[Dict[str, Any]]:
    """Every combination of ``vary``'s values (the first key varies slowest), as
    ``spherode compare --vary`` forms them. A string value ``"a,b"`` means ``["a", "b"]``."""
    keys = list(vary)
    values = []
    for k in keys:
        v = vary[k]
        if isinstance(v, str):
            v = v.split(",")
        elif not isinstance(v, (list, tuple, np.ndarray, range)):
            v = [v]
        values.append(list(v))
    return [dict(zip(keys, combo)) for combo in itertools.product(*values)]


def _as_pipeline(pipeline: Any) -> Any:
    from . import Pipeline

    if isinstance(pipeline, Pipeline):
        return pipeline
    return Pipeline.load(pipeline)


def run_variant(
    pipeline_ron: str,
    variant: Mapping[str, Any],
    steps: Optional[int] = None,
    sets: Optional[Mapping[str, Any]] = None,
) -> Dict[str, Any]:
    """Runs one variant to its end (or ``steps`` steps) and returns its row: the variant's
    values, the final metrics (``metrics.csv`` columns), ``particles``, and timing.

    Takes the pipeline as RON text so that a dask worker gets it by value; a module-level
    function so that it pickles.
    """
    from . import Pipeline, Simulation

    p = Pipeline.from_ron(pipeline_ron)
    overrides = dict(sets or {})
    overrides.update(variant)
    if overrides:
        p = p.with_set(overrides)
    t0 = time.perf_counter()
    sim = Simulation(p)
    if steps is None:
        sim.run()
    else:
        sim.step(int(steps))
    wall = time.perf_counter() - t0
    row: Dict[str, Any] = {"label": ",".join(ron_value(v) for v in variant.values())}
    row.update(variant)
    row.update(sim.metrics)
    row["particles"] = sim.counts["total"]
    ms = sim.ms_per_step
    row["ms_per_step"] = ms["total"]
    row["wall_seconds"] = wall
    return row


def sweep(
    pipeline: Any,
    vary: Mapping[str, Any],
    client: Any = None,
    steps: Optional[int] = None,
    set: Optional[Mapping[str, Any]] = None,
    retries: int = 2,
) -> List[Dict[str, Any]]:
    """Runs every variant of ``pipeline`` (a :class:`Pipeline` or a path) formed from
    ``vary`` (``{"sph.viscosity": [0.01, 0.02]}``) as an independent task and returns one
    row per variant, in variant order.

    With a ``dask.distributed.Client`` the tasks run on its cluster (``client.map`` with
    ``retries``, so a task lost with a worker runs again elsewhere); without one they run
    here, one after another. Rows are the same either way, apart from the timing keys in
    ``TIMING_KEYS``. ``steps`` limits every run to that many steps; ``set`` applies fixed
    overrides to every variant.
    """
    p = _as_pipeline(pipeline)
    ron = p.to_ron()
    vs = variants(vary)
    if client is None:
        return [run_variant(ron, v, steps, set) for v in vs]
    futures = client.map(
        run_variant,
        [ron] * len(vs),
        vs,
        [steps] * len(vs),
        [set] * len(vs),
        retries=retries,
        pure=False,
    )
    return client.gather(futures)


def compare(
    pipeline: Any,
    vary: Mapping[str, Any],
    steps: int = 100,
    set: Optional[Mapping[str, Any]] = None,
    repeat: int = 1,
    duration: Optional[float] = None,
) -> List[Dict[str, Any]]:
    """``spherode compare`` for simulation variants, in Python on :class:`Simulation`:
    every variant runs ``steps`` steps, or with ``duration`` to that simulated time
    (``repeat`` times; times are medians), from the same scene and seed. A duration
    compares variants whose steps differ (an implicit pressure solver's are ten times
    WCSPH's) on the same work, and their end states at the same moment. Each row has the
    variant's values, ``steps``, ``ms_per_step`` (median, with each phase as
    ``ms_<phase>``), ``wall_s_per_sim_s`` (the steps' wall time per simulated second), the
    final metrics (``metrics.csv`` columns) and ``position_rms_vs_first``: the RMS distance
    (m) of each particle (matched by id) from where the first variant left it.
    """
    from . import Simulation

    if duration is not None and not (float(duration) > 0.0 and np.isfinite(float(duration))):
        raise ValueError(f"compare: duration {duration!r} is not a positive number of seconds")
    p = _as_pipeline(pipeline)
    if set:
        p = p.with_set(set)
    if duration is not None:
        # The run stops at the pipeline's own duration too: let it reach this one.
        p = p.with_set({"run.duration": float(duration)})
    rows: List[Dict[str, Any]] = []
    first: Optional[np.ndarray] = None
    for v in variants(vary):
        q = p.with_set(v) if v else p
        phases: List[Dict[str, float]] = []
        sim = None
        rates: List[float] = []
        for _ in range(max(1, int(repeat))):
            sim = Simulation(q)
            if duration is None:
                sim.step(int(steps))
            else:
                sim.run(until=float(duration))
            ms = sim.ms_per_step
            phases.append(ms)
            rates.append(ms["total"] * 1e-3 * ms["steps"] / max(sim.time, 1e-300))
        assert sim is not None
        row: Dict[str, Any] = {"label": ",".join(ron_value(x) for x in v.values())}
        row.update(v)
        phase_names = ("neighbors", "density", "forces", "pressure", "integrate", "erosion")
        for k in phase_names + ("total",):
            row[f"ms_{k}"] = float(np.median([ph[k] for ph in phases]))
        row.update(sim.metrics)
        row["ms_per_step"] = row["ms_total"]
        row["steps"] = int(sim.steps)
        row["wall_s_per_sim_s"] = float(np.median(rates))
        parts = sim.particles
        order = np.argsort(parts["id"])
        pos = parts["position"][order].astype(np.float64)
        if first is None or first.shape != pos.shape:
            first = pos
            row["position_rms_vs_first"] = 0.0
        else:
            row["position_rms_vs_first"] = float(
                np.sqrt(np.mean(np.sum((pos - first) ** 2, axis=1)))
            )
        row["particles"] = int(pos.shape[0])
        rows.append(row)
    return rows
