//! `SPHERODE_PLUGIN_PATH`: folders searched for a plugin a pipeline names by a bare name.

use std::path::{Path, PathBuf};

/// The environment variable: a list of folders (`:`-separated, `;` on Windows, as `PATH`).
pub const PLUGIN_PATH_VAR: &str = "SPHERODE_PLUGIN_PATH";

/// The file a bare plugin name (no folder part, e.g. `abrasion` or `libabrasion.so`) stands
/// for in the folders of [`PLUGIN_PATH_VAR`]: in each folder in order, first the name as
/// given, then the platform's library file name for it (`lib<name>.so`, `<name>.dll`,
/// `lib<name>.dylib`). `None` for a name with a folder part, or when no folder has it.
pub fn find_on_plugin_path(name: &Path) -> Option<PathBuf> {
    let var = std::env::var_os(PLUGIN_PATH_VAR)?;
    find_in(name, std::env::split_paths(&var))
}

/// [`find_on_plugin_path`] over the given folders.
fn find_in(name: &Path, folders: impl Iterator<Item = PathBuf>) -> Option<PathBuf> {
    let mut parts = name.components();
    let bare = matches!(
        (parts.next(), parts.next()),
        (Some(std::path::Component::Normal(_)), None)
    );
    if !bare {
        return None;
    }
    let stem = name.to_str()?;
    let library = format!(
        "{}{stem}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    );
    folders
        .filter(|d| !d.as_os_str().is_empty())
        .flat_map(|d| [d.join(stem), d.join(&library)])
        .find(|f| f.is_file())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bare_names_are_found_as_given_or_as_library_files() {
        let dir = std::env::temp_dir().join(format!("spherode-plugin-path-{}", std::process::id()));
        let (a, b) = (dir.join("a"), dir.join("b"));
        std::fs::create_dir_all(&a).unwrap();
        std::fs::create_dir_all(&b).unwrap();
        let lib = format!(
            "{}demo{}",
            std::env::consts::DLL_PREFIX,
            std::env::consts::DLL_SUFFIX
        );
        std::fs::write(b.join(&lib), b"x").unwrap();
        std::fs::write(b.join("exact.so"), b"x").unwrap();
        let folders = || vec![a.clone(), b.clone()].into_iter();
        assert_eq!(find_in(Path::new("demo"), folders()), Some(b.join(&lib)));
        assert_eq!(
            find_in(Path::new("exact.so"), folders()),
            Some(b.join("exact.so"))
        );
        assert_eq!(find_in(Path::new("missing"), folders()), None);
        assert_eq!(
            find_in(Path::new("b/exact.so"), folders()),
            None,
            "not bare"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
