//! Per-particle work arrays the models reuse from step to step.
//!
//! They live behind a `Mutex` in the model (`update` takes `&self`) and are resized only when
//! the particle count changes, so a step allocates nothing. Nothing in them survives a step:
//! the solver may reorder particles between steps, so lasting state lives in `Particles`.

/// Work arrays, one entry per particle.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    /// Erodible mass a solid particle loses this step (kg).
    pub spent: Vec<f32>,
    /// Mass a particle hands to its neighbours this step (kg): suspension from a solid,
    /// settling sediment from a fluid particle.
    pub out: Vec<f32>,
    /// Σ of the sharing weights over the receivers of `out`.
    pub share: Vec<f32>,
    /// Mass a particle receives from its neighbours this step (kg).
    pub gain: Vec<f32>,
    /// For a sediment grain: how long it has rested on the bed after this step (s), or a
    /// negative value when it is not resting.
    pub rest: Vec<f32>,
    /// For a grain that may deposit: the Akinci volume weight ψ it gets as a solid.
    pub psi: Vec<f32>,
    /// Shear stress on each exposed solid particle (Pa).
    pub shear: Vec<f32>,
    /// The erosion law's rate under that stress (kg/(m²·s)).
    pub rate: Vec<f32>,
}

impl Scratch {
    /// Sizes every array for `n` particles. Entries keep stale values: every pass writes
    /// each entry it owns before anyone reads it.
    pub fn prepare(&mut self, n: usize) {
        for v in [
            &mut self.spent,
            &mut self.out,
            &mut self.share,
            &mut self.gain,
            &mut self.rest,
            &mut self.psi,
            &mut self.shear,
            &mut self.rate,
        ] {
            v.resize(n, 0.0);
        }
    }
}
