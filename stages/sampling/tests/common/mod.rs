//! Helpers shared by the sampling integration tests.
#![allow(dead_code)]

use spherode_core::{Mesh, NormalSource, SampleRequest};
use spherode_sampling::load_mesh;
use std::path::{Path, PathBuf};

pub fn bunny() -> Mesh {
    load_mesh(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/bunny.obj"
    )))
    .unwrap()
}

pub fn spot() -> Mesh {
    load_mesh(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/spot.obj"
    )))
    .unwrap()
}

pub fn request(count: usize, seed: u64) -> SampleRequest {
    SampleRequest {
        count,
        spacing: None,
        seed,
        normals: NormalSource::Face,
    }
}

pub fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("spherode-sampling-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}
