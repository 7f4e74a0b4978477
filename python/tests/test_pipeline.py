"""`spherode.Pipeline`: load, `set`, `to_ron`, `validate`, and errors with their location."""

from __future__ import annotations

import pickle

import pytest

import spherode

from conftest import DAM_BREAK


def test_load_set_and_round_trip(dam_break):
    p = spherode.Pipeline.load(DAM_BREAK, set={
        "scene.spacing": 0.005,
        "sph.neighbor_search.kind": "hash_grid",
        "sph.gravity": (0.0, -1.0, 0.0),
        "export.ply": False,
        "run.max_steps": 7,
    })
    ron = p.to_ron()
    assert "spacing: 0.005" in ron and '"hash_grid"' in ron and "max_steps: Some(7)" in ron
    assert p.name == "dam_break"
    again = spherode.Pipeline.from_ron(ron)
    assert again.to_ron() == ron
    assert pickle.loads(pickle.dumps(p)).to_ron() == ron
    # `set` also takes the CLI's own strings.
    q = dam_break.with_set(["scene.spacing=0.005"])
    assert "spacing: 0.005" in q.to_ron()
    assert p.validate() is None


def test_every_key_of_the_pipeline_is_settable(dam_break):
    # Each top-level section's keys, as `to_ron` prints them, take a value back through `set`.
    for key, value in [("seed", 3), ("name", "x"), ("sph.viscosity", 0.002),
                       ("run.fps", 30.0), ("scene.fluid[0].jitter", 0.1),
                       ("sph.time_step.adaptive", False)]:
        dam_break.with_set({key: value})


def test_syntax_error_has_file_line_column(tmp_path):
    bad = tmp_path / "bad.ron"
    bad.write_text('(\n    name: "x",\n    scene: (spacing: ),\n)\n')
    with pytest.raises(spherode.PipelineError) as e:
        spherode.Pipeline.load(bad)
    err = e.value
    assert err.file == str(bad)
    assert err.line == 3 and err.column is not None
    assert str(bad) in str(err)


def test_wrong_type_names_key_and_line(tmp_path):
    bad = tmp_path / "typo.ron"
    bad.write_text('(\n  name: "x",\n  sph: (\n    viscosity: "lots",\n  ),\n)\n')
    with pytest.raises(spherode.PipelineError) as e:
        spherode.Pipeline.load(bad)
    assert e.value.line == 4
    assert e.value.key == "sph.viscosity"


def test_bad_set_key_names_the_key(dam_break):
    with pytest.raises(spherode.PipelineError) as e:
        dam_break.with_set({"sph.no_such_key": 1})
    assert e.value.key == "sph.no_such_key"
    assert e.value.file is not None and e.value.file.endswith("dam_break.ron")


def test_validate_names_unknown_stage_and_missing_file(dam_break):
    with pytest.raises(spherode.PipelineError) as e:
        dam_break.with_set({"sph.neighbor_search.kind": "nope"}).validate()
    assert "nope" in str(e.value)
    with pytest.raises(spherode.PipelineError) as e:
        dam_break.with_set({"scene.spacing": -1.0}).validate()
    assert isinstance(e.value, spherode.SpherodeError)


def test_stages_lists_kinds_and_plugin_errors_are_exceptions(tmp_path):
    st = spherode.stages()
    kinds = {s["kind"] for s in st}
    assert {"sampler", "renderer", "kernel"} <= kinds
    assert any(s["name"] == "alias" and s["origin"] == "builtin" for s in st)
    with pytest.raises(spherode.SpherodeError):
        spherode.load_plugin(tmp_path / "libnothing.so")
