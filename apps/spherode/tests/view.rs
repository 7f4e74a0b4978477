//! Acceptance tests of the live viewer (`spherode view PIPELINE.ron`) in its scripted mode,
//! each under its own Xvfb server with whatever wgpu adapter there is (lavapipe in CI).
//!
//! Without Xvfb or without an adapter a test prints why and skips, unless
//! `SPHERODE_REQUIRE_DISPLAY=1` (or `SPHERODE_REQUIRE_GPU=1`) says it must run, as `.ci/run`
//! does. The scene is `bench_32k` at four times its spacing: 4,096 fluid particles.

mod common;

use common::{fresh_dir, root};
use spherode_core::Image;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};

/// An Xvfb server that stops when dropped.
struct Xvfb {
    child: Child,
    display: String,
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn required(var: &str) -> bool {
    std::env::var(var).is_ok_and(|v| v == "1")
}

/// Starts Xvfb on a free display (it picks one and names it on `-displayfd`), or says why
/// not: a panic when a display is required, `None` (the test skips) otherwise.
fn xvfb(test: &str) -> Option<Xvfb> {
    let spawned = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "1280x800x24",
            "-nolisten",
            "tcp",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn();
    let mut child = match spawned {
        Ok(c) => c,
        Err(e) if required("SPHERODE_REQUIRE_DISPLAY") => {
            panic!("{test}: SPHERODE_REQUIRE_DISPLAY=1 but Xvfb cannot start: {e}")
        }
        Err(e) => {
            eprintln!("skipping {test}: no Xvfb ({e}); apt-get install -y xvfb");
            return None;
        }
    };
    let mut line = String::new();
    let stdout = child.stdout.take().expect("piped stdout");
    let read = BufReader::new(stdout).read_line(&mut line);
    let n = line.trim().to_string();
    if read.is_err() || n.is_empty() || !n.chars().all(|c| c.is_ascii_digit()) {
        let _ = child.kill();
        assert!(
            !required("SPHERODE_REQUIRE_DISPLAY"),
            "{test}: Xvfb named no display ({line:?})"
        );
        eprintln!("skipping {test}: Xvfb named no display");
        return None;
    }
    Some(Xvfb {
        child,
        display: format!(":{n}"),
    })
}

/// True when wgpu finds an adapter (the window's surface needs one); skips or panics like
/// the GPU tests when it does not.
fn adapter(test: &str) -> bool {
    match spherode_gpu::context() {
        Ok(_) => true,
        Err(e) if required("SPHERODE_REQUIRE_GPU") => {
            panic!("{test}: SPHERODE_REQUIRE_GPU=1 but no GPU adapter: {e}")
        }
        Err(e) => {
            eprintln!("skipping {test}: no GPU adapter ({e}); install mesa-vulkan-drivers");
            false
        }
    }
}

/// A display and an adapter, or `None` when the test skips.
fn window_env(test: &str) -> Option<Xvfb> {
    let x = xvfb(test)?;
    adapter(test).then_some(x)
}

/// `spherode view bench_32k.ron` (4,096 fluid particles) in scripted lockstep with `extra`
/// arguments, saving `shot`; returns the output, the image and the sidecar.
fn view(x: &Xvfb, dir: &Path, shot: &str, extra: &[&str]) -> (Output, Image, serde_json::Value) {
    let png: PathBuf = dir.join(shot);
    let pipeline = root().join("pipelines/bench_32k.ron");
    let mut args: Vec<String> = vec![
        "view".into(),
        pipeline.display().to_string(),
        "--set".into(),
        "scene.spacing=0.05".into(),
        "--width".into(),
        "960".into(),
        "--height".into(),
        "540".into(),
        "--steps-per-frame".into(),
        "5".into(),
        "--screenshot".into(),
        png.display().to_string(),
    ];
    args.extend(extra.iter().map(|s| s.to_string()));
    let out = Command::new(env!("CARGO_BIN_EXE_spherode"))
        .args(&args)
        .current_dir(dir)
        .env("DISPLAY", &x.display)
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .expect("spherode runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "spherode view {args:?}: {err}");
    let image = spherode_render::read_png(&png).expect("the screenshot reads back");
    let text = std::fs::read_to_string(png.with_extension("json")).expect("the sidecar");
    let sidecar: serde_json::Value = serde_json::from_str(&text).expect("the sidecar is JSON");
    (out, image, sidecar)
}

/// The rectangle of view `k` from the sidecar: x, y, width, height.
fn rect(sidecar: &serde_json::Value, k: usize) -> [u32; 4] {
    let r = &sidecar["views"][k]["rect"];
    [0, 1, 2, 3].map(|i| r[i].as_u64().expect("rect numbers") as u32)
}

/// Pixels of `img` inside `r`, below the overlay's panel and above the footer: the scene.
fn scene_pixels(img: &Image, r: [u32; 4]) -> Vec<[u8; 4]> {
    let [x0, y0, w, h] = r;
    let mut px = Vec::new();
    for y in (y0 + 160)..(y0 + h).saturating_sub(40) {
        for x in x0..x0 + w {
            px.push(img.pixel(x, y));
        }
    }
    px
}

/// Fraction of pixels that differ by more than a few levels.
fn differing(a: &[[u8; 4]], b: &[[u8; 4]]) -> f64 {
    let n = a
        .iter()
        .zip(b)
        .filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > 8))
        .count();
    n as f64 / a.len().max(1) as f64
}

