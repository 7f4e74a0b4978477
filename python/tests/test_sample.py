"""`spherode.sample` against `spherode sample` (the CLI), bit for bit."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import spherode

from conftest import BUNNY, read_ply


@pytest.mark.parametrize("sampler,extra", [
    ("alias", []),
    ("cdf", []),
    ("poisson_disk", []),
    ("volume", ["--spacing", "0.03"]),
])
def test_sample_matches_cli_bit_for_bit(cli, tmp_path, sampler, extra):
    out = tmp_path / "bunny.ply"
    subprocess.run(
        [str(cli), "-q", "sample", str(BUNNY), "-n", "3000", "--seed", "7",
         "--sampler", sampler, *extra, "-o", str(out)],
        check=True,
    )
    ply = read_ply(out)
    spacing = float(extra[1]) if extra else None
    got = spherode.sample(BUNNY, n=3000, sampler=sampler, seed=7, spacing=spacing)
    want = np.stack([ply["x"], ply["y"], ply["z"]], axis=1)
    assert got["points"].dtype == np.float32 and got["points"].shape == want.shape
    assert np.array_equal(got["points"].view(np.uint32), want.view(np.uint32))
    if "nx" in ply:
        want_n = np.stack([ply["nx"], ply["ny"], ply["nz"]], axis=1)
        assert np.array_equal(got["normals"].view(np.uint32), want_n.view(np.uint32))


def test_vertex_normals_and_seed_change_points():
    a = spherode.sample(BUNNY, n=500, seed=1)
    b = spherode.sample(BUNNY, n=500, seed=2)
    v = spherode.sample(BUNNY, n=500, seed=1, normals="vertex")
    assert not np.array_equal(a["points"], b["points"])
    assert np.array_equal(a["points"], v["points"])
    assert not np.array_equal(a["normals"], v["normals"])


def test_triangle_index_puts_points_on_their_triangle():
    verts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 2]], dtype=np.float64)
    faces = np.array([[0, 1, 2], [0, 1, 3]])
    s = spherode.sample((verts, faces), n=2000, seed=3)
    tri = s["triangle"]
    assert tri.shape == (2000,) and set(np.unique(tri)) == {0, 1}
    # Triangle 0 lies in z = 0, triangle 1 in y = 0; the second has twice the area.
    assert np.all(s["points"][tri == 0][:, 2] == 0)
    assert np.all(s["points"][tri == 1][:, 1] == 0)
    assert 1.7 < (tri == 1).sum() / (tri == 0).sum() < 2.3


def test_arrays_match_the_same_mesh_from_a_file(tmp_path):
    verts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1]], np.float32)
    faces = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4], [0, 2, 1], [0, 3, 2]])
    obj = tmp_path / "pyramid.obj"
    obj.write_text("".join(f"v {x} {y} {z}\n" for x, y, z in verts)
                   + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces))
    from_file = spherode.sample(obj, n=1000, seed=5)
    from_arrays = spherode.sample((verts, faces), n=1000, seed=5)
    assert np.array_equal(from_file["points"], from_arrays["points"])
    assert np.array_equal(from_file["normals"], from_arrays["normals"])


def test_bad_meshes_raise_python_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        spherode.sample(tmp_path / "missing.obj")
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    with pytest.raises(ValueError) as e:
        spherode.sample(bad)
    assert "bad.obj" in str(e.value)
    with pytest.raises(ValueError):
        spherode.sample((np.zeros((3, 3)), [[0, 1, 5]]))
    with pytest.raises(ValueError):
        spherode.sample((np.zeros((3, 3)), [[0, 1, 2]]))  # zero area
    with pytest.raises(spherode.PipelineError):
        spherode.sample(BUNNY, sampler="nope")
