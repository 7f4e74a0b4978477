use super::Pipeline;
use crate::error::{cap, cap_tokens, quote, Error, Result, MESSAGE_CHARS};
use ron::Value;

/// Applies `key.path=value` overrides (the CLI's `--set`) to a pipeline.
///
/// The path walks struct keys and list indices (`scene.fluid.0.max`); a key that does not
/// exist is refused with the keys that do. The value is RON (`0.01`, `(1, 2, 3)`, `true`);
/// anything that does not parse as RON is taken as a string, so `--set
/// sph.neighbor_search.kind=hash_grid` needs no quotes; `()` for an optional section
/// (`--set export.surface=()`) switches it on with its defaults. The result is type-checked
/// as a whole.
pub fn apply_overrides(pipeline: &Pipeline, sets: &[String]) -> Result<Pipeline> {
    if sets.is_empty() {
        return Ok(pipeline.clone());
    }
    let text = ron::to_string(pipeline).expect("pipelines always serialize");
    let mut root: Value = ron::from_str(&text).expect("serialized pipeline parses");
    for set in sets {
        let (path, raw) = set.split_once('=').ok_or_else(|| {
            Error::Invalid(format!("--set {}: expected key.path=value", quote(set)))
        })?;
        let value = match ron::from_str::<Value>(raw) {
            // A bare word parses as a unit value in RON; the user meant a string.
            Ok(Value::Unit) if raw.trim() != "()" => Value::String(raw.to_string()),
            Ok(v) => v,
            Err(_) => Value::String(raw.to_string()),
        };
        // `solids[0].scale` and `solids.0.scale` name the same key.
        let path = path.replace('[', ".").replace(']', "");
        let slot = find_slot(&mut root, &path).map_err(|m| {
            Error::Invalid(format!(
                "--set {}: {}",
                quote(set),
                cap(&cap_tokens(&m), MESSAGE_CHARS)
            ))
        })?;
        *slot = match (&*slot, value) {
            (Value::Option(_), v @ Value::Option(_)) => v,
            // `--set render=()`: an optional section switched on with its defaults, as
            // `render: ()` reads in a file.
            (Value::Option(_), Value::Unit) => {
                Value::Option(Some(Box::new(Value::Map(Default::default()))))
            }
            (Value::Option(_), v) => Value::Option(Some(Box::new(v))),
            (_, v) => v,
        };
    }
    root.into_rust::<Pipeline>().map_err(|e| {
        Error::Invalid(format!(
            "--set {}: {}",
            quote(&sets.join(" --set ")),
            cap(&cap_tokens(&e.to_string()), MESSAGE_CHARS)
        ))
    })
}

fn find_slot<'a>(
    mut node: &'a mut Value,
    path: &str,
) -> std::result::Result<&'a mut Value, String> {
    let mut walked = String::new();
    for seg in path.split('.') {
        if seg.is_empty() {
            return Err(format!("empty segment in key path '{path}'"));
        }
        while let Value::Option(Some(_)) = node {
            let Value::Option(Some(inner)) = node else {
                unreachable!()
            };
            node = inner.as_mut();
        }
        node = match node {
            Value::Map(map) => {
                let key = Value::String(seg.to_string());
                if map.get(&key).is_none() {
                    let known: Vec<String> = map
                        .keys()
                        .filter_map(|k| {
                            if let Value::String(s) = k {
                                Some(s.clone())
                            } else {
                                None
                            }
                        })
                        .collect();
                    return Err(format!(
                        "unknown key '{seg}' under '{}'; known: {}",
                        if walked.is_empty() {
                            "<pipeline>"
                        } else {
                            &walked
                        },
                        known.join(", ")
                    ));
                }
                map.get_mut(&key).expect("checked above")
            }
            Value::Seq(items) => {
                let len = items.len();
                let idx: usize = seg
                    .parse()
                    .map_err(|_| format!("'{walked}' is a list; '{seg}' is not an index"))?;
                items
                    .get_mut(idx)
                    .ok_or_else(|| format!("'{walked}' has {len} entries; no index {idx}"))?
            }
            Value::Option(None) => {
                return Err(format!(
                    "'{walked}' is not set in this pipeline; set the whole section first"
                ))
            }
            _ => {
                return Err(format!(
                    "'{walked}' is a value, not a section; cannot go into '{seg}'"
                ))
            }
        };
        if !walked.is_empty() {
            walked.push('.');
        }
        walked.push_str(seg);
    }
    Ok(node)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::{Backend, FluidBlock};

    #[test]
    fn overrides_reach_nested_keys_and_lists() {
        let mut p = Pipeline::default();
        p.scene.fluid.push(FluidBlock::default());
        let q = apply_overrides(
            &p,
            &[
                "scene.spacing=0.05".into(),
                "sph.neighbor_search.kind=hash_grid".into(),
                "sph.backend=wgpu".into(),
                "scene.fluid[0].max=(0.3, 0.2, 0.1)".into(),
                "run.max_steps=10".into(),
                "name=\"x y\"".into(),
            ],
        )
        .unwrap();
        assert_eq!(q.scene.spacing, 0.05);
        assert_eq!(q.sph.neighbor_search.kind, "hash_grid");
        assert_eq!(q.sph.backend, Backend::Wgpu);
        assert_eq!(q.scene.fluid[0].max, glam::Vec3::new(0.3, 0.2, 0.1));
        assert_eq!(q.run.max_steps, Some(10));
        assert_eq!(q.name, "x y");
    }

    #[test]
    fn unit_switches_an_optional_section_on_with_its_defaults() {
        let p = Pipeline::default();
        let q = apply_overrides(&p, &["export.surface=()".into(), "render=()".into()]).unwrap();
        assert_eq!(q.export.surface, Some(Default::default()));
        assert_eq!(q.render, Some(Default::default()));
        let q = apply_overrides(&q, &["export.surface.format=ply".into()]).unwrap();
        assert_eq!(
            q.export.surface.map(|s| s.format),
            Some(crate::pipeline::SurfaceFormat::Ply)
        );
        let q = apply_overrides(&p, &["export.surface=None".into()]).unwrap();
        assert_eq!(q.export.surface, None);
    }

    #[test]
    fn bad_paths_and_types_are_refused() {
        let p = Pipeline::default();
        let e = apply_overrides(&p, &["sph.spaceing=1".into()])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unknown key 'spaceing'") && e.contains("rest_density"),
            "{e}"
        );
        let e = apply_overrides(&p, &["scene.spacing=abc".into()])
            .unwrap_err()
            .to_string();
        assert!(e.contains("--set"), "{e}");
        assert!(apply_overrides(&p, &["render.width=5".into()]).is_err());
        assert!(apply_overrides(&p, &["nokey".into()]).is_err());
    }
}
