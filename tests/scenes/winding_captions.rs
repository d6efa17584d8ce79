//! The winding trails show the turns (issue 17): after one turn the trails no longer close into
//! one circle; each turn is its own tube, pushed outwards and shaded, with the turn named.

use so3anim::draw::interp::{WINDING_TURN_OFFSET, draw_frame};
use so3anim::scene::interp::InterpScene;
use so3anim::so3::euler::from_euler_xyz_degrees;
use so3anim::so3::interp::Method;

#[test]
fn each_turn_of_a_winding_trail_is_drawn_apart_and_named() {
    // The command: `winding --from euler:0,0,0 --to euler:0,0,120 --turns 3`, frame 14
    // of 24 default frames... with 90 frames: 120 + 3 * 360 = 1200 degrees in all.
    let methods = [Method::Slerp, Method::Winding { turns: 3 }];
    let scene = InterpScene::new(
        nalgebra::Rotation3::identity(),
        from_euler_xyz_degrees(0.0, 0.0, 120.0),
        &methods,
        90,
    );
    assert_eq!(scene.turn_count(1), 4);
    // Frame 60: l = 60/89, 809 degrees turned: in its third turn.
    let lambda = 60.0 / 89.0;
    let pieces = scene.trail_by_turn(1, 0, lambda);
    let turns: Vec<usize> = pieces.iter().map(|(t, _)| *t).collect();
    assert_eq!(turns, vec![0, 1, 2]);
    // The pieces join: each turn starts where the previous ended (back at R1's x tip).
    for w in pieces.windows(2) {
        assert!((w[0].1.last().unwrap() - w[1].1[0]).norm() < 1e-9);
    }
    let list = draw_frame(&scene, 60, 1280, 720).unwrap();
    assert!(list.overlay.labels.iter().any(|l| l.text == "turn 3 of 4"));
    // The winding panel's x-tip tubes lie at radius 1, 1 + d and 1 + 2 d, one per turn.
    let view = &list.scenes[1];
    let mut radii: Vec<f32> = view
        .tubes
        .iter()
        .filter(|t| t.radius == 0.014)
        .map(|t| t.points[t.points.len() / 2].coords.norm())
        .collect();
    radii.sort_by(f32::total_cmp);
    radii.dedup_by(|a, b| (*a - *b).abs() < 1e-3);
    let expected: Vec<f32> = (0..3).map(|j| 1.0 + WINDING_TURN_OFFSET * j as f32).collect();
    assert_eq!(radii.len(), 3, "{radii:?}");
    for (r, e) in radii.iter().zip(&expected) {
        assert!((r - e).abs() < 1e-4, "{radii:?} vs {expected:?}");
    }
}
