//! End-to-end tests of the plugin host: the example plugins are built as real cdylibs, loaded
//! through libloading, and used through the registry exactly as a pipeline would.

use glam::{Vec3, Vec3A};
use spherode_core::plugin_host::{load_plugin, load_plugins};
use spherode_core::registry::{KernelKind, NeighborSearchKind, SamplerKind};
use spherode_core::{Error, Mesh, Neighborhoods, NormalSource, Origin, Registry, SampleRequest};
use std::path::{Path, PathBuf};

/// The plugin crates these tests load.
const CRATES: [&str; 6] = [
    "spherode-plugin-wendland",
    "spherode-plugin-cell-list",
    "spherode-testplugin-kit",
    "spherode-testplugin-next-abi",
    "spherode-testplugin-bad-size",
    "spherode-testplugin-no-entry",
];

/// The library file of crate `stem` (underscored), e.g. `spherode_plugin_wendland`; every
/// crate of [`CRATES`] is built in one cargo call the first time.
fn lib(stem: &str) -> PathBuf {
    spherode_tests::plugin_libs::build(&CRATES).join(format!(
        "{}{stem}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    ))
}

fn wendland() -> PathBuf {
    lib("spherode_plugin_wendland")
}

/// The message of a plugin error, checking it names `path`.
fn plugin_message(err: Error, path: &Path) -> String {
    match err {
        Error::Plugin { path: p, message } => {
            assert_eq!(p, path, "the error names the library");
            message
        }
        other => panic!("expected Error::Plugin, got {other:?}"),
    }
}

fn unit() -> ron::Value {
    ron::Value::Unit
}

fn params(text: &str) -> ron::Value {
    ron::from_str(text).expect("test params are valid RON")
}

/// The analytic Wendland C2 kernel, written independently of the plugin.
fn wendland_w(r: f64, h: f64) -> f64 {
    let q = r / h;
    if q >= 1.0 {
        0.0
    } else {
        21.0 / (2.0 * std::f64::consts::PI * h.powi(3)) * (1.0 - q).powi(4) * (1.0 + 4.0 * q)
    }
}

#[test]
fn wendland_loads_registers_namespaced_and_matches_the_formula() {
    let mut reg = Registry::new();
    let path = wendland();
    let loaded = load_plugin(&path, &mut reg).expect("load wendland");
    assert_eq!(loaded.name, "wendland");
    assert_eq!(loaded.stages, vec![("kernel", "wendland.c2".to_string())]);
    assert_eq!(
        reg.origin::<KernelKind>("wendland.c2"),
        Some(&Origin::Plugin(path.clone()))
    );
    let listed = reg.list();
    let info = listed
        .iter()
        .find(|s| s.name == "wendland.c2")
        .expect("listed");
    assert!(info.summary.contains("Wendland C2"), "{}", info.summary);

    let k = reg
        .create::<KernelKind>("wendland.c2", &unit())
        .expect("create wendland.c2");
    assert_eq!(k.name(), "wendland.c2");
    assert_eq!(k.support(), 1.0);
    let h = 0.04f32;
    // Normalization by midpoint quadrature over the support ball.
    let n = 2000;
    let dr = h as f64 / n as f64;
    let integral: f64 = (0..n)
        .map(|i| {
            let r = (i as f64 + 0.5) * dr;
            4.0 * std::f64::consts::PI * r * r * k.w(r as f32, h) as f64 * dr
        })
        .sum();
    assert!((integral - 1.0).abs() < 1e-4, "∫W dV = {integral}");
    for q in [0.0, 0.1, 0.33, 0.5, 0.77, 0.99, 1.0, 1.5] {
        let r = q * h;
        let want = wendland_w(r as f64, h as f64);
        let got = k.w(r, h) as f64;
        assert!(
            (got - want).abs() <= 1e-5 * wendland_w(0.0, h as f64),
            "q={q}: {got} vs {want}"
        );
    }
    // The gradient points from j to i and has the radial derivative's magnitude.
    let r = Vec3A::new(0.3, -0.2, 0.1) * h;
    let g = k.grad_w(r, h);
    let e = 1e-4 * h as f64;
    let len = r.length() as f64;
    let dwdr = (wendland_w(len + e, h as f64) - wendland_w(len - e, h as f64)) / (2.0 * e);
    let want = r.normalize() * dwdr as f32;
    assert!((g - want).length() < 1e-3 * want.length(), "{g} vs {want}");
    assert!(k.laplacian_w(0.0, h) < 0.0 && k.laplacian_w(0.9 * h, h) > 0.0);

    let wgsl = k.wgsl().expect("wendland ships WGSL");
    for f in [
        "fn kernel_w(",
        "fn kernel_grad_w(",
        "fn kernel_laplacian_w(",
    ] {
        assert!(wgsl.contains(f), "WGSL lacks {f}");
    }
}

#[test]
fn batch_calls_fill_caller_owned_slices() {
    let mut reg = Registry::new();
    let loaded = load_plugin(&wendland(), &mut reg).unwrap();
    let k = loaded.create_kernel("wendland.c2", &unit()).unwrap();
    let h = 0.1;
    let r: Vec<f32> = (0..100).map(|i| i as f32 * 0.0011).collect();
    let mut out = vec![0.0; r.len()];
    k.try_w_batch(&r, h, &mut out).unwrap();
    for (ri, o) in r.iter().zip(&out) {
        let want = wendland_w(*ri as f64, h as f64);
        assert!(
            (*o as f64 - want).abs() < 1e-5 * wendland_w(0.0, h as f64),
            "{o} vs {want}"
        );
    }
    let mut short = vec![0.0; 3];
    assert!(
        k.try_w_batch(&r, h, &mut short).is_err(),
        "length mismatch is refused"
    );
}

#[test]
fn missing_file_is_refused() {
    let path = spherode_tests::temp_dir("plugin-missing").join("libnothing.so");
    let msg = plugin_message(load_plugin(&path, &mut Registry::new()).unwrap_err(), &path);
    assert!(msg.contains("no such file"), "{msg}");
}

#[test]
fn a_file_that_is_not_a_library_is_refused() {
    let path = spherode_tests::temp_dir("plugin-garbage").join("libgarbage.so");
    std::fs::write(
        &path,
        b"this is not an ELF file, just text pretending\n".repeat(50),
    )
    .unwrap();
    let msg = plugin_message(load_plugin(&path, &mut Registry::new()).unwrap_err(), &path);
    assert!(msg.contains("not a loadable library"), "{msg}");
}

#[test]
fn a_library_without_the_entry_symbol_is_refused() {
    let path = lib("spherode_testplugin_no_entry");
    let msg = plugin_message(load_plugin(&path, &mut Registry::new()).unwrap_err(), &path);
    assert!(
        msg.contains("no entry symbol `spherode_plugin_entry`"),
        "{msg}"
    );
}

#[test]
fn the_next_abi_version_is_refused_naming_both_versions() {
    let path = lib("spherode_testplugin_next_abi");
    let v = spherode_plugin_abi::ABI_VERSION;
    let msg = plugin_message(load_plugin(&path, &mut Registry::new()).unwrap_err(), &path);
    assert!(msg.contains("ABI version mismatch"), "{msg}");
    assert!(msg.contains(&format!("ABI version {}", v + 1)), "{msg}");
    assert!(msg.contains(&format!("speaks version {v}")), "{msg}");
}

#[test]
fn a_table_of_another_size_is_refused() {
    let path = lib("spherode_testplugin_bad_size");
    let msg = plugin_message(load_plugin(&path, &mut Registry::new()).unwrap_err(), &path);
    assert!(msg.contains("PluginInfo size mismatch"), "{msg}");
    assert!(msg.contains("table is 32 bytes"), "{msg}");
}

#[test]
fn create_failing_on_bad_params_shows_the_plugins_message() {
    let mut reg = Registry::new();
    load_plugins(&[wendland(), lib("spherode_plugin_cell_list")], &mut reg).unwrap();
    let e = reg
        .create::<KernelKind>("wendland.c2", &params("(h: 2.0)"))
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("wendland.c2: create failed: wendland.c2 takes no params"),
        "{e}"
    );
    let e = reg
        .create::<NeighborSearchKind>("cell_list.grid", &params("(cell_factor: 0.5)"))
        .err()
        .unwrap();
    let e = e.to_string();
    assert!(
        e.contains("cell_factor must be at least 1") && e.contains("got 0.5"),
        "{e}"
    );
    let e = reg
        .create::<NeighborSearchKind>("cell_list.grid", &params("(cel_factor: 2.0)"))
        .err()
        .unwrap();
    assert!(e.to_string().contains("cel_factor"), "{e}");
}

#[test]
fn a_panic_inside_a_plugin_is_reported_and_the_host_survives() {
    let mut reg = Registry::new();
    let path = lib("spherode_testplugin_kit");
    let kit = load_plugin(&path, &mut reg).unwrap();

    // Kernel: the creation probe calls into the plugin, which panics.
    let msg = plugin_message(
        kit.create_kernel("testkit.panics", &unit()).err().unwrap(),
        &path,
    );
    assert!(
        msg.contains("testkit.panics: w_batch panicked: testkit kernel refuses"),
        "{msg}"
    );

    // Neighbor search: the fallible call reports, the trait call leaves a valid answer.
    let mut search = kit
        .create_neighbor_search("testkit.panics", &unit())
        .unwrap();
    let pos = [Vec3A::ZERO, Vec3A::X, Vec3A::Y];
    let mut out = Neighborhoods::default();
    let msg = plugin_message(search.try_find(&pos, 0.5, &mut out).unwrap_err(), &path);
    assert!(
        msg.contains("find panicked: testkit search refuses 3 points"),
        "{msg}"
    );
    let mut boxed = reg
        .create::<NeighborSearchKind>("testkit.panics", &unit())
        .unwrap();
    boxed.find(&pos, 0.5, &mut out);
    assert_eq!(out.len(), 3);
    assert_eq!((out.of(0), out.of(2)), (&[0u32][..], &[2u32][..]));

    // Sampler: the error comes back through the Result.
    let sampler = reg
        .create::<SamplerKind>("testkit.panics", &unit())
        .unwrap();
    let e = sampler
        .sample(&quad(), &request(4))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("sample panicked: testkit sampler refuses"),
        "{e}"
    );

    // The host and the plugin go on working after all that.
    let ok = reg
        .create::<SamplerKind>("testkit.round_robin", &unit())
        .unwrap();
    assert_eq!(ok.sample(&quad(), &request(10)).unwrap().cloud.len(), 10);
}