/// Fraction of pixels in the fluid's blue (the default phase colour).
fn fluid_blue(px: &[[u8; 4]]) -> f64 {
    let n = px
        .iter()
        .filter(|p| p[2] as i32 > p[0] as i32 + 50 && p[2] as i32 > p[1] as i32 + 15)
        .count();
    n as f64 / px.len().max(1) as f64
}

#[test]
fn a_live_run_advances_and_its_screenshot_shows_the_fluid() {
    let Some(x) = window_env("live run") else {
        return;
    };
    let dir = fresh_dir("view", "live");
    let (out, img, side) = view(&x, &dir, "live.png", &["--frames", "6"]);
    assert_eq!((img.width, img.height), (960, 540));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.starts_with("view: 6 frames"), "{stdout}");
    let f = &side["views"][0]["figures"];
    assert_eq!(f["steps"].as_u64(), Some(30), "{side}");
    let t = f["time"].as_f64().expect("time");
    assert!(t > 0.005, "simulated time grew to {t} s");
    assert_eq!(f["fluid"].as_u64(), Some(4096));
    assert!(f["ms"]["total"].as_f64().is_some_and(|ms| ms > 0.0), "{f}");
    let scene = scene_pixels(&img, rect(&side, 0));
    let bg = scene[0];
    let drawn = scene.iter().filter(|p| **p != bg).count() as f64 / scene.len() as f64;
    assert!(drawn > 0.05, "only {drawn:.3} of the scene is drawn");
    let blue = fluid_blue(&scene);
    assert!(blue > 0.03, "only {blue:.4} of the scene is fluid-blue");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_split_view_labels_its_variants_and_differs_where_they_do() {
    let Some(x) = window_env("split view") else {
        return;
    };
    let dir = fresh_dir("view", "split");
    let (_, img, side) = view(
        &x,
        &dir,
        "split.png",
        &["--frames", "4", "--vary", "scene.spacing=0.05,0.07"],
    );
    let views = side["views"].as_array().expect("views");
    assert_eq!(views.len(), 2);
    assert_eq!(views[0]["label"], "0.05");
    assert_eq!(views[1]["label"], "0.07");
    let (a, b) = (rect(&side, 0), rect(&side, 1));
    assert!(
        a[0] + a[2] <= b[0] && a[2] == b[2],
        "side by side: {a:?} {b:?}"
    );
    // One clock: the coarser variant takes fewer, longer steps to the same time.
    let t = |k: usize| views[k]["figures"]["time"].as_f64().expect("time");
    let dt = views[1]["figures"]["dt"].as_f64().expect("dt");
    assert!((t(0) - t(1)).abs() <= dt + 1e-9, "{} vs {}", t(0), t(1));
    let fluid = |k: usize| views[k]["figures"]["fluid"].as_u64().expect("fluid");
    assert!(fluid(1) < fluid(0));
    let diff = differing(&scene_pixels(&img, a), &scene_pixels(&img, b));
    assert!(diff > 0.01, "the two variants look the same ({diff:.4})");

    // The same variant twice draws the same picture twice.
    let (_, same, side) = view(
        &x,
        &dir,
        "same.png",
        &["--frames", "4", "--vary", "sph.viscosity=0.001,0.001"],
    );
    let (a, b) = (rect(&side, 0), rect(&side, 1));
    let diff = differing(&scene_pixels(&same, a), &scene_pixels(&same, b));
    assert!(diff < 0.001, "identical variants differ ({diff:.4})");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn scripted_keys_switch_the_renderer_and_the_colouring() {
    let Some(x) = window_env("keys") else {
        return;
    };
    let dir = fresh_dir("view", "keys");
    let (_, base, s0) = view(&x, &dir, "base.png", &["--frames", "3"]);
    // splat → cpu_splat → hq_splat → sphere_impostor (the registry's order, wrapping): the
    // first two are made to agree, so the test goes on to spheres.
    let (_, rend, s1) = view(&x, &dir, "r.png", &["--frames", "3", "--keys", "r,r,r"]);
    let (_, col, s2) = view(&x, &dir, "c.png", &["--frames", "3", "--keys", "c"]);
    let field =
        |s: &serde_json::Value, k: &str| s["views"][0][k].as_str().unwrap_or("").to_string();
    assert_eq!(field(&s0, "colouring"), "phase");
    assert_eq!(field(&s2, "colouring"), "speed");
    assert_eq!(field(&s0, "renderer"), "splat");
    assert_eq!(field(&s1, "renderer"), "sphere_impostor");
    assert_eq!(field(&s0, "renderer"), field(&s2, "renderer"));
    let r = rect(&s0, 0);
    let b = scene_pixels(&base, r);
    let by_renderer = differing(&b, &scene_pixels(&rend, r));
    let by_colour = differing(&b, &scene_pixels(&col, r));
    assert!(
        by_renderer > 0.005,
        "renderer switch changed {by_renderer:.4}"
    );
    assert!(by_colour > 0.02, "colouring switch changed {by_colour:.4}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn without_a_display_it_says_what_to_run_instead() {
    let dir = fresh_dir("view", "headless");
    let out = Command::new(env!("CARGO_BIN_EXE_spherode"))
        .args(["view"])
        .arg(root().join("pipelines/bench_32k.ron"))
        .args(["--frames", "2", "--screenshot", "x.png"])
        .current_dir(&dir)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .expect("spherode runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(
        err.starts_with("error: spherode view needs a display"),
        "{err}"
    );
    assert!(
        err.contains("spherode run") && err.contains("--frames"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(!dir.join("x.png").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_solver_setting_applies_live_and_a_scene_setting_restarts_the_run() {
    let Some(x) = window_env("live set") else {
        return;
    };
    let dir = fresh_dir("view", "set");
    let notice = |s: &serde_json::Value| s["views"][0]["notice"].as_str().unwrap_or("").to_string();
    let steps = |s: &serde_json::Value| s["views"][0]["figures"]["steps"].as_u64();
    // Two frames of 5 steps, then the viscosity changes: the run goes on from step 10.
    let keys = "-,-,:set sph.viscosity=0.02";
    let (_, _, s) = view(&x, &dir, "visc.png", &["--frames", "4", "--keys", keys]);
    assert!(notice(&s).contains("solver rebuilt at t = "), "{s}");
    assert_eq!(steps(&s), Some(20));
    // The spacing needs a new world: the run restarts with fewer particles and says so.
    let keys = "-,-,:set scene.spacing=0.07";
    let (_, _, s) = view(&x, &dir, "spacing.png", &["--frames", "4", "--keys", keys]);
    assert!(notice(&s).contains("the run restarted"), "{s}");
    assert_eq!(steps(&s), Some(10));
    assert_eq!(s["views"][0]["figures"]["fluid"].as_u64(), Some(1331));
    // A key that does not exist is refused in the overlay, and the run goes on.
    let keys = "-,:set sph.no_such_key=1";
    let (_, _, s) = view(&x, &dir, "bad.png", &["--frames", "3", "--keys", keys]);
    assert!(notice(&s).contains("no_such_key"), "{s}");
    assert_eq!(steps(&s), Some(15));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn scripting_flags_and_too_many_variants_are_refused_before_a_window_opens() {
    let dir = fresh_dir("view", "refusals");
    let pipeline = root().join("pipelines/bench_32k.ron");
    let run = |extra: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_spherode"))
            .arg("view")
            .arg(&pipeline)
            .args(extra)
            .current_dir(&dir)
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .output()
            .expect("spherode runs");
        common::refused(&out)
    };
    assert!(run(&["--keys", "r"]).contains("give --frames N too"));
    assert!(run(&["--steps-per-frame", "2"]).contains("give --frames N too"));
    assert!(run(&["--frames", "2", "--keys", "zz"]).contains("unknown key 'zz'"));
    let five = run(&["--vary", "sph.viscosity=1,2,3,4,5"]);
    assert!(
        five.contains("5 variants; a window shows at most 4"),
        "{five}"
    );
    // A run folder or a cloud is played as it is: no scripting.
    let out = Command::new(env!("CARGO_BIN_EXE_spherode"))
        .arg("view")
        .arg(&dir)
        .args(["--frames", "2"])
        .output()
        .expect("spherode runs");
    assert!(common::refused(&out).contains("need a pipeline (.ron)"));
    std::fs::remove_dir_all(&dir).ok();
}

/// `--video OUT.gif` records every scripted frame: an animated GIF of that many frames whose
/// last frame is the screenshot, and no folder of frames left behind.
#[test]
fn the_scripted_mode_records_a_video_of_its_frames() {
    let Some(x) = window_env("video") else {
        return;
    };
    let dir = fresh_dir("view", "video");
    let gif = dir.join("run.gif");
    let (out, img, _) = view(
        &x,
        &dir,
        "last.png",
        &["--frames", "4", "--video", gif.to_str().unwrap()],
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("run.gif (4 frames, animated GIF"),
        "{stdout}"
    );
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(&gif).expect("the video"))
        .expect("a GIF");
    assert_eq!(
        (decoder.width() as u32, decoder.height() as u32),
        (img.width, img.height)
    );
    let mut frames = 0;
    while decoder.read_next_frame().expect("a frame").is_some() {
        frames += 1;
    }
    assert_eq!(frames, 4, "frames in the GIF");
    let left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".frames-"))
        .collect();
    assert!(left.is_empty(), "frames left behind: {left:?}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_wgpu_run_is_drawn_from_the_solvers_own_buffers() {
    let Some(x) = window_env("wgpu view") else {
        return;
    };
    let dir = fresh_dir("view", "wgpu");
    let gpu = [
        "--set",
        "sph.backend=wgpu",
        "--set",
        "sph.artificial_viscosity=0",
        "--set",
        "sph.integrator.kind=symplectic_euler",
        "--frames",
        "4",
    ];
    let (_, img, side) = view(&x, &dir, "gpu.png", &gpu);
    let v = &side["views"][0];
    assert_eq!(v["renderer"].as_str(), Some("splat"), "{side}");
    assert_eq!(v["on_device"].as_bool(), Some(true), "{side}");
    assert_eq!(v["figures"]["steps"].as_u64(), Some(20), "{side}");
    let scene = scene_pixels(&img, rect(&side, 0));
    let blue = fluid_blue(&scene);
    assert!(blue > 0.03, "only {blue:.4} of the scene is fluid-blue");
    // A renderer that draws on the host reads the particles back and shows the same fluid.
    let mut host = gpu.to_vec();
    host.extend(["--keys", "r"]);
    let (_, cpu, side) = view(&x, &dir, "cpu.png", &host);
    let v = &side["views"][0];
    assert_eq!(v["renderer"].as_str(), Some("cpu_splat"), "{side}");
    assert_eq!(v["on_device"].as_bool(), Some(false), "{side}");
    let blue = fluid_blue(&scene_pixels(&cpu, rect(&side, 0)));
    assert!(
        blue > 0.03,
        "read back: only {blue:.4} of the scene is fluid-blue"
    );
    std::fs::remove_dir_all(&dir).ok();
}
