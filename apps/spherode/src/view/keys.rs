//! What a key does in the live viewer, from the window's key events or from `--keys`.
//!
//! `--keys` is a comma-separated list applied one per frame, in order, from the first frame
//! (any still pending at the last frame are applied before it is drawn, so the screenshot
//! always shows them): `space`, `.`, `r`, `c`, `b`, `s`, `home`, `backspace`, `esc`, `-`
//! (nothing this frame), and `:` lines as typed in the window (`:set sph.viscosity=0.02`), which run to the next comma
//! outside brackets, so `:set sph.gravity=(0,-9.81,0)` stays one item.

use winit::keyboard::{Key, NamedKey};

/// One thing the user asked for.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// Space: pause or resume every variant.
    TogglePause,
    /// `.`: one step of every variant (pausing first).
    Step,
    /// `r`: the next renderer.
    NextRenderer,
    /// `c`: the next colouring.
    NextColouring,
    /// `b`: show or hide the wall particles.
    ToggleWalls,
    /// `s`: save a screenshot.
    Screenshot,
    /// Home: the camera back where it started.
    ResetCamera,
    /// Backspace: restart every variant from t = 0.
    Restart,
    /// Esc: quit.
    Quit,
    /// A `:` command line, without its colon.
    Command(String),
    /// `-` in a script: no key this frame.
    Nothing,
}

/// The action of a key pressed in the window (outside the command line); `None` for keys
/// that do nothing.
pub fn from_key(key: &Key) -> Option<Action> {
    Some(match key {
        Key::Named(NamedKey::Space) => Action::TogglePause,
        Key::Named(NamedKey::Backspace) => Action::Restart,
        Key::Named(NamedKey::Escape) => Action::Quit,
        Key::Named(NamedKey::Home) => Action::ResetCamera,
        Key::Character(c) => match c.as_str() {
            "." => Action::Step,
            "r" => Action::NextRenderer,
            "c" => Action::NextColouring,
            "b" => Action::ToggleWalls,
            "s" => Action::Screenshot,
            "q" => Action::Quit,
            _ => return None,
        },
        _ => return None,
    })
}

/// Parses a `--keys` script.
pub fn parse_script(script: &str) -> anyhow::Result<Vec<Action>> {
    split_items(script)
        .into_iter()
        .map(|item| {
            let item = item.trim();
            if let Some(line) = item.strip_prefix(':') {
                return Ok(Action::Command(line.trim().to_string()));
            }
            Ok(match item {
                "space" => Action::TogglePause,
                "." => Action::Step,
                "r" => Action::NextRenderer,
                "c" => Action::NextColouring,
                "b" => Action::ToggleWalls,
                "s" => Action::Screenshot,
                "home" => Action::ResetCamera,
                "backspace" => Action::Restart,
                "esc" => Action::Quit,
                "-" => Action::Nothing,
                other => anyhow::bail!(
                    "--keys: unknown key '{}'; known: space . r c b s home backspace esc - :COMMAND",
                    other.chars().take(40).collect::<String>()
                ),
            })
        })
        .collect()
}

/// The items of a script: split on commas outside (), [] and {}; empty items dropped.
fn split_items(script: &str) -> Vec<String> {
    let mut items = Vec::new();
    let mut depth = 0i32;
    let mut cur = String::new();
    for ch in script.chars() {
        match ch {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            ',' if depth <= 0 => {
                items.push(std::mem::take(&mut cur));
                continue;
            }
            _ => {}
        }
        cur.push(ch);
    }
    items.push(cur);
    items.retain(|s| !s.trim().is_empty());
    items
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scripts_parse_with_commands_kept_whole() {
        let a = parse_script("r, c,:set sph.gravity=(0,-1,0),space").unwrap();
        assert_eq!(
            a,
            vec![
                Action::NextRenderer,
                Action::NextColouring,
                Action::Command("set sph.gravity=(0,-1,0)".into()),
                Action::TogglePause,
            ]
        );
        assert!(parse_script("r,zz").is_err());
        assert!(parse_script("").unwrap().is_empty());
    }
}
