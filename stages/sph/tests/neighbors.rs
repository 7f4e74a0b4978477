//! Each neighbor search equals brute force on random and clustered point sets, and the
//! sorted grid's reorder hint is a permutation.

mod common;

use glam::Vec3A;
use proptest::prelude::*;
use spherode_core::registry::NeighborSearchKind;
use spherode_core::{NeighborSearch, Neighborhoods};

fn search(name: &str) -> Box<dyn NeighborSearch> {
    common::registry()
        .create::<NeighborSearchKind>(name, &ron::Value::Unit)
        .unwrap()
}

fn check_all(points: &[Vec3A], radius: f32) {
    let mut oracle = Neighborhoods::default();
    search("brute_force").find(points, radius, &mut oracle);
    assert_eq!(oracle.len(), points.len());
    for i in 0..points.len() {
        assert!(oracle.of(i).contains(&(i as u32)), "self included");
        assert!(oracle.of(i).windows(2).all(|w| w[0] < w[1]), "sorted");
    }
    let fine: ron::Value = ron::from_str("(cell_factor: 0.5)").unwrap();
    let reg = common::registry();
    for (name, params) in [
        ("hash_grid", &ron::Value::Unit),
        ("sorted_grid", &ron::Value::Unit),
        ("sorted_grid", &fine),
    ] {
        let mut s = reg.create::<NeighborSearchKind>(name, params).unwrap();
        let mut out = Neighborhoods::default();
        // Twice, so reused buffers are exercised.
        s.find(points, radius, &mut out);
        s.find(points, radius, &mut out);
        assert_eq!(out, oracle, "{name} differs from brute force");
        if let Some(hint) = s.reorder_hint() {
            let mut seen = vec![false; points.len()];
            for &h in hint {
                assert!(!seen[h as usize]);
                seen[h as usize] = true;
            }
            assert!(seen.into_iter().all(|x| x), "the hint is a permutation");
        }
    }
}

fn point() -> impl Strategy<Value = Vec3A> {
    (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0).prop_map(|(x, y, z)| Vec3A::new(x, y, z))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn random_sets_match_brute_force(points in prop::collection::vec(point(), 0..400), radius in 0.01f32..0.6) {
        check_all(&points, radius);
    }

    #[test]
    fn clustered_sets_match_brute_force(
        centres in prop::collection::vec(point(), 1..5),
        offsets in prop::collection::vec((0usize..5, -0.05f32..0.05, -0.05f32..0.05, -0.05f32..0.05), 1..400),
        radius in 0.005f32..0.1,
    ) {
        let points: Vec<Vec3A> = offsets
            .iter()
            .map(|&(c, x, y, z)| centres[c % centres.len()] + Vec3A::new(x, y, z))
            .collect();
        check_all(&points, radius);
    }
}

#[test]
fn lattice_points_on_cell_boundaries_and_duplicates() {
    // Points exactly one radius apart (not neighbors: the test is strict), and coincident ones.
    let mut pts = Vec::new();
    for i in 0..8 {
        for j in 0..8 {
            pts.push(Vec3A::new(i as f32 * 0.1, j as f32 * 0.1, 0.0));
        }
    }
    pts.push(Vec3A::ZERO);
    pts.push(Vec3A::new(1e6, 0.0, 0.0));
    check_all(&pts, 0.1);
    check_all(&pts, 0.1000001);
}
