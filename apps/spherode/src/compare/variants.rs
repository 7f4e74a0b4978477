//! Parsing `--vary` and enumerating the combinations.

/// One `--vary` axis: a key path and the values to try.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Pipeline key path.
    pub key: String,
    /// Values, as `--set` takes them.
    pub values: Vec<String>,
}

/// Parses `key=v1,v2` strings.
pub fn parse_axes(vary: &[String]) -> anyhow::Result<Vec<Axis>> {
    vary.iter()
        .map(|v| {
            let (key, values) = v
                .split_once('=')
                .ok_or_else(|| anyhow::anyhow!("--vary {v}: expected key.path=value1,value2"))?;
            let values: Vec<String> = values
                .split(',')
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(String::from)
                .collect();
            if values.is_empty() {
                anyhow::bail!("--vary {v}: no values");
            }
            Ok(Axis {
                key: key.to_string(),
                values,
            })
        })
        .collect()
}

/// The cartesian product, first axis slowest.
pub fn combinations(axes: &[Axis]) -> Vec<Vec<(String, String)>> {
    let mut out: Vec<Vec<(String, String)>> = vec![Vec::new()];
    for axis in axes {
        let mut next = Vec::with_capacity(out.len() * axis.values.len());
        for prefix in &out {
            for v in &axis.values {
                let mut c = prefix.clone();
                c.push((axis.key.clone(), v.clone()));
                next.push(c);
            }
        }
        out = next;
    }
    out
}

/// A short name for a combination: the values joined with ` / `.
pub fn label(combo: &[(String, String)]) -> String {
    combo
        .iter()
        .map(|(_, v)| v.as_str())
        .collect::<Vec<_>>()
        .join(" / ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_covers_every_combination() {
        let axes = parse_axes(&["a=1,2".into(), "b=x,y,z".into()]).unwrap();
        let c = combinations(&axes);
        assert_eq!(c.len(), 6);
        assert_eq!(label(&c[0]), "1 / x");
        assert_eq!(label(&c[5]), "2 / z");
        assert!(parse_axes(&["a".into()]).is_err());
        assert!(parse_axes(&["a=".into()]).is_err());
    }
}
