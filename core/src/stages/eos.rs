/// Maps density to pressure.
pub trait EquationOfState: Send + Sync {
    /// The registered name.
    fn name(&self) -> &str;
    /// Pressure (Pa) at `density` for a fluid of `rest_density`.
    fn pressure(&self, density: f32, rest_density: f32) -> f32;
    /// Speed of sound (m/s) this stiffness implies, for the CFL time-step limit.
    fn speed_of_sound(&self, rest_density: f32) -> f32;
}
