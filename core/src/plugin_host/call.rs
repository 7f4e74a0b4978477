//! Calling across the boundary: error buffers, status codes, C strings and params text.

use crate::error::{Error, Result};
use spherode_plugin_abi::{STATUS_BUFFER_TOO_SMALL, STATUS_ERROR, STATUS_OK, STATUS_PANIC};
use std::ffi::{c_char, c_void, CStr};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Bytes of error message a plugin may write per call.
const ERR_LEN: usize = 1024;

/// What a successful call said: done, or "give me a bigger buffer".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Done {
    /// [`STATUS_OK`].
    Ok,
    /// [`STATUS_BUFFER_TOO_SMALL`].
    TooSmall,
}

/// A plugin-level error naming the library.
pub(crate) fn plugin_error(path: &Path, message: impl Into<String>) -> Error {
    Error::Plugin {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// Calls `f` with a fresh error buffer and turns its status into a `Result`; `stage` and
/// `what` (e.g. `wendland.c2`, `w_batch`) prefix the plugin's message.
pub(crate) fn call(
    path: &Path,
    stage: &str,
    what: &str,
    f: impl FnOnce(*mut c_char, usize) -> i32,
) -> Result<Done> {
    let mut buf = [0 as c_char; ERR_LEN];
    let status = f(buf.as_mut_ptr(), ERR_LEN);
    // The plugin writes at most ERR_LEN bytes with a terminating NUL; force one at the end in
    // case it did not.
    buf[ERR_LEN - 1] = 0;
    let msg = || {
        // SAFETY: NUL-terminated within the buffer (see above).
        let s = unsafe { CStr::from_ptr(buf.as_ptr()) }
            .to_string_lossy()
            .into_owned();
        if s.is_empty() {
            "(no message)".to_string()
        } else {
            s
        }
    };
    match status {
        STATUS_OK => Ok(Done::Ok),
        STATUS_BUFFER_TOO_SMALL => Ok(Done::TooSmall),
        STATUS_ERROR => Err(plugin_error(
            path,
            format!("{stage}: {what} failed: {}", msg()),
        )),
        STATUS_PANIC => Err(plugin_error(path, format!("{stage}: {what} {}", msg()))),
        other => Err(plugin_error(
            path,
            format!("{stage}: {what} returned unknown status {other}"),
        )),
    }
}

/// Reads a NUL-terminated UTF-8 string the plugin owns; `field` names it in the error.
///
/// # Safety
/// `p` must be null or point to a NUL-terminated string that outlives the call.
pub(crate) unsafe fn c_str(path: &Path, p: *const c_char, field: &str) -> Result<String> {
    if p.is_null() {
        return Err(plugin_error(path, format!("{field} is null")));
    }
    // SAFETY: forwarded from the caller.
    let s = unsafe { CStr::from_ptr(p) };
    s.to_str()
        .map(str::to_owned)
        .map_err(|_| plugin_error(path, format!("{field} is not UTF-8")))
}

/// A plugin stage instance: the handle `create` returned, destroyed on drop.
pub(crate) struct Handle {
    pub(crate) ptr: *mut c_void,
    destroy: spherode_plugin_abi::DestroyFn,
    /// The library, for error messages.
    pub(crate) path: PathBuf,
    /// The namespaced stage name.
    pub(crate) name: String,
}

// SAFETY: the ABI's traits require every stage type to be Send + Sync, and the adapters only
// hand out `&mut` access where the stage trait does.
unsafe impl Send for Handle {}
unsafe impl Sync for Handle {}

impl Handle {
    /// Runs a vtable's `create` with `params` as RON text.
    pub(crate) fn create(
        path: &Path,
        name: &str,
        create: spherode_plugin_abi::CreateFn,
        destroy: spherode_plugin_abi::DestroyFn,
        params: &ron::Value,
    ) -> Result<Handle> {
        let text = params_text(params);
        let text = std::ffi::CString::new(text)
            .map_err(|_| plugin_error(path, format!("{name}: params contain a NUL byte")))?;
        let mut out: *mut c_void = std::ptr::null_mut();
        // SAFETY: valid string, buffer and out pointer; the table came from a checked plugin.
        call(path, name, "create", |e, n| unsafe {
            create(text.as_ptr(), e, n, &mut out)
        })?;
        if out.is_null() {
            return Err(plugin_error(
                path,
                format!("{name}: create returned a null handle"),
            ));
        }
        Ok(Handle {
            ptr: out,
            destroy,
            path: path.to_path_buf(),
            name: name.to_string(),
        })
    }
}

impl Drop for Handle {
    fn drop(&mut self) {
        // SAFETY: made by the matching create, dropped once.
        unsafe { (self.destroy)(self.ptr) }
    }
}

/// Writes `params` as RON a plugin can deserialize straight into its settings struct: maps
/// with identifier keys become `(key: value, ...)`, `()` stays `()`.
pub(crate) fn params_text(params: &ron::Value) -> String {
    let mut s = String::new();
    write_value(&mut s, params);
    s
}

fn is_ident(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn write_value(s: &mut String, v: &ron::Value) {
    use ron::Value as V;
    match v {
        V::Map(m) => {
            let struct_like = m.keys().all(|k| matches!(k, V::String(k) if is_ident(k)));
            if struct_like {
                s.push('(');
                for (i, (k, v)) in m.iter().enumerate() {
                    if i > 0 {
                        s.push_str(", ");
                    }
                    if let V::String(k) = k {
                        let _ = write!(s, "{k}: ");
                    }
                    write_value(s, v);
                }
                s.push(')');
            } else {
                s.push('{');
                for (i, (k, v)) in m.iter().enumerate() {
                    if i > 0 {
                        s.push_str(", ");
                    }
                    write_value(s, k);
                    s.push_str(": ");
                    write_value(s, v);
                }
                s.push('}');
            }
        }
        V::Seq(items) => {
            s.push('[');
            for (i, v) in items.iter().enumerate() {
                if i > 0 {
                    s.push_str(", ");
                }
                write_value(s, v);
            }
            s.push(']');
        }
        V::Option(Some(v)) => {
            s.push_str("Some(");
            write_value(s, v);
            s.push(')');
        }
        V::Option(None) => s.push_str("None"),
        V::Unit => s.push_str("()"),
        other => s.push_str(&ron::to_string(other).unwrap_or_else(|_| "()".into())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_become_struct_syntax() {
        let v: ron::Value =
            ron::from_str(r#"(cell_factor: 1.5, tag: "a b", list: [1, 2], o: Some(true))"#)
                .unwrap();
        let t = params_text(&v);
        let back: ron::Value = ron::from_str(&t).unwrap();
        assert_eq!(back, v, "{t}");
        assert!(t.starts_with('(') && t.contains("cell_factor: 1.5"), "{t}");
        assert_eq!(params_text(&ron::Value::Unit), "()");
    }

    #[test]
    fn statuses_map_to_results() {
        let p = Path::new("x.so");
        assert_eq!(call(p, "s", "f", |_, _| STATUS_OK).unwrap(), Done::Ok);
        assert_eq!(
            call(p, "s", "f", |_, _| STATUS_BUFFER_TOO_SMALL).unwrap(),
            Done::TooSmall
        );
        let e = call(p, "s", "f", |b, n| {
            unsafe { spherode_plugin_abi::write_error(b, n, "bad h") };
            STATUS_ERROR
        });
        assert_eq!(
            e.unwrap_err().to_string(),
            "plugin x.so: s: f failed: bad h"
        );
        let e = call(p, "s", "f", |_, _| 42).unwrap_err().to_string();
        assert!(e.contains("unknown status 42"), "{e}");
    }
}
