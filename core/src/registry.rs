//! The registry: (stage kind, name) → factory.
//!
//! Pipelines name their stages as strings; the registry turns a name and its RON `params`
//! into a boxed implementation. Built-ins register through one `register_builtin` function
//! per stage crate; plugins append theirs under namespaced names.

use crate::error::{Error, Result};
use crate::stages::*;
use serde::de::DeserializeOwned;
use std::any::Any;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

/// A kind of stage: names the trait its implementations are boxed as.
pub trait StageKind: 'static {
    /// The boxed trait, e.g. `dyn Sampler`.
    type Object: ?Sized + 'static;
    /// The kind's name in pipelines and messages, e.g. `"sampler"`.
    const KIND: &'static str;
}

macro_rules! stage_kind {
    ($(#[$doc:meta])* $ty:ident, $obj:ty, $name:literal) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy)]
        pub struct $ty;
        impl StageKind for $ty {
            type Object = $obj;
            const KIND: &'static str = $name;
        }
    };
}

stage_kind!(/// Mesh samplers.
    SamplerKind, dyn Sampler, "sampler");
stage_kind!(/// Neighbor searches.
    NeighborSearchKind, dyn NeighborSearch, "neighbor_search");
stage_kind!(/// SPH kernels.
    KernelKind, dyn Kernel, "kernel");
stage_kind!(/// Equations of state.
    EosKind, dyn EquationOfState, "eos");
stage_kind!(/// Time integrators.
    IntegratorKind, dyn Integrator, "integrator");
stage_kind!(/// Renderers.
    RendererKind, dyn Renderer, "renderer");
stage_kind!(/// Erosion models.
    ErosionKind, dyn ErosionModel, "erosion");
stage_kind!(/// Erosion laws: how fast a bed under shear stress wears.
    ErosionLawKind, dyn ErosionLaw, "erosion_law");
stage_kind!(/// Frame exporters.
    ExporterKind, dyn Exporter, "exporter");

/// Builds a stage from its RON params.
pub type Factory<K> =
    Arc<dyn Fn(&ron::Value) -> Result<Box<<K as StageKind>::Object>> + Send + Sync>;

/// Where a registered stage came from, shown by `spherode stages`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    /// Compiled into spherode.
    Builtin,
    /// Loaded from a plugin library.
    Plugin(PathBuf),
}

struct Entry {
    origin: Origin,
    summary: String,
    factory: Box<dyn Any + Send + Sync>,
}

/// One line of `spherode stages`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StageInfo {
    /// Stage kind.
    pub kind: &'static str,
    /// Registered name.
    pub name: String,
    /// One-line description.
    pub summary: String,
    /// Where it came from.
    pub origin: Origin,
}

/// Maps (kind, name) to factories.
#[derive(Default)]
pub struct Registry {
    kinds: BTreeMap<&'static str, BTreeMap<String, Entry>>,
}

impl std::fmt::Debug for Registry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_map()
            .entries(
                self.kinds
                    .iter()
                    .map(|(k, v)| (k, v.keys().collect::<Vec<_>>())),
            )
            .finish()
    }
}

impl Registry {
    /// An empty registry.
    pub fn new() -> Self {
        Self::default()
    }

    /// Registers `name` under kind `K`. A name registered twice is an error, so two plugins
    /// cannot silently shadow each other.
    pub fn register<K: StageKind>(
        &mut self,
        name: &str,
        summary: &str,
        origin: Origin,
        factory: Factory<K>,
    ) -> Result<()> {
        let table = self.kinds.entry(K::KIND).or_default();
        if let Some(existing) = table.get(name) {
            let from = match &existing.origin {
                Origin::Builtin => "built in".to_string(),
                Origin::Plugin(p) => format!("from {}", p.display()),
            };
            return Err(Error::Invalid(format!(
                "{} '{name}' is already registered ({from})",
                K::KIND
            )));
        }
        table.insert(
            name.to_string(),
            Entry {
                origin,
                summary: summary.to_string(),
                factory: Box::new(factory),
            },
        );
        Ok(())
    }

    /// Registers a built-in stage whose factory is a plain function.
    pub fn builtin<K: StageKind>(
        &mut self,
        name: &str,
        summary: &str,
        factory: impl Fn(&ron::Value) -> Result<Box<K::Object>> + Send + Sync + 'static,
    ) {
        self.register::<K>(name, summary, Origin::Builtin, Arc::new(factory))
            .expect("built-in stage names are unique");
    }

    /// Builds stage `name` of kind `K` from `params`.
    pub fn create<K: StageKind>(&self, name: &str, params: &ron::Value) -> Result<Box<K::Object>> {
        let entry = self.entry::<K>(name)?;
        let factory = entry
            .factory
            .downcast_ref::<Factory<K>>()
            .expect("factory stored under its own kind");
        factory(params)
    }

