//! The solver's split search (static particles sorted once into a table of their own) gives
//! brute force's lists through everything a run does to a static particle: reordering by the
//! hint, a static particle that moves, one that is eroded (turns dynamic), one deposited.

use glam::Vec3A;
use proptest::prelude::*;
use spherode_core::{NeighborSearch, Neighborhoods};
use spherode_sph::neighbors::{BruteForce, SortedGrid};

fn point() -> impl Strategy<Value = Vec3A> {
    (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0).prop_map(|(x, y, z)| Vec3A::new(x, y, z))
}

/// Searches with the split search and checks its lists against brute force: ascending, and
/// in cell order (the same sets).
fn check(grid: &mut SortedGrid, pos: &[Vec3A], fixed: &[bool], radius: f32) {
    let mut want = Neighborhoods::default();
    BruteForce::default().find(pos, radius, &mut want);
    let mut got = Neighborhoods::default();
    grid.find_split(pos, radius, &|i| fixed[i], &|_| true, &mut got);
    assert_eq!(got, want, "split search differs from brute force");
    grid.set_cell_order(true);
    grid.find_split(pos, radius, &|i| fixed[i], &|_| true, &mut got);
    grid.set_cell_order(false);
    assert_eq!(got.offsets, want.offsets, "cell order: other list lengths");
    for i in 0..pos.len() {
        let list = got.of(i);
        let mut set = list.to_vec();
        set.sort_unstable();
        assert_eq!(set, want.of(i), "cell order: list {i} is another set");
    }
}

/// Reorders points and flags by the grid's hint, as the solver does, and tells the grid.
fn reorder(grid: &mut SortedGrid, pos: &mut Vec<Vec3A>, fixed: &mut Vec<bool>) {
    let hint = grid.reorder_hint().expect("a hint").to_vec();
    let mut seen = vec![false; pos.len()];
    for &h in &hint {
        assert!(!seen[h as usize], "the hint repeats {h}");
        seen[h as usize] = true;
    }
    assert!(seen.iter().all(|&s| s), "the hint is a permutation");
    *pos = hint.iter().map(|&h| pos[h as usize]).collect();
    *fixed = hint.iter().map(|&h| fixed[h as usize]).collect();
    grid.hint_applied();
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn the_split_search_matches_brute_force_as_statics_change(
        points in prop::collection::vec((point(), any::<bool>()), 1..300),
        radius in 0.02f32..0.5,
        changes in prop::collection::vec((any::<prop::sample::Index>(), 0u8..3, point()), 0..40),
    ) {
        let (mut pos, mut fixed): (Vec<Vec3A>, Vec<bool>) = points.into_iter().unzip();
        let mut grid = SortedGrid::default();
        check(&mut grid, &pos, &fixed, radius);
        reorder(&mut grid, &mut pos, &mut fixed);
        check(&mut grid, &pos, &fixed, radius);
        // Every dynamic point moves a little each step; some statics change as a run would.
        for (step, (at, what, to)) in changes.iter().enumerate() {
            for (p, _) in pos.iter_mut().zip(&fixed).filter(|(_, &f)| !f) {
                *p += Vec3A::splat(0.001);
            }
            let i = at.index(pos.len());
            match what {
                0 => fixed[i] = !fixed[i],
                1 => pos[i] = *to,
                _ => {}
            }
            check(&mut grid, &pos, &fixed, radius);
            if step % 5 == 4 {
                reorder(&mut grid, &mut pos, &mut fixed);
                check(&mut grid, &pos, &fixed, radius);
            }
        }
    }
}

#[test]
fn walls_stay_in_their_table_across_reorders() {
    // A floor of static points under a moving layer: after the first reorder puts the statics
    // last, reorders leave them where they are (the hint maps them to themselves).
    let mut pos = Vec::new();
    let mut fixed = Vec::new();
    for i in 0..20 {
        for j in 0..20 {
            pos.push(Vec3A::new(i as f32 * 0.05, 0.2, j as f32 * 0.05));
            fixed.push(false);
            pos.push(Vec3A::new(i as f32 * 0.05, 0.0, j as f32 * 0.05));
            fixed.push(true);
        }
    }
    let mut grid = SortedGrid::default();
    check(&mut grid, &pos, &fixed, 0.11);
    reorder(&mut grid, &mut pos, &mut fixed);
    assert!(fixed[..400].iter().all(|&f| !f) && fixed[400..].iter().all(|&f| f));
    let statics = pos[400..].to_vec();
    for _ in 0..3 {
        check(&mut grid, &pos, &fixed, 0.11);
        let hint = grid.reorder_hint().unwrap().to_vec();
        assert!(
            hint[400..]
                .iter()
                .enumerate()
                .all(|(k, &h)| h as usize == 400 + k),
            "the statics stay put"
        );
        reorder(&mut grid, &mut pos, &mut fixed);
        assert_eq!(pos[400..], statics[..]);
    }
    assert_eq!(grid.static_sorts(), 1, "the walls were sorted once");
}
