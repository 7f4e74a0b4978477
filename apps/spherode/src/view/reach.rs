//! How far a live `:set key=value` reaches: the picture only, the run's schedule, the solver
//! (rebuilt from the current world), or the world itself (the run restarts).
//!
//! The world must be rebuilt when the particles it holds would be different: the scene and
//! seed, and every setting that decides a particle's mass or the walls (rest density, the
//! support ratio and density kernel that fix the particle volume, the boundary's kind, layers
//! and open top). Everything else the solver reads each step, so a new solver continues the
//! current world.

/// What a changed key needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Reach {
    /// `render.*`: the view redraws with it.
    View,
    /// `run.*`, `export.*`, `sample.*`, `name`: kept for the run, nothing rebuilt.
    Schedule,
    /// Solver settings: a new solver from the current world.
    Solver,
    /// Anything that changes the particles: the run restarts.
    World,
}

/// Solver settings that leave the world as it is (key prefixes under `sph.`).
const SOLVER_KEYS: &[&str] = &[
    "backend",
    "neighbor_search",
    "kernels.pressure",
    "kernels.viscosity",
    "kernels.surface_tension",
    "eos",
    "pressure_form",
    "viscosity",
    "artificial_viscosity",
    "surface_tension",
    "gravity",
    "xsph",
    "boundary.friction",
    "boundary.restitution",
    "integrator",
    "pressure_solver",
    "time_step",
    "max_speed",
    "reorder_every",
    "neighbor_skin",
];

/// The reach of `key` (a `--set` key path); `plugins` cannot change in a running viewer.
pub fn of(key: &str) -> anyhow::Result<Reach> {
    let key = key.trim();
    let under = |prefix: &str, k: &str| k == prefix || k.starts_with(&format!("{prefix}."));
    if under("plugins", key) {
        anyhow::bail!("plugins cannot be loaded into a running viewer; restart it with them");
    }
    if under("render", key) {
        return Ok(Reach::View);
    }
    if ["run", "export", "sample", "name"]
        .iter()
        .any(|p| under(p, key))
    {
        return Ok(Reach::Schedule);
    }
    if under("erosion", key) {
        return Ok(Reach::Solver);
    }
    if let Some(rest) = key.strip_prefix("sph.") {
        let rest = rest.replace('[', ".").replace(']', "");
        if SOLVER_KEYS.iter().any(|p| under(p, &rest)) {
            return Ok(Reach::Solver);
        }
    }
    Ok(Reach::World)
}

/// The widest reach of a set of `key=value` overrides.
pub fn of_sets(sets: &[String]) -> anyhow::Result<Reach> {
    let mut widest = Reach::View;
    for s in sets {
        let key = s.split_once('=').map_or(s.as_str(), |(k, _)| k);
        widest = widest.max(of(key)?);
    }
    Ok(widest)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_reach_what_they_change() {
        assert_eq!(of("render.color_by").unwrap(), Reach::View);
        assert_eq!(of("run.duration").unwrap(), Reach::Schedule);
        assert_eq!(of("sph.viscosity").unwrap(), Reach::Solver);
        assert_eq!(of("sph.time_step.cfl").unwrap(), Reach::Solver);
        assert_eq!(of("erosion.model").unwrap(), Reach::Solver);
        assert_eq!(of("sph.kernels.density").unwrap(), Reach::World);
        assert_eq!(of("sph.viscosity_x").unwrap(), Reach::World);
        assert_eq!(of("scene.spacing").unwrap(), Reach::World);
        assert_eq!(of("sph.boundary.layers").unwrap(), Reach::World);
        assert!(of("plugins").is_err());
        let sets = ["sph.viscosity=0.1".to_string(), "seed=3".to_string()];
        assert_eq!(of_sets(&sets).unwrap(), Reach::World);
    }
}