#[test]
fn two_plugins_registering_the_same_name_are_refused() {
    let mut reg = Registry::new();
    let first = wendland();
    load_plugin(&first, &mut reg).unwrap();
    let copy = spherode_tests::temp_dir("plugin-dup").join("libwendland_again.so");
    std::fs::copy(&first, &copy).unwrap();
    let msg = plugin_message(load_plugin(&copy, &mut reg).unwrap_err(), &copy);
    assert!(
        msg.contains("kernel 'wendland.c2' is already registered by plugin"),
        "{msg}"
    );
    assert!(
        msg.contains(&first.display().to_string()),
        "names the first library: {msg}"
    );
    assert_eq!(
        reg.origin::<KernelKind>("wendland.c2"),
        Some(&Origin::Plugin(first))
    );
}

fn brute_force(pos: &[Vec3A], r: f32) -> Vec<Vec<u32>> {
    (0..pos.len())
        .map(|i| {
            (0..pos.len() as u32)
                .filter(|&j| pos[i].distance_squared(pos[j as usize]) < r * r)
                .collect()
        })
        .collect()
}

#[test]
fn the_cell_list_plugin_finds_what_brute_force_finds() {
    let mut reg = Registry::new();
    let path = lib("spherode_plugin_cell_list");
    load_plugin(&path, &mut reg).unwrap();
    assert_eq!(
        reg.origin::<NeighborSearchKind>("cell_list.grid"),
        Some(&Origin::Plugin(path))
    );
    let pos: Vec<Vec3A> = (0..1500)
        .map(|i| {
            let f = |a: f64| (i as f64 * a).fract() as f32;
            Vec3A::new(
                f(0.754_877_666),
                0.6 * f(0.569_840_29),
                0.4 * f(0.362_994_7),
            )
        })
        .collect();
    let mut search = reg
        .create::<NeighborSearchKind>("cell_list.grid", &params("(cell_factor: 1.5)"))
        .unwrap();
    let mut out = Neighborhoods::default();
    // Twice: the second call reuses the grown buffers (the first grows past the initial guess).
    for radius in [0.12, 0.05] {
        search.find(&pos, radius, &mut out);
        let want = brute_force(&pos, radius);
        assert_eq!(out.len(), pos.len());
        for (i, w) in want.iter().enumerate() {
            assert_eq!(out.of(i), w.as_slice(), "point {i}, radius {radius}");
        }
    }
}

