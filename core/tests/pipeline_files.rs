//! Paths in a pipeline file mean the same files from any working folder; the resolved pipeline
//! a run writes beside its outputs loads again; missing files are named with their key.

use spherode_core::pipeline::{check_files, load_pipeline, pipeline_files};
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    std::fs::canonicalize(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).unwrap()
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("spherode-core-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn repository_pipelines_resolve_from_another_folder() {
    // Tests run in `core/`, not the repository root the pipelines sit under.
    assert_ne!(std::env::current_dir().unwrap(), repo());
    let spot = load_pipeline(Path::new("../pipelines/spot_erosion.ron")).unwrap();
    assert_eq!(spot.scene.solids[0].mesh, repo().join("assets/spot.obj"));
    check_files(&spot).unwrap();
    for name in ["sample_bunny", "compare_samplers"] {
        let p = load_pipeline(&repo().join(format!("pipelines/{name}.ron"))).unwrap();
        let mesh = &p.sample.as_ref().unwrap().mesh;
        assert_eq!(mesh, &repo().join("assets/bunny.obj"), "{name}");
        check_files(&p).unwrap();
    }
}

#[test]
fn the_resolved_pipeline_written_beside_a_run_loads_again() {
    let spot = load_pipeline(&repo().join("pipelines/spot_erosion.ron")).unwrap();
    let out = temp_dir("resolved").join("out/spot_erosion");
    std::fs::create_dir_all(&out).unwrap();
    let written = out.join("pipeline.ron");
    std::fs::write(&written, spot.to_ron()).unwrap();
    let again = load_pipeline(&written).unwrap();
    assert_eq!(again, spot);
    check_files(&again).unwrap();
    std::fs::remove_dir_all(out.parent().unwrap().parent().unwrap()).unwrap();
}

#[test]
fn files_beside_a_pipeline_are_found_and_missing_ones_named() {
    let dir = temp_dir("beside");
    std::fs::create_dir_all(dir.join("demo/meshes")).unwrap();
    std::fs::write(dir.join("demo/meshes/rock.obj"), "v 0 0 0\n").unwrap();
    let pipeline = dir.join("demo/p.ron");
    let text = |mesh: &str| {
        format!("(scene: (solids: [(mesh: \"{mesh}\")]), sample: (mesh: \"./meshes/rock.obj\"))")
    };
    std::fs::write(&pipeline, text("meshes/rock.obj")).unwrap();
    let p = load_pipeline(&pipeline).unwrap();
    let rock = std::fs::canonicalize(dir.join("demo/meshes/rock.obj")).unwrap();
    let files = pipeline_files(&p);
    assert_eq!(files.len(), 2);
    assert!(files.iter().all(|(_, f)| f == &rock), "{files:?}");
    check_files(&p).unwrap();

    std::fs::write(&pipeline, text("meshes/gone.obj")).unwrap();
    let p = load_pipeline(&pipeline).unwrap();
    let e = check_files(&p).unwrap_err().to_string();
    assert!(
        e.contains("`scene.solids[0].mesh`") && e.contains("meshes/gone.obj"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
