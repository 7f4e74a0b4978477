//! `spherode plugin new NAME --kind KIND`: writes a plugin crate that builds as it is — a
//! `Cargo.toml` on `spherode-plugin-abi`, a `src/lib.rs` with a small working stage of the
//! kind, and a test of its table — so writing a plugin starts from something that loads.

mod templates;
mod templates_sim;

use crate::out::outln;
use anyhow::{bail, Context};
use clap::{Args, Subcommand};
use std::path::{Path, PathBuf};

/// `spherode plugin …`.
#[derive(Subcommand)]
pub enum PluginCommand {
    /// Write a new plugin crate, ready to `cargo build --release`.
    New(NewArgs),
}

/// Arguments of `spherode plugin new`.
#[derive(Args)]
pub struct NewArgs {
    /// The plugin's name: letters, digits and `_`; it prefixes its stage names.
    pub name: String,
    /// The stage kind to start with: integrator, eos, pressure_solver, erosion, kernel,
    /// exporter or renderer.
    #[arg(long)]
    pub kind: String,
    /// Folder to create the crate in (it gets a subfolder NAME); default the current one.
    #[arg(long, default_value = ".")]
    pub dir: PathBuf,
    /// The spherode-plugin-abi crate to depend on by path; default the one this spherode
    /// was built from. (A crate published elsewhere can replace the path afterwards.)
    #[arg(long, value_name = "PATH")]
    pub abi: Option<PathBuf>,
}

/// Runs `spherode plugin …`.
pub fn run(cmd: &PluginCommand) -> anyhow::Result<()> {
    match cmd {
        PluginCommand::New(args) => new(args),
    }
}

/// The `plugins/abi` folder of the source tree this binary was built from.
fn built_in_abi() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../plugins/abi")
}

fn new(args: &NewArgs) -> anyhow::Result<()> {
    let name = &args.name;
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        bail!("plugin name '{name}' must be letters, digits and '_' (it prefixes stage names)");
    }
    if name.starts_with(|c: char| c.is_ascii_digit()) {
        bail!("plugin name '{name}' must not start with a digit (it is a Rust crate name)");
    }
    let Some(lib) = templates::lib_rs(&args.kind, name) else {
        bail!(
            "no template for kind '{}'; choose one of: {}",
            args.kind,
            templates::KINDS.join(", ")
        );
    };
    let abi = args.abi.clone().unwrap_or_else(built_in_abi);
    let abi = std::fs::canonicalize(&abi).with_context(|| {
        format!(
            "spherode-plugin-abi not found at {} (give --abi PATH to its folder)",
            abi.display()
        )
    })?;
    if !abi.join("Cargo.toml").is_file() {
        bail!(
            "{} has no Cargo.toml: not the spherode-plugin-abi crate",
            abi.display()
        );
    }
    let root = args.dir.join(name);
    if root.exists() {
        bail!(
            "{} exists already; choose another name or --dir",
            root.display()
        );
    }
    std::fs::create_dir_all(root.join("src"))
        .with_context(|| format!("create {}", root.display()))?;
    let files = [
        ("Cargo.toml", templates::cargo_toml(name, &abi)),
        ("src/lib.rs", lib),
        (".gitignore", "/target\n/Cargo.lock\n".to_string()),
    ];
    for (file, text) in files {
        let path = root.join(file);
        std::fs::write(&path, text).with_context(|| format!("write {}", path.display()))?;
    }
    outln!("wrote {} ({} plugin '{name}')", root.display(), args.kind)?;
    outln!(
        "build:  cargo build --release --manifest-path {}/Cargo.toml",
        root.display()
    )?;
    outln!(
        "use:    spherode --plugin {}/target/release/{}{name}{} stages",
        root.display(),
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    )?;
    Ok(())
}
