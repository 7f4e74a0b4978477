//! Files written by spherode-export read back to what was written.

use glam::{Vec3, Vec3A};
use spherode_core::particles::PermuteScratch;
use spherode_core::registry::ExporterKind;
use spherode_core::{Frame, Particles, Phase, PointCloud, Registry};
use spherode_export::*;
use std::path::PathBuf;

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("spherode-export-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn cloud(colors: bool) -> PointCloud {
    let n = 257;
    PointCloud {
        positions: (0..n)
            .map(|i| Vec3::new(i as f32 * 0.25, -1.5e-3 * i as f32, 1e6 + i as f32))
            .collect(),
        normals: (0..n)
            .map(|i| Vec3::new(0.0, (i as f32).cos(), (i as f32).sin()))
            .collect(),
        colors: colors.then(|| {
            (0..n)
                .map(|i| [i as u8, (255 - i % 256) as u8, 7])
                .collect()
        }),
    }
}

#[test]
fn cloud_ply_round_trips_binary_and_ascii() {
    let dir = temp_dir("cloud");
    for ascii in [false, true] {
        for colors in [false, true] {
            let path = dir.join(format!("c_{ascii}_{colors}.ply"));
            let c = cloud(colors);
            write_cloud_ply(&path, &c, ascii).unwrap();
            let text = std::fs::read(&path).unwrap();
            let end = text.windows(10).position(|w| w == b"end_header").unwrap();
            let head = String::from_utf8_lossy(&text[..end]).to_string();
            let format = if ascii {
                "format ascii 1.0"
            } else {
                "format binary_little_endian 1.0"
            };
            assert!(head.contains(format), "{head}");
            assert_eq!(head.contains("property uchar red"), colors);
            let back = read_cloud_ply(&path).unwrap();
            assert_eq!(back, c, "ascii={ascii} colors={colors}");
            assert!(!dir.join(format!("c_{ascii}_{colors}.ply.tmp")).exists());
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_ply_files_name_the_file() {
    let dir = temp_dir("bad");
    let missing = dir.join("missing.ply");
    assert!(read_cloud_ply(&missing)
        .unwrap_err()
        .to_string()
        .contains("missing.ply"));
    let junk = dir.join("junk.ply");
    std::fs::write(
        &junk,
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\nnope\n",
    )
    .unwrap();
    let e = read_cloud_ply(&junk).unwrap_err().to_string();
    assert!(e.contains("junk.ply"), "{e}");
    let no_y = dir.join("no_y.ply");
    std::fs::write(
        &no_y,
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n",
    )
    .unwrap();
    let e = read_cloud_ply(&no_y).unwrap_err().to_string();
    assert!(e.contains("no_y.ply") && e.contains("'y'"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

fn particles() -> Particles {
    let mut p = Particles::default();
    let phases = [Phase::Fluid, Phase::Solid, Phase::Sediment, Phase::Boundary];
    for i in 0..40 {
        let f = i as f32;
        p.push(
            Vec3A::new(f, f * 0.5, -f),
            Vec3A::new(0.1 * f, -2.0, 3.0),
            1.0,
            phases[i % 4],
        );
        p.density[i] = 1000.0 + f;
        p.pressure[i] = -5.0 * f;
        if phases[i % 4] == Phase::Solid {
            p.depth[i] = 0.001 * f;
        }
    }
    // As the solver does along its spatial sort: ids no longer equal indices.
    let order: Vec<u32> = (0..40).map(|i| (i * 7) % 40).collect();
    p.permute(&order, &mut PermuteScratch::default());
    p
}

fn without_walls(p: &Particles) -> Particles {
    let mut out = Particles::default();
    for i in (0..p.len()).filter(|&i| p.phase[i] != Phase::Boundary) {
        out.push(p.position[i], p.velocity[i], 0.0, p.phase[i]);
        let k = out.len() - 1;
        out.density[k] = p.density[i];
        out.pressure[k] = p.pressure[i];
        out.id[k] = p.id[i];
        out.depth[k] = p.depth[i];
    }
    out
}

#[test]
fn exporters_write_frames_that_read_back() {
    let dir = temp_dir("frames");
    let mut reg = Registry::new();
    register_builtin(&mut reg);
    let p = particles();
    let frame = Frame {
        index: 7,
        time: 0.25,
        steps: 100,
        particles: &p,
        spacing: 0.01,
    };
    let expect = without_walls(&p);
    for params in ["()", "(ascii: true)"] {
        let params: ron::Value = ron::from_str(params).unwrap();
        let mut ply = reg.create::<ExporterKind>("ply", &params).unwrap();
        ply.write(&frame, &dir).unwrap();
        let ply_path = dir.join("particles/frame_00007.ply");
        let head = String::from_utf8_lossy(&std::fs::read(&ply_path).unwrap()[..600]).to_string();
        assert!(head.contains("property uint id\n"), "{head}");
        let back = read_particles_ply(&ply_path).unwrap();
        assert_eq!(back, expect);
        assert_ne!(back.id, (0..back.len() as u32).collect::<Vec<_>>());
        let mut vtk = reg.create::<ExporterKind>("vtk", &params).unwrap();
        vtk.write(&frame, &dir).unwrap();
        let path = dir.join("vtk/frame_00007.vtp");
        let text = std::fs::read(&path).unwrap();
        let text = String::from_utf8_lossy(&text);
        assert!(text.contains("Name=\"TimeValue\""));
        assert!(text.contains("type=\"UInt32\" Name=\"id\""), "{text}");
        assert_eq!(read_particles_vtp(&path).unwrap(), expect);
    }
    let all: ron::Value = ron::from_str("(skip_boundary: false)").unwrap();
    reg.create::<ExporterKind>("ply", &all)
        .unwrap()
        .write(&frame, &dir)
        .unwrap();
    let mut full = p.clone();
    full.mass.iter_mut().for_each(|m| *m = 0.0);
    assert_eq!(
        read_particles_ply(&dir.join("particles/frame_00007.ply")).unwrap(),
        full
    );
    let typo: ron::Value = ron::from_str("(asci: true)").unwrap();
    assert!(reg.create::<ExporterKind>("ply", &typo).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn snapshots_from_before_ids_read_with_ids_in_file_order() {
    let dir = temp_dir("old");
    let path = dir.join("old.ply");
    std::fs::write(
        &path,
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n\
         property float z\nproperty float vx\nproperty float vy\nproperty float vz\n\
         property float density\nproperty float pressure\nproperty uchar phase\nend_header\n\
         0 0 0 0 0 0 1000 0 0\n1 0 0 0 0 0 1000 0 1\n",
    )
    .unwrap();
    assert_eq!(read_particles_ply(&path).unwrap().id, vec![0, 1]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn vtk_frames_are_listed_with_their_times_in_a_pvd() {
    let dir = temp_dir("pvd");
    let _ = std::fs::remove_dir_all(dir.join("vtk"));
    let mut reg = Registry::new();
    register_builtin(&mut reg);
    let mut vtk = reg
        .create::<ExporterKind>("vtk", &ron::Value::Unit)
        .unwrap();
    let p = particles();
    let times = [0.0, 0.0125, 0.05];
    for (index, &time) in times.iter().enumerate() {
        let frame = Frame {
            index: index * 2,
            time,
            steps: 10 * index as u64,
            particles: &p,
            spacing: 0.01,
        };
        vtk.write(&frame, &dir).unwrap();
        let listed = read_pvd(&VtkExporter::series_path(&dir)).unwrap();
        assert_eq!(
            listed.len(),
            index + 1,
            "every frame so far, after each frame"
        );
    }
    let pvd = VtkExporter::series_path(&dir);
    assert_eq!(pvd, dir.join("vtk/particles.pvd"));
    let text = std::fs::read_to_string(&pvd).unwrap();
    assert!(text.contains("<VTKFile type=\"Collection\""), "{text}");
    assert_eq!(text.matches("<DataSet ").count(), 3, "{text}");
    assert!(
        text.contains("timestep=\"0.0125\"") && text.contains("file=\"frame_00002.vtp\""),
        "{text}"
    );
    let listed = read_pvd(&pvd).unwrap();
    let expect: Vec<PvdEntry> = times
        .iter()
        .enumerate()
        .map(|(i, &time)| PvdEntry {
            time,
            file: format!("frame_{:05}.vtp", 2 * i),
        })
        .collect();
    assert_eq!(listed, expect);
    for e in &listed {
        assert!(dir.join("vtk").join(&e.file).exists(), "{}", e.file);
    }
    assert!(!dir.join("vtk/particles.pvd.tmp").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