/// A unit square in the y = 0 plane, facing +y, as two triangles.
fn quad() -> Mesh {
    Mesh {
        positions: vec![Vec3::ZERO, Vec3::Z, Vec3::new(1.0, 0.0, 1.0), Vec3::X],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
        ..Mesh::default()
    }
}

fn request(count: usize) -> SampleRequest {
    SampleRequest {
        count,
        spacing: None,
        seed: 7,
        normals: NormalSource::Face,
    }
}

#[test]
fn a_plugin_sampler_fills_host_arrays_deterministically() {
    let mut reg = Registry::new();
    load_plugin(&lib("spherode_testplugin_kit"), &mut reg).unwrap();
    let s = reg
        .create::<SamplerKind>("testkit.round_robin", &unit())
        .unwrap();
    // More points than the host's first guess of room, so the retry protocol runs.
    let a = s.sample(&quad(), &request(3000)).unwrap();
    assert_eq!(a.cloud.len(), 3000);
    assert_eq!(a.report.triangles_used, 2);
    for (p, n) in a.cloud.positions.iter().zip(&a.cloud.normals) {
        assert!(
            p.y.abs() < 1e-6 && (0.0..=1.0).contains(&p.x) && (0.0..=1.0).contains(&p.z),
            "{p}"
        );
        assert!((*n - Vec3::Y).length() < 1e-6, "{n}");
    }
    assert_eq!(
        s.sample(&quad(), &request(3000)).unwrap(),
        a,
        "same seed, same points"
    );
    let mut bad = quad();
    bad.triangles.push([0, 1, 9]);
    assert!(s
        .sample(&bad, &request(3))
        .unwrap_err()
        .to_string()
        .contains("indexes past"));
}

