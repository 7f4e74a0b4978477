//! Of two overlapping clouds the nearer one wins, whichever is drawn first.

use spherode_core::{Lighting, SplatCloud};
use spherode_render::scenes::{front_camera, square_sheet};
use spherode_tests::render::{dump, registry, renderer, ALL};

fn concat(a: &SplatCloud, b: &SplatCloud) -> SplatCloud {
    let mut s = a.clone();
    s.positions.extend(&b.positions);
    s.normals.extend(&b.normals);
    s.colors.extend(&b.colors);
    s.radii.extend(&b.radii);
    s
}

#[test]
fn nearer_cloud_wins_in_every_renderer() {
    let reg = registry();
    let far = square_sheet(40, 1.0, 0.0, |_, _| [0.9, 0.05, 0.05]);
    // The near sheet is smaller, so the far one shows around it.
    let near = square_sheet(24, 0.5, 0.4, |_, _| [0.05, 0.9, 0.05]);
    let cam = front_camera(4.0, 1.0, 40.0, 96, 96);
    let l = Lighting::default();
    for name in ALL {
        let Some(mut rend) = renderer(&reg, name) else {
            continue;
        };
        for (order, cloud) in [
            ("near_first", concat(&near, &far)),
            ("far_first", concat(&far, &near)),
        ] {
            let img = rend.render(&cloud, &cam, &l).unwrap();
            dump(&format!("depth_{name}_{order}"), &img);
            let centre = img.pixel(48, 48);
            assert!(
                centre[1] > 2 * centre[0],
                "{name} {order}: centre {centre:?} should be the near green sheet"
            );
            let edge = img.pixel(48, 24); // inside the far sheet, outside the near one
            assert!(
                edge[0] > 2 * edge[1],
                "{name} {order}: {edge:?} should be the far red sheet"
            );
        }
    }
}
