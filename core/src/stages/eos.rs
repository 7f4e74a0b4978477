use crate::error::Result;

/// Maps density to pressure.
pub trait EquationOfState: Send + Sync {
    /// The registered name.
    fn name(&self) -> &str;
    /// Pressure (Pa) at `density` for a fluid of `rest_density`.
    fn pressure(&self, density: f32, rest_density: f32) -> f32;
    /// Speed of sound (m/s) this stiffness implies, for the CFL time-step limit.
    fn speed_of_sound(&self, rest_density: f32) -> f32;
    /// Gets ready for a fluid of `rest_density`, once at set-up, before any other call: a
    /// plugin law samples itself into a table here (one call across the boundary) and is
    /// checked, so no step calls into the plugin. Built-ins need nothing.
    fn prepare(&mut self, _rest_density: f32) -> Result<()> {
        Ok(())
    }
}
