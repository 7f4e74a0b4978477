//! Error messages quote at most 80 characters of any input token, plus its length: a 5 MB
//! token in an OBJ, a pipeline or a `--set` gives one short line on stderr, exit 1, no panic
//! and no output file.

mod common;

use common::{fresh_dir, names, refused, root, spherode_in};

/// A token of 5 MB (a `--set` is kept to 100 kB, under Linux's limit on one argument).
fn big(c: char) -> String {
    std::iter::repeat_n(c, 5_000_000).collect()
}

/// Asserts a short refusal that shows the cut token and its length.
fn short_refusal(o: &std::process::Output, bytes: usize) -> String {
    let err = refused(o);
    assert!(
        err.len() < 1200,
        "{} bytes of stderr: {}",
        err.len(),
        &err[..300]
    );
    assert!(err.contains(&format!("({bytes} bytes in all)")), "{err}");
    err
}

#[test]
fn a_huge_obj_token_is_quoted_short() {
    let d = fresh_dir("quoting", "obj");
    let x = big('x');
    std::fs::write(
        d.join("v.obj"),
        format!("v 0 0 0\nv 1 0 0\nv {x} 1 0\nf 1 2 3\n"),
    )
    .unwrap();
    std::fs::write(
        d.join("f.obj"),
        format!("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 {x}\n"),
    )
    .unwrap();
    for (mesh, want) in [("v.obj", "v.obj:3:"), ("f.obj", "f.obj:4:")] {
        let err = short_refusal(
            &spherode_in(&d, &["sample", mesh, "-o", "out.ply"]),
            x.len(),
        );
        assert!(err.contains(want), "{err}");
    }
    assert_eq!(names(&d), ["f.obj", "v.obj"]);
}

#[test]
fn a_huge_pipeline_token_is_quoted_short() {
    let d = fresh_dir("quoting", "ron");
    let x = big('x');
    let fluid = "scene: (fluid: [(min: (0.0, 0.0, 0.0), max: (0.1, 0.1, 0.1))])";
    let cases = [
        ("field.ron", format!("({x}: 1)")),
        (
            "bare.ron",
            format!("(sph: (neighbor_search: (kind: {x})), {fluid})"),
        ),
        (
            "stage.ron",
            format!("(sph: (neighbor_search: (kind: \"{x}\")), {fluid})"),
        ),
    ];
    for (file, text) in &cases {
        std::fs::write(d.join(file), text).unwrap();
        let err = short_refusal(&spherode_in(&d, &["validate", file]), x.len());
        assert!(err.contains(file), "{err}");
    }
}

#[test]
fn a_huge_set_is_quoted_short() {
    let d = fresh_dir("quoting", "set");
    let dam = root().join("pipelines/dam_break.ron");
    let dam = dam.to_str().unwrap();
    let y: String = std::iter::repeat_n('y', 100_000).collect();
    for set in [
        format!("scene.spacing={y}"),
        format!("{y}=1"),
        y.clone(),
        format!("sph.neighbor_search.kind={y}"),
    ] {
        let o = spherode_in(&d, &["validate", dam, "--set", &set]);
        let err = refused(&o);
        assert!(
            err.len() < 1200,
            "{} bytes of stderr: {}",
            err.len(),
            &err[..300]
        );
        assert!(err.contains("bytes in all)"), "{err}");
    }
}
