//! `-o` of `spherode sample` and `spherode render`: a path that would destroy something
//! (the input, a device, a folder, a fifo) or that names a folder is refused before anything
//! is written, and a write that fails leaves no file, temporary or not.

mod common;

use common::{names, refused, spherode_in};
use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A closed box, 12 triangles.
const BOX: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

/// A fresh folder with `box.obj` in it.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("spherode-out-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("box.obj"), BOX).unwrap();
    d
}

/// spherode in `cwd` with writes past 512 bytes failing (EFBIG: `ulimit -f 1`, and SIGXFSZ
/// ignored so the write fails instead of killing the process).
fn spherode_with_small_file_limit(cwd: &Path, args: &[&str]) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg("trap '' XFSZ; ulimit -f 1 && exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_spherode"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("sh runs")
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn sample(d: &Path, out: &str) -> Output {
    spherode_in(d, &["-q", "sample", "box.obj", "-n", "2000", "-o", out])
}

fn render(d: &Path, cloud: &str, out: &str) -> Output {
    let args = [
        "-q",
        "render",
        cloud,
        "--renderer",
        "cpu_splat",
        "--width",
        "64",
    ];
    spherode_in(d, &[&args[..], &["--height", "48", "-o", out]].concat())
}

/// Special nodes to aim `-o` at in `d`: a folder, a fifo and (as root) a copy of /dev/null's
/// device node, so a regression replaces only these and never the real /dev/null.
fn special_nodes(d: &Path) -> Vec<PathBuf> {
    let folder = d.join("folder");
    std::fs::create_dir(&folder).unwrap();
    std::fs::write(folder.join("inside"), "x").unwrap();
    let mut nodes = vec![folder];
    let fifo = d.join("fifo");
    if Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        nodes.push(fifo);
    }
    let null = d.join("null");
    let made = Command::new("mknod")
        .args([null.to_str().unwrap(), "c", "1", "3"])
        .stderr(std::process::Stdio::null())
        .status();
    if made.is_ok_and(|s| s.success()) {
        nodes.push(null);
    }
    nodes
}

fn kind(path: &Path) -> &'static str {
    let t = std::fs::symlink_metadata(path).unwrap().file_type();
    if t.is_dir() {
        "dir"
    } else if t.is_fifo() {
        "fifo"
    } else if t.is_char_device() {
        "device"
    } else {
        "file"
    }
}

#[test]
fn output_equal_to_the_input_is_refused() {
    let d = scratch("same");
    std::fs::create_dir(d.join("sub")).unwrap();
    for out in ["box.obj", "./sub/../box.obj"] {
        let err = refused(&sample(&d, out));
        assert!(err.contains("the output is the input"), "{out}: {err}");
    }
    assert_eq!(std::fs::read_to_string(d.join("box.obj")).unwrap(), BOX);
    ok(&sample(&d, "cloud.ply"));
    let cloud = std::fs::read(d.join("cloud.ply")).unwrap();
    let err = refused(&render(&d, "cloud.ply", "sub/../cloud.ply"));
    assert!(err.contains("the output is the input"), "{err}");
    assert_eq!(std::fs::read(d.join("cloud.ply")).unwrap(), cloud);
    assert_eq!(names(&d), ["box.obj", "cloud.ply", "sub"]);
}

#[test]
fn output_that_is_not_a_regular_file_is_refused() {
    let d = scratch("nodes");
    ok(&sample(&d, "cloud.ply"));
    let nodes = special_nodes(&d);
    let before = names(&d);
    for node in &nodes {
        let was = kind(node);
        let o = node.to_str().unwrap();
        for result in [sample(&d, o), render(&d, "cloud.ply", o)] {
            let err = refused(&result);
            assert!(err.contains("not a regular file"), "{o}: {err}");
            assert_eq!(kind(node), was, "{o} was replaced");
        }
    }
    assert!(Path::new("/dev/null")
        .metadata()
        .unwrap()
        .file_type()
        .is_char_device());
    assert_eq!(names(&d), before, "no temporary files");
}

#[test]
fn output_ending_in_a_slash_is_refused_and_leaves_nothing() {
    let d = scratch("slash");
    ok(&sample(&d, "cloud.ply"));
    for out in ["newdir/", "newdir/."] {
        let err = refused(&sample(&d, out));
        assert!(err.contains("names a folder, not a file"), "{out}: {err}");
        let err = refused(&render(&d, "cloud.ply", out));
        assert!(err.contains("names a folder, not a file"), "{out}: {err}");
    }
    assert_eq!(
        names(&d),
        ["box.obj", "cloud.ply"],
        "no newdir, no newdir.tmp"
    );
}

#[test]
fn a_failed_write_leaves_no_file() {
    let d = scratch("efbig");
    ok(&sample(&d, "cloud.ply"));
    let args = ["-q", "sample", "box.obj", "-n", "20000", "-o", "big.ply"];
    let err = refused(&spherode_with_small_file_limit(&d, &args));
    assert!(
        err.contains("big.ply") && err.contains("too large"),
        "{err}"
    );
    let args = [
        "-q",
        "render",
        "cloud.ply",
        "--renderer",
        "cpu_splat",
        "-o",
        "big.png",
    ];
    let err = refused(&spherode_with_small_file_limit(&d, &args));
    assert!(
        err.contains("big.png") && err.contains("too large"),
        "{err}"
    );
    assert_eq!(names(&d), ["box.obj", "cloud.ply"], "no big.*, no *.tmp");
}