#[test]
fn a_pipeline_names_its_plugins_and_their_stages() {
    let path = wendland();
    let text = format!(
        r#"(name: "wendland_demo", plugins: [{:?}], sph: (kernels: (density: "wendland.c2")))"#,
        path.display().to_string()
    );
    let p = spherode_core::pipeline::parse_pipeline(&text, Path::new("inline.ron"));
    let p = match p {
        Ok(p) => p,
        Err(e) => panic!("pipeline parses: {e}"),
    };
    assert_eq!(p.plugins, vec![path.clone()]);
    let mut reg = Registry::new();
    let loaded = load_plugins(&p.plugins, &mut reg).unwrap();
    assert_eq!(loaded[0].path, path);
    assert!(reg
        .check::<KernelKind>(p.sph.kernels.density.kind())
        .is_ok());
}

#[test]
fn a_pipeline_using_wendland_c2_runs_on_the_cpu_solver() {
    use spherode_core::Solver;
    let mut p = spherode_core::pipeline::load_pipeline(&spherode_tests::root_file(
        "pipelines/hydrostatic.ron",
    ))
    .expect("hydrostatic pipeline");
    p.plugins = vec![wendland()];
    p.sph.kernels.density = "wendland.c2".into();
    p.sph.kernels.pressure = "wendland.c2".into();
    let mut reg = Registry::new();
    spherode_sph::register_builtin(&mut reg);
    load_plugins(&p.plugins, &mut reg).unwrap();
    spherode_core::pipeline::validate_stages(&p, &reg).unwrap();
    let (mut world, mut solver) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
    let n = world.particles.len();
    // A tank at rest settles without blowing up, with the plugin's kernel doing the density
    // and pressure work. Wendland C2 at h = 2 spacings under-counts density by ~3 % on the
    // initial lattice, so the tank first sags (speeds stay below the 1.4 m/s of a free fall
    // over its 10 cm height) and then recovers its rest density.
    let mut last = None;
    for step in 0..300 {
        let s = solver.step(&mut world).expect("step");
        assert!(s.max_speed < 1.4, "step {step}: max speed {}", s.max_speed);
        assert!(
            s.density_error < 0.1,
            "step {step}: density error {}",
            s.density_error
        );
        last = Some(s);
    }
    let last = last.unwrap();
    assert!(
        last.density_error < 0.05,
        "settled density error {}",
        last.density_error
    );
    assert_eq!(world.particles.len(), n);
    assert!(world.time > 0.03, "simulated {} s", world.time);
}

/// Mean position and density of the fluid.
fn fluid_summary(w: &spherode_core::World) -> (Vec3, f32) {
    let p = &w.particles;
    let fluid: Vec<usize> = (0..p.len())
        .filter(|&i| p.phase[i] == spherode_core::Phase::Fluid)
        .collect();
    let com = fluid
        .iter()
        .map(|&i| Vec3::from(p.position[i]))
        .sum::<Vec3>()
        / fluid.len() as f32;
    let rho = fluid.iter().map(|&i| p.density[i]).sum::<f32>() / fluid.len() as f32;
    (com, rho)
}

/// The wgpu and CPU solvers for `p`, each on its own copy of the start world.
type Backends = (
    spherode_gpu::sph::WgpuSolver,
    spherode_core::World,
    spherode_sph::CpuSolver,
    spherode_core::World,
);

fn backends(p: &spherode_core::Pipeline, reg: &Registry) -> Backends {
    let setup = spherode_sph::SphSetup::resolve(p, reg).unwrap();
    let start = spherode_sph::build_world(&setup, &[]).unwrap();
    let gpu =
        spherode_gpu::sph::WgpuSolver::new(setup, &start).expect("wgpu solver with wendland.c2");
    let cpu = spherode_sph::CpuSolver::from_pipeline(p, reg).unwrap();
    (gpu, start.clone(), cpu, start)
}