    /// Fails with the list of known names if `name` is not registered under `K`.
    pub fn check<K: StageKind>(&self, name: &str) -> Result<()> {
        self.entry::<K>(name).map(|_| ())
    }

    /// True when `name` is registered under `K`.
    pub fn contains<K: StageKind>(&self, name: &str) -> bool {
        self.kinds
            .get(K::KIND)
            .is_some_and(|t| t.contains_key(name))
    }

    /// Where `name` of kind `K` came from.
    pub fn origin<K: StageKind>(&self, name: &str) -> Option<&Origin> {
        self.kinds.get(K::KIND)?.get(name).map(|e| &e.origin)
    }

    /// Names registered under `K`, sorted.
    pub fn names<K: StageKind>(&self) -> Vec<String> {
        self.names_of(K::KIND)
    }

    /// Names registered under the kind called `kind`, sorted.
    pub fn names_of(&self, kind: &str) -> Vec<String> {
        self.kinds
            .get(kind)
            .map(|t| t.keys().cloned().collect())
            .unwrap_or_default()
    }

    /// Every registered stage, by kind then name.
    pub fn list(&self) -> Vec<StageInfo> {
        let mut out = Vec::new();
        for (kind, table) in &self.kinds {
            for (name, e) in table {
                out.push(StageInfo {
                    kind,
                    name: name.clone(),
                    summary: e.summary.clone(),
                    origin: e.origin.clone(),
                });
            }
        }
        out
    }

    fn entry<K: StageKind>(&self, name: &str) -> Result<&Entry> {
        self.kinds
            .get(K::KIND)
            .and_then(|t| t.get(name))
            .ok_or_else(|| Error::UnknownStage {
                kind: K::KIND.to_string(),
                name: name.to_string(),
                known: self.names::<K>().join(", "),
            })
    }
}

/// Deserializes a stage's `params` into its own settings struct; `()` or an empty map gives
/// the defaults. Errors name the stage.
pub fn parse_params<T: DeserializeOwned + Default>(
    kind: &str,
    name: &str,
    params: &ron::Value,
) -> Result<T> {
    match params {
        ron::Value::Unit => return Ok(T::default()),
        ron::Value::Map(m) if m.is_empty() => return Ok(T::default()),
        _ => {}
    }
    params
        .clone()
        .into_rust::<T>()
        .map_err(|e| Error::StageParams {
            kind: kind.to_string(),
            name: name.to_string(),
            message: crate::error::cap_tokens(&e.to_string()).into_owned(),
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Neighborhoods;
    use glam::Vec3A;

    struct Dummy;
    impl NeighborSearch for Dummy {
        fn name(&self) -> &str {
            "dummy"
        }
        fn find(&mut self, _: &[Vec3A], _: f32, out: &mut Neighborhoods) {
            out.reset(0);
        }
    }

    #[test]
    fn unknown_name_lists_known_ones() {
        let mut r = Registry::new();
        r.builtin::<NeighborSearchKind>("sorted_grid", "", |_| Ok(Box::new(Dummy)));
        r.builtin::<NeighborSearchKind>("hash_grid", "", |_| Ok(Box::new(Dummy)));
        let err = r
            .create::<NeighborSearchKind>("sortedgrid", &ron::Value::Unit)
            .err()
            .unwrap();
        assert_eq!(
            err.to_string(),
            "unknown neighbor_search 'sortedgrid'; known: hash_grid, sorted_grid"
        );
        assert!(r
            .create::<NeighborSearchKind>("hash_grid", &ron::Value::Unit)
            .is_ok());
    }

    #[test]
    fn duplicate_names_are_refused() {
        let mut r = Registry::new();
        r.builtin::<NeighborSearchKind>("a", "", |_| Ok(Box::new(Dummy)));
        let again = r.register::<NeighborSearchKind>(
            "a",
            "",
            Origin::Plugin("x.so".into()),
            Arc::new(|_| Ok(Box::new(Dummy))),
        );
        assert!(again
            .unwrap_err()
            .to_string()
            .contains("already registered"));
    }

    #[derive(serde::Deserialize, Default, Debug, PartialEq)]
    #[serde(default, deny_unknown_fields)]
    struct P {
        cell_factor: f32,
    }

    #[test]
    fn params_parse_with_defaults_and_refuse_unknown_keys() {
        let v: ron::Value = ron::from_str("(cell_factor: 2.0)").unwrap();
        assert_eq!(
            parse_params::<P>("k", "n", &v).unwrap(),
            P { cell_factor: 2.0 }
        );
        let v: ron::Value = ron::from_str("()").unwrap();
        assert_eq!(parse_params::<P>("k", "n", &v).unwrap(), P::default());
        let v: ron::Value = ron::from_str("(cel_factor: 2.0)").unwrap();
        assert!(parse_params::<P>("k", "n", &v).is_err());
    }
}
