//! `pipelines/sample_bunny.ron` parses, names a registered sampler and a mesh that loads.

use spherode_core::pipeline::load_pipeline;
use spherode_core::registry::SamplerKind;
use spherode_core::{NormalSource, Registry, SampleRequest};
use std::path::Path;

#[test]
fn sample_bunny_pipeline_is_valid_and_samples() {
    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let p = load_pipeline(&root.join("pipelines/sample_bunny.ron")).unwrap();
    let s = p.sample.as_ref().expect("a sample section");
    assert!(p.scene.fluid.is_empty() && p.render.is_some());
    let mut reg = Registry::new();
    spherode_sampling::register_builtin(&mut reg);
    let sampler = reg
        .create::<SamplerKind>(&s.sampler.kind, &s.sampler.params)
        .unwrap();
    // The mesh path is resolved against the pipeline's folder, not the test's working folder.
    assert!(s.mesh.is_absolute(), "{}", s.mesh.display());
    let mesh = spherode_sampling::load_mesh(&s.mesh).unwrap();
    assert_eq!(mesh.triangles.len(), 28_576);
    assert_eq!(s.normals, NormalSource::Vertex);
    // A smaller count than the file's keeps the test quick; the stage and params are the file's.
    let req = SampleRequest {
        count: 2000,
        spacing: s.spacing,
        seed: p.seed,
        normals: s.normals,
    };
    assert_eq!(sampler.sample(&mesh, &req).unwrap().cloud.len(), 2000);
}
