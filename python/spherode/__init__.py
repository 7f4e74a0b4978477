"""spherode from Python: mesh sampling, SPH runs, rendering, comparisons and sweeps.

Everything runs in the same Rust crates as the ``spherode`` command line (through the
``spherode._spherode`` extension); this package only turns Python values into their
arguments and adds :func:`compare` and :func:`sweep` on top of :class:`Simulation`.
"""

from __future__ import annotations

import os
from typing import Any, Callable, Mapping, Optional, Sequence, Union

import numpy as np

from . import _spherode
from ._spherode import (
    BlowUp,
    Pipeline,
    PipelineError,
    Simulation,
    SpherodeError,
    load_plugin,
    stages,
)
from ._sweep import compare, sweep, variants

__all__ = [
    "BlowUp",
    "Pipeline",
    "PipelineError",
    "Simulation",
    "SpherodeError",
    "compare",
    "load_plugin",
    "render",
    "sample",
    "stages",
    "sweep",
    "variants",
]

PathLike = Union[str, "os.PathLike[str]"]
MeshLike = Union[PathLike, Sequence[Any]]


def sample(
    mesh: MeshLike,
    n: int = 100_000,
    sampler: str = "alias",
    seed: int = 1,
    normals: str = "face",
    spacing: Optional[float] = None,
    params: Optional[str] = None,
) -> dict:
    """Samples a mesh into points, as ``spherode sample`` does (same seed, same points).

    ``mesh`` is a file (OBJ, STL, PLY) or a pair ``(vertices (V, 3), faces (F, 3))``.
    ``sampler`` is a registered sampler (``alias``, ``cdf``, ``seed_linear``,
    ``poisson_disk``, ``volume``, or a plugin's); ``n`` is the point count for surface
    samplers, ``spacing`` the lattice spacing for ``volume``; ``params`` the sampler's RON
    params (``"(jitter: 0.5)"``).

    Returns ``{"points": (N, 3) float32, "normals": (N, 3) float32, "triangle": (N,)
    uint32 or None}``; ``triangle`` is the triangle each point lies on, for the surface
    samplers ``alias``, ``cdf`` and ``seed_linear``.
    """
    params = "()" if params is None else params
    spacing = None if spacing is None else float(spacing)
    if isinstance(mesh, (str, os.PathLike)):
        pts, nrm, tri = _spherode.sample_path(
            os.fspath(mesh), int(n), sampler, params, int(seed), normals, spacing
        )
    else:
        try:
            vertices, faces = mesh
        except (TypeError, ValueError):
            raise TypeError("mesh must be a path or a (vertices, faces) pair") from None
        vertices = np.ascontiguousarray(vertices, dtype=np.float32)
        faces = np.asarray(faces)
        if faces.size and (faces.min() < 0):
            raise ValueError("faces must not hold negative indices")
        faces = np.ascontiguousarray(faces, dtype=np.uint32)
        pts, nrm, tri = _spherode.sample_arrays(
            vertices, faces, int(n), sampler, params, int(seed), normals, spacing
        )
    return {"points": pts, "normals": nrm, "triangle": tri}


def render(
    points: Any,
    normals: Any = None,
    colors: Any = None,
    width: int = 960,
    height: int = 540,
    camera: Optional[Mapping[str, Any]] = None,
    renderer: str = "splat",
    radius: Optional[float] = None,
) -> np.ndarray:
    """Renders points as splats, as ``spherode render`` does; returns (H, W, 4) uint8 RGBA.

    ``normals`` (N, 3) are estimated by PCA when absent; ``colors`` are (N, 3) uint8 (or
    floats in 0..1). ``camera`` is ``{"eye": (x, y, z), "target": ..., "up": ..., "fov":
    degrees}``; without it the camera frames the points. Without a GPU adapter a wgpu
    renderer falls back to ``cpu_splat`` with a ``RuntimeWarning``, as the CLI warns.
    """
    pts = np.ascontiguousarray(points, dtype=np.float32)
    nrm = None if normals is None else np.ascontiguousarray(normals, dtype=np.float32)
    col = None
    if colors is not None:
        c = np.asarray(colors)
        if c.dtype.kind == "f":
            c = np.clip(np.rint(c * 255.0), 0, 255)
        col = np.ascontiguousarray(c, dtype=np.uint8)
    cam = None
    if camera is not None:
        eye = tuple(float(x) for x in camera["eye"])
        target = tuple(float(x) for x in camera.get("target", pts.mean(axis=0)))
        up = tuple(float(x) for x in camera.get("up", (0.0, 1.0, 0.0)))
        cam = (eye, target, up, float(camera.get("fov", 40.0)))
    return _spherode.render_points(
        pts, nrm, col, int(width), int(height), cam, renderer,
        None if radius is None else float(radius),
    )
