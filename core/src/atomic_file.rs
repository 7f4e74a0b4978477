//! Writing files so that a killed process never leaves a torn one.
//!
//! Content goes to `name.tmp` beside the target and is renamed over it once complete; a
//! rename within one directory is atomic on every platform spherode runs on. Whatever fails
//! after the temporary file is created (the write, the flush, the sync, the rename), the
//! temporary file is removed before the error is returned.
//!
//! Only a regular file (or nothing) is ever replaced: a target that is a folder, a device
//! (`/dev/null`), a fifo or a socket is refused before anything is written, since renaming a
//! regular file over it would replace the node itself (or fail and leave the temporary file).

use crate::error::{Error, Result};
use std::fs::File;
use std::io::{BufWriter, ErrorKind, Write};
use std::path::{is_separator, Path, PathBuf};

/// Writes `path` atomically: `write` fills a buffered writer on a temporary file, which is
/// flushed, synced and renamed over `path` only if `write` succeeded.
pub fn write_atomic<F>(path: &Path, write: F) -> Result<()>
where
    F: FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
{
    check_target(path)?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    let tmp = temp_path(path);
    let result = (|| {
        let mut w = BufWriter::new(File::create(&tmp)?);
        write(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_data()?;
        drop(file);
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

/// Writes a byte slice atomically.
pub fn write_bytes_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic(path, |w| w.write_all(bytes))
}

/// Checks that [`write_atomic`] may write `path`: it names a file (not `dir/`, `.` or `..`)
/// and is either absent or a regular file (a link to one counts). Callers that do long work
/// before writing call it first, so a bad output path fails before the work.
pub fn check_target(path: &Path) -> Result<()> {
    let refuse =
        |kind: ErrorKind, why: String| Err(Error::io(path, std::io::Error::new(kind, why)));
    let text = path.as_os_str().to_string_lossy();
    // `file_name` is `None` for "", ".", ".." and "x/.."; "x/" and "x/." still have one.
    let names_folder = path.file_name().is_none()
        || text.ends_with(is_separator)
        || text
            .strip_suffix('.')
            .is_some_and(|t| t.ends_with(is_separator));
    if names_folder {
        return refuse(
            ErrorKind::InvalidInput,
            "names a folder, not a file; give a file name (e.g. dir/name.ext)".into(),
        );
    }
    match std::fs::metadata(path) {
        Ok(meta) if !meta.is_file() => refuse(
            ErrorKind::AlreadyExists,
            format!(
                "exists and is {}, not a regular file; refusing to replace it",
                describe(&meta.file_type())
            ),
        ),
        _ => Ok(()),
    }
}

/// What kind of file system node `t` is, for messages: "a folder", "a device", ...
pub fn describe(t: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_block_device() || t.is_char_device() {
            return "a device";
        }
        if t.is_fifo() {
            return "a fifo";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a folder"
    } else if t.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
}

fn temp_path(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".tmp");
    path.with_file_name(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("spherode-atomic-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Every name in `dir`, sorted.
    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn failed_write_leaves_no_file() {
        let dir = scratch("failed");
        let path = dir.join("x.txt");
        let r = write_atomic(&path, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("boom"))
        });
        assert!(r.is_err());
        assert!(!path.exists());
        assert!(!temp_path(&path).exists());
        write_bytes_atomic(&path, b"whole").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"whole");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_path_ending_in_a_slash_is_refused_and_leaves_nothing() {
        let dir = scratch("slash");
        for name in ["newdir/", "newdir/.", "newdir/.."] {
            let path = PathBuf::from(format!("{}/{name}", dir.display()));
            let e = write_bytes_atomic(&path, b"x").unwrap_err().to_string();
            assert!(e.contains("names a folder"), "{name}: {e}");
        }
        assert!(names(&dir).is_empty(), "{:?}", names(&dir));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_folder_or_device_is_not_replaced() {
        let dir = scratch("node");
        let sub = dir.join("sub");
        std::fs::create_dir(&sub).unwrap();
        let e = write_bytes_atomic(&sub, b"x").unwrap_err().to_string();
        assert!(e.contains("a folder, not a regular file"), "{e}");
        assert!(sub.is_dir());
        assert_eq!(names(&dir), ["sub"]);
        let null = Path::new("/dev/null");
        if null.exists() {
            let e = check_target(null).unwrap_err().to_string();
            assert!(e.contains("a device"), "{e}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_rename_removes_the_temporary_file() {
        // The target's parent is a file, so the temporary file cannot even be created; and a
        // target that turns into a folder between the check and the rename fails the rename.
        let dir = scratch("rename");
        let file = dir.join("f");
        std::fs::write(&file, b"").unwrap();
        assert!(write_bytes_atomic(&file.join("x"), b"x").is_err());
        let target = dir.join("t");
        let r = write_atomic(&target, |w| {
            std::fs::create_dir(&target)?;
            std::fs::write(target.join("inside"), b"")?;
            w.write_all(b"x")
        });
        assert!(r.is_err());
        assert_eq!(names(&dir), ["f", "t"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
