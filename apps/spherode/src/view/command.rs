//! The window's command line: `:` opens it, Enter runs it, Esc closes it.
//!
//! One command so far, `set KEY=VALUE [KEY=VALUE ...]`, with `--set`'s syntax; pairs are
//! separated by spaces outside brackets, so `set sph.gravity=(0, -9.81, 0)` is one pair.

/// A parsed command line.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// `set`: overrides as `--set` takes them.
    Set(Vec<String>),
}

/// Parses `line` (without its colon).
pub fn parse(line: &str) -> anyhow::Result<Command> {
    let line = line.trim();
    let (verb, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
    match verb {
        "set" => {
            let pairs = split_pairs(rest);
            if pairs.is_empty() {
                anyhow::bail!(":set needs KEY=VALUE, e.g. :set sph.viscosity=0.02");
            }
            if let Some(bad) = pairs.iter().find(|p| !p.contains('=')) {
                anyhow::bail!(":set {bad}: expected KEY=VALUE");
            }
            Ok(Command::Set(pairs))
        }
        "" => anyhow::bail!("empty command; try :set KEY=VALUE"),
        other => anyhow::bail!(
            "unknown command ':{}'; try :set KEY=VALUE",
            other.chars().take(40).collect::<String>()
        ),
    }
}

/// Splits on whitespace outside (), [] and {}.
fn split_pairs(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut depth = 0i32;
    for ch in s.chars() {
        match ch {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            c if c.is_whitespace() && depth <= 0 => {
                if !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
                continue;
            }
            _ => {}
        }
        cur.push(ch);
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_takes_pairs_and_keeps_tuples_whole() {
        assert_eq!(
            parse("set sph.viscosity=0.02  sph.gravity=(0, -1, 0)").unwrap(),
            Command::Set(vec![
                "sph.viscosity=0.02".into(),
                "sph.gravity=(0, -1, 0)".into()
            ])
        );
        assert!(parse("set").is_err());
        assert!(parse("set x").is_err());
        assert!(parse("frobnicate").is_err());
    }
}
