//! `spherode stages`: what the registry holds, so users know the names a pipeline may use.

use crate::out::outln;
use spherode_core::plugin_host::ABI_VERSION;
use spherode_core::{Origin, Registry};

/// Prints every stage by kind, with its origin for plugin stages: the library and the ABI
/// version it speaks (always this spherode's: a plugin of another version is refused).
pub fn run(reg: &Registry) -> anyhow::Result<()> {
    let mut kind = "";
    for info in reg.list() {
        if info.kind != kind {
            kind = info.kind;
            outln!("{kind}:")?;
        }
        let origin = match &info.origin {
            Origin::Builtin => String::new(),
            Origin::Plugin(p) => {
                format!("  [{kind} from plugin {}, ABI {ABI_VERSION}]", p.display())
            }
        };
        outln!("  {:<22} {}{}", info.name, info.summary, origin)?;
    }
    Ok(())
}