#[test]
fn wendland_c2_runs_on_wgpu_through_its_wgsl_and_agrees_with_the_cpu() {
    use spherode_core::Solver;
    // The GPU tests' small dam break, with the plugin kernel for density and pressure.
    let mut p = spherode_core::pipeline::parse_pipeline(
        spherode_tests::SMALL_DAM,
        Path::new("wendland_dam.ron"),
    )
    .unwrap();
    p.sph.kernels.density = "wendland.c2".into();
    p.sph.kernels.pressure = "wendland.c2".into();
    p.plugins = vec![wendland()];
    let mut reg = Registry::new();
    spherode_sph::register_builtin(&mut reg);
    load_plugins(&p.plugins, &mut reg).unwrap();
    let adapter = spherode_gpu::context().err().map(|e| e.to_string());
    if !spherode_tests::gpu_available_or_skip("wendland_c2_runs_on_wgpu", adapter.as_deref()) {
        return;
    }

    // Density role (kernel_w): on the initial lattice, a fluid particle farther than h from
    // every wall and the free surface has ρ = m Σ W(|x_i − x_j|) over lattice offsets, computed
    // here from the formula. The wgpu solver's first step (density at the start positions)
    // and the CPU solver's evaluation must both give it.
    p.sph.reorder_every = 0; // particle i stays particle i
    let (mut gpu, mut gw, mut cpu, mut cw) = backends(&p, &reg);
    gpu.step(&mut gw).unwrap();
    gpu.sync(&mut gw).unwrap();
    cpu.evaluate(&mut cw);
    let (s, h) = (
        p.scene.spacing as f64,
        (p.sph.support_ratio * p.scene.spacing) as f64,
    );
    // ρ_i = m_i Σ_j W(|x_i − x_j|) over the particles as placed (lattice mass, hydrostatic
    // compression), from the formula.
    let summed = |i: usize| -> f64 {
        let q = &cw.particles;
        let xi = q.position[i];
        (0..q.len())
            .map(|j| q.mass[i] as f64 * wendland_w((xi - q.position[j]).length() as f64, h))
            .sum()
    };
    let _ = s;
    let block = &p.scene.fluid[0];
    let (lo, hi) = (
        Vec3A::from(block.min) + 1.01 * h as f32,
        Vec3A::from(block.max) - 1.01 * h as f32,
    );
    let mut compared = 0;
    for i in 0..cw.particles.len() {
        let x = cw.particles.position[i];
        if cw.particles.phase[i] != spherode_core::Phase::Fluid
            || x.cmplt(lo).any()
            || x.cmpgt(hi).any()
        {
            continue;
        }
        let lattice = summed(i);
        for (backend, rho) in [
            ("cpu", cw.particles.density[i]),
            ("wgpu", gw.particles.density[i]),
        ] {
            let rel = (rho as f64 - lattice).abs() / lattice;
            assert!(
                rel < 1e-4,
                "{backend}: particle {i} at {x}: ρ = {rho}, lattice sum {lattice:.3}"
            );
        }
        compared += 1;
    }
    assert!(compared >= 10, "only {compared} interior particles");

    // Pressure role (kernel_grad_w): the flows agree as closely as with built-in kernels.
    p.sph.kernels.density = "poly6".into();
    let (mut gpu, mut gw, mut cpu, mut cw) = backends(&p, &reg);
    for _ in 0..300 {
        gpu.step(&mut gw).expect("gpu step");
        cpu.step(&mut cw).expect("cpu step");
    }
    gpu.sync(&mut gw).unwrap();
    let ((gc, gr), (cc, cr)) = (fluid_summary(&gw), fluid_summary(&cw));
    eprintln!("wendland.c2 pressure after 300 steps: com cpu {cc} gpu {gc}; density cpu {cr:.2} gpu {gr:.2}");
    assert!(
        (gc - cc).length() < 0.02 * 0.08,
        "centres of mass differ: {cc} vs {gc}"
    );
    assert!(
        (gr - cr).abs() < 0.01 * 1000.0,
        "mean densities differ: {cr} vs {gr}"
    );
    let setup = spherode_sph::SphSetup::resolve(&p, &reg).unwrap();
    let start_com = fluid_summary(&spherode_sph::build_world(&setup, &[]).unwrap()).0;
    assert!(
        cc.y < start_com.y,
        "the column falls: {} → {}",
        start_com.y,
        cc.y
    );
}
