use crate::neighborhoods::Neighborhoods;
use glam::Vec3A;

/// Finds, for every point, all points closer than a radius.
///
/// `&mut self` lets an implementation keep its grid and sort buffers between calls, so a
/// step allocates nothing.
pub trait NeighborSearch: Send + Sync {
    /// The registered name.
    fn name(&self) -> &str;
    /// Fills `out` with each point's neighbors within `radius` (itself included, sorted).
    fn find(&mut self, positions: &[Vec3A], radius: f32, out: &mut Neighborhoods);
    /// A permutation that sorts points spatially (new index `i` = old `hint[i]`), if the last
    /// `find` computed one; the solver uses it to reorder particles in memory.
    fn reorder_hint(&self) -> Option<&[u32]> {
        None
    }
    /// The concrete search behind the trait object, so the solver can take a built-in by
    /// value (and skip wall particles' lists); `None` (the default, and every plugin) keeps
    /// the trait object.
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        None
    }
}
