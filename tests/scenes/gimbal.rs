//! The gimbal scene without a GPU: the path of Euler angles as typed, the lock frame, the ghosts
//! of the lost degree of freedom, the topology example and the manifest's fields, checked against
//! the SciPy reference (tests/data/gimbal_reference.json, scripts/gimbal_reference.py) and
//! against properties computed here another way.

use crate::support::rotation_from_rows;
use nalgebra::{Matrix3, Rotation3, Vector3};
use serde_json::Value;
use so3anim::scene::gimbal::{EulerEnd, GimbalScene, ONE_ROTATION_TRIPLES};
use so3anim::so3::euler::from_euler_xyz_degrees;
use so3anim::so3::metrics::geodesic;
use so3anim::so3::quat::from_quaternion_wxyz;

/// The path through the lecture's (45, 90, 45) at its middle frame.
fn through_the_lock(frames: usize) -> GimbalScene {
    GimbalScene::new(
        EulerEnd::typed([0.0, 0.0, 90.0]),
        EulerEnd::typed([90.0, 180.0, 0.0]),
        frames,
    )
}

/// The largest difference between two triples.
fn max_diff(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max)
}

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(items) => items.iter().flat_map(numbers).collect(),
        _ => vec![v.as_f64().expect("number")],
    }
}

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/gimbal_reference.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_angles_are_interpolated_as_typed() {
    let scene = through_the_lock(11);
    for i in 0..11 {
        let f = scene.frame(i);
        let l = i as f64 / 10.0;
        let expected = [90.0 * l, 180.0 * l, 90.0 - 90.0 * l];
        assert!(max_diff(f.gimbal.euler_deg, expected) < 1e-12, "frame {i}");
        let [a, b, g] = expected;
        assert!(geodesic(&f.gimbal.rotation, &from_euler_xyz_degrees(a, b, g)) < 1e-12);
    }
    // beta = 180 stays 180 (the canonical triple would be (-90, 0, 180)).
    assert_eq!(scene.frame(10).gimbal.euler_deg, [90.0, 180.0, 0.0]);
}

#[test]
fn the_middle_frame_is_the_lock_and_only_it() {
    let scene = through_the_lock(91);
    assert_eq!(scene.lock_frames(), vec![45]);
    let lock = scene.frame(45);
    let g = &lock.gimbal;
    assert!(g.locked);
    assert!(max_diff(g.euler_deg, [45.0, 90.0, 45.0]) < 1e-12);
    assert!(g.svd.singular_values[2] < 1e-15, "{:?}", g.svd.singular_values);
    assert!(g.outer_inner_axis_angle_deg < 1e-12);
    assert!(
        (g.ring_axes[2] - g.ring_axes[0]).norm() < 1e-15,
        "the inner axis lies on the outer one"
    );
    // The two ghosts coincide and the compensated move leaves the body where it is.
    assert!(lock.ghosts.apart_deg < 1e-9 && lock.ghosts.compensated_moves_deg < 1e-9);
    assert_eq!(lock.ghosts.compensated_euler_deg[0], g.euler_deg[0] + 30.0);
    assert!((lock.ghosts.compensated_euler_deg[2] - (g.euler_deg[2] - 30.0)).abs() < 1e-12);
    // Near it they do not: one frame (2 deg of beta) away the ghosts are apart.
    let near = scene.frame(44);
    assert!(!near.gimbal.locked);
    assert!((near.gimbal.outer_inner_axis_angle_deg - 2.0).abs() < 1e-9);
    assert!(near.ghosts.apart_deg > 0.5 && near.ghosts.compensated_moves_deg > 0.5);
    assert!(near.gimbal.svd.singular_values[2] > 0.02);
    assert!(near.gimbal.lock_closeness() > 0.8 && near.gimbal.lock_closeness() < 1.0);
    assert_eq!(scene.frame(0).gimbal.lock_closeness(), 0.0);
}

#[test]
fn the_ghosts_match_scipy_at_and_away_from_the_lock() {
    let data = reference();
    for case in data["lost_dof"].as_array().unwrap() {
        let e = numbers(&case["euler_deg"]);
        let scene = GimbalScene::new(
            EulerEnd::typed([e[0], e[1], e[2]]),
            EulerEnd::typed([e[0], e[1], e[2]]),
            1,
        );
        let ghosts = scene.frame(0).ghosts;
        let scipy = |key: &str| rotation_from_rows(&case[key]);
        assert!(geodesic(&ghosts.alpha_turned, &scipy("alpha_ghost")) < 1e-12);
        assert!(geodesic(&ghosts.gamma_turned, &scipy("gamma_ghost")) < 1e-12);
        let apart = case["ghosts_apart_deg"].as_f64().unwrap();
        assert!(
            (ghosts.apart_deg - apart).abs() < 1e-9,
            "{e:?}: {} vs {apart}",
            ghosts.apart_deg
        );
        let moved = case["angle_moved_deg"].as_f64().unwrap();
        assert!((ghosts.compensated_moves_deg - moved).abs() < 1e-9);
        assert_eq!(
            ghosts.compensated_euler_deg.to_vec(),
            numbers(&case["moved_euler_deg"])
        );
    }
}

#[test]
fn the_topology_example_turns_340_degrees_for_20_as_scipy_says() {
    let data = reference();
    let t = &data["topology"];
    let scene = through_the_lock(5);
    let end = scene.topology_at(1.0);
    assert!((end.euler_turned_deg - t["euler_path_turned_deg"].as_f64().unwrap()).abs() < 1e-9);
    assert!((end.geodesic_turned_deg - t["geodesic_angle_deg"].as_f64().unwrap()).abs() < 1e-9);
    // Both paths end at the same rotation, Rx(-170 deg) = Rx(190 deg).
    assert!(geodesic(&end.euler_rotation, &end.geodesic_rotation) < 1e-12);
    // Half way, the Euler path is at alpha = 0 (the identity) while the geodesic is at the half
    // turn about x: the two are 180 deg apart.
    let half = scene.topology_at(0.5);
    assert!(half.euler_alpha_deg.abs() < 1e-12);
    assert!((geodesic(&half.euler_rotation, &half.geodesic_rotation).to_degrees() - 180.0).abs() < 1e-9);
    // The geodesic stays about x, within 10 deg of the ends.
    assert!(geodesic(&half.geodesic_rotation, &from_euler_xyz_degrees(180.0, 0.0, 0.0)) < 1e-12);
}

#[test]
fn the_euler_path_turns_more_than_the_geodesic() {
    // The angle turned along the path, summed over small steps, agrees with E's integral.
    let cases = [
        ([170.0, 0.0, 0.0], [-170.0, 0.0, 0.0], 340.0),
        ([0.0, 0.0, 90.0], [90.0, 180.0, 0.0], f64::NAN),
        ([10.0, 20.0, 30.0], [-40.0, 85.0, 100.0], f64::NAN),
    ];
    for (from, to, exact) in cases {
        let scene = GimbalScene::new(EulerEnd::typed(from), EulerEnd::typed(to), 2);
        let n = 20_000;
        let summed: f64 = (0..n)
            .map(|k| {
                let [a, b] = [k, k + 1].map(|j| {
                    let e = scene.euler_at(j as f64 / n as f64);
                    from_euler_xyz_degrees(e[0], e[1], e[2])
                });
                geodesic(&a, &b).to_degrees()
            })
            .sum();
        let turned = scene.euler_path_turned_deg();
        assert!(
            (turned - summed).abs() < 1e-4,
            "{from:?} -> {to:?}: {turned} vs {summed}"
        );
        if exact.is_finite() {
            assert!((turned - exact).abs() < 1e-9);
        }
        assert!(turned + 1e-9 >= scene.geodesic_angle_deg());
    }
}

#[test]
fn the_plot_samples_touch_zero_at_every_lock_crossing() {
    let scene = GimbalScene::new(
        EulerEnd::typed([0.0, -100.0, 0.0]),
        EulerEnd::typed([0.0, 100.0, 0.0]),
        7,
    );
    let zeros: Vec<f64> = scene
        .dense
        .iter()
        .filter(|d| d.singular_values[2] < 1e-15)
        .map(|d| d.lambda)
        .collect();
    assert_eq!(zeros.len(), 2, "{zeros:?}");
    assert!((zeros[0] - 0.05).abs() < 1e-12 && (zeros[1] - 0.95).abs() < 1e-12);
    assert!(scene.dense.windows(2).all(|w| w[0].lambda < w[1].lambda));
    assert_eq!(scene.dense.first().unwrap().lambda, 0.0);
    assert_eq!(scene.dense.last().unwrap().lambda, 1.0);
}

#[test]
fn a_non_euler_end_becomes_its_canonical_triple() {
    let q = from_quaternion_wxyz([0.5_f64.sqrt(), 0.0, 0.5_f64.sqrt(), 0.0]).unwrap();
    let end = EulerEnd::converted(&q, "quat:0.7071,0,0.7071,0");
    // 90 deg about y: the lock itself, where the canonical triple has gamma = 0.
    assert!(
        (end.euler_deg[1] - 90.0).abs() < 1e-9 && end.euler_deg[2] == 0.0,
        "{:?}",
        end.euler_deg
    );
    assert!(geodesic(&end.rotation(), &q) < 1e-12);
    let general = Rotation3::from_axis_angle(&Vector3::y_axis(), 0.3)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), 1.1);
    let end = EulerEnd::converted(&general, "matrix:...");
    assert!((end.euler_deg[0]).abs() < 1e-12 && (end.euler_deg[1] - 0.3f64.to_degrees()).abs() < 1e-12);
    let scene = GimbalScene::new(EulerEnd::typed([0.0, 0.0, 0.0]), end, 3);
    let json = serde_json::to_value(scene.manifest((640, 360))).unwrap();
    assert_eq!(json["to"]["converted_from"], "matrix:...");
    assert!(json["from"].get("converted_from").is_none());
}

#[test]
fn the_manifest_has_every_field_the_frames_draw() {
    let scene = through_the_lock(91);
    let json = serde_json::to_value(scene.manifest((1280, 720))).unwrap();
    assert_eq!(json["mode"], "gimbal");
    assert_eq!(json["lock_frames"], serde_json::json!([45]));
    let frames = json["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 91);
    for (i, f) in frames.iter().enumerate() {
        assert_eq!(f["index"].as_u64().unwrap() as usize, i);
        let e = numbers(&f["euler_deg"]);
        let r = rotation_from_rows(&f["rotation"]);
        assert!(geodesic(&r, &from_euler_xyz_degrees(e[0], e[1], e[2])) < 1e-12);
        let sigma = numbers(&f["euler_rate_singular_values"]);
        assert!(sigma[0] >= sigma[1] && sigma[1] >= sigma[2] && sigma[2] >= 0.0);
        // The axes are E's columns, unit vectors, and E's numerical SVD has the listed values.
        let axes: Vec<Vector3<f64>> = ["outer", "middle", "inner"]
            .iter()
            .map(|k| Vector3::from_column_slice(&numbers(&f["ring_axes"][*k])))
            .collect();
        assert_eq!(axes[0], Vector3::x());
        let e_map = Matrix3::from_row_slice(&numbers(&f["euler_rate_map"]));
        let mut numeric: Vec<f64> = e_map.singular_values().iter().copied().collect();
        numeric.sort_by(|a, b| b.total_cmp(a));
        for k in 0..3 {
            assert!((axes[k].norm() - 1.0).abs() < 1e-14);
            assert!((e_map.column(k) - axes[k]).norm() == 0.0);
            assert!((numeric[k] - sigma[k]).abs() < 1e-13, "frame {i}");
        }
        assert_eq!(f["gimbal_locked"].as_bool().unwrap(), i == 45);
    }
    let triples = &json["one_rotation_triples"];
    assert_eq!(numbers(&triples["triples_deg"]), ONE_ROTATION_TRIPLES.concat());
    assert!(triples["largest_pairwise_angle_deg"].as_f64().unwrap() < 1e-7);
    assert!((json["topology"]["euler_path_turned_deg"].as_f64().unwrap() - 340.0).abs() < 1e-9);
    assert!((json["topology"]["geodesic_angle_deg"].as_f64().unwrap() - 20.0).abs() < 1e-9);
}

mod drawing {
    use super::through_the_lock;
    use crate::support::assert_labels_inside;
    use so3anim::draw::gimbal::GimbalDrawing;
    use so3anim::draw::gimbal::model::LOCK;
    use so3anim::draw::text::label_box;
    use so3anim::draw::{DrawList, Rect, Shape};
    use so3anim::scene::gimbal::{EulerEnd, GimbalScene};
    use so3anim::so3::euler::from_euler_xyz_degrees;

    const LOCK_CAPTION: &str = "gimbal lock: α and γ turn about the same axis";

    fn texts(list: &DrawList) -> Vec<&str> {
        list.overlay.labels.iter().map(|l| l.text.as_str()).collect()
    }

    fn halos(list: &DrawList) -> usize {
        let main = &list.scenes[0];
        main.meshes
            .iter()
            .filter(|m| m.shape == Shape::Cylinder && m.color[..3] == LOCK[..3])
            .count()
    }

    #[test]
    fn the_lock_caption_and_highlight_show_at_the_lock_only() {
        let drawing = GimbalDrawing::new(through_the_lock(91), 1280, 720);
        let lock = drawing.frame(45).unwrap();
        assert!(texts(&lock).contains(&LOCK_CAPTION), "{:?}", texts(&lock));
        assert_eq!(halos(&lock), 2, "the outer and inner axes glow");
        // Two degrees away: "near", with the angle, and a fainter glow.
        let near = drawing.frame(44).unwrap();
        assert!(!texts(&near).contains(&LOCK_CAPTION));
        assert!(
            texts(&near).contains(&"near gimbal lock: outer and inner axes 2.0° apart"),
            "{:?}",
            texts(&near)
        );
        let alpha = |list: &DrawList| {
            list.scenes[0]
                .meshes
                .iter()
                .find(|m| m.color[..3] == LOCK[..3])
                .unwrap()
                .color[3]
        };
        assert!(alpha(&near) < alpha(&lock));
        // Far away: no glow, the plain angle.
        let far = drawing.frame(10).unwrap();
        assert_eq!(halos(&far), 0);
        assert!(
            texts(&far)
                .iter()
                .any(|t| t.starts_with("outer and inner axes 70.0° apart"))
        );
        assert!(
            texts(&far).iter().any(|t| t.starts_with("λ = 0.111")),
            "{:?}",
            texts(&far)
        );
    }

    #[test]
    fn the_three_triples_show_one_body_in_three_different_gimbals() {
        let list = GimbalDrawing::new(through_the_lock(3), 1280, 720)
            .frame(0)
            .unwrap();
        // Scene 0 is the main gimbal, 1..=3 the triples.
        let views = &list.scenes[1..4];
        let body = |k: usize| -> Vec<_> {
            views[k]
                .meshes
                .iter()
                .filter(|m| m.shape == Shape::Cube)
                .map(|m| m.transform)
                .collect()
        };
        for k in 1..3 {
            let (a, b) = (body(0), body(k));
            assert_eq!(a.len(), b.len());
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).norm() < 1e-5, "the body of triple {k} differs");
            }
        }
        // The outer rings differ: (45, 90, 45) and (90, 90, 0) have different alphas.
        let outer_ring = |k: usize| views[k].tubes[0].points.clone();
        assert!(
            outer_ring(0)
                .iter()
                .zip(&outer_ring(1))
                .any(|(p, q)| (p - q).norm() > 0.1)
        );
        for label in ["(45°, 90°, 45°)", "(90°, 90°, 0°)", "(0°, 90°, 90°)"] {
            assert!(texts(&list).contains(&label));
        }
    }

    #[test]
    fn the_dial_counts_340_degrees_for_the_euler_path_and_20_for_the_geodesic() {
        let drawing = GimbalDrawing::new(through_the_lock(5), 1280, 720);
        let end = drawing.frame(4).unwrap();
        assert!(
            texts(&end).contains(&"Euler α 170° → −170°: turned 340°"),
            "{:?}",
            texts(&end)
        );
        assert!(texts(&end).contains(&"geodesic Rx(170°) → Rx(190°): turned 20°"));
    }

    #[test]
    fn a_converted_end_is_said_on_the_panel() {
        let to = EulerEnd::converted(&from_euler_xyz_degrees(0.0, 30.0, 0.0), "axis-angle:0,1,0,30");
        let scene = GimbalScene::new(EulerEnd::typed([0.0, 0.0, 0.0]), to, 2);
        let list = GimbalDrawing::new(scene, 1280, 720).frame(1).unwrap();
        assert!(
            texts(&list).contains(&"R₂ = axis-angle:0,1,0,30: canonical triple (0.0°, 30.0°, 0.0°)"),
            "{:?}",
            texts(&list)
        );
    }

    fn overlap(a: [f32; 4], b: [f32; 4]) -> f32 {
        let w = a[2].min(b[2]) - a[0].max(b[0]);
        let h = a[3].min(b[3]) - a[1].max(b[1]);
        if w > 0.0 && h > 0.0 { w * h } else { 0.0 }
    }

    fn inside(r: &Rect, w: u32, h: u32) -> bool {
        r.x >= 0.0 && r.y >= 0.0 && r.x + r.w <= w as f32 + 0.01 && r.y + r.h <= h as f32 + 0.01
    }

    #[test]
    fn a_size_too_small_names_one_that_fits() {
        for (w, h) in [(320, 180), (400, 400), (1600, 200)] {
            let err = GimbalDrawing::new(through_the_lock(3), w, h)
                .frame(1)
                .unwrap_err()
                .to_string();
            let (_, tail) = err
                .split_once("give at least ")
                .unwrap_or_else(|| panic!("{err}"));
            let size = tail.split_whitespace().next().unwrap();
            let (sw, sh) = size.split_once('x').unwrap();
            let (sw, sh): (u32, u32) = (sw.parse().unwrap(), sh.parse().unwrap());
            assert!(sw >= w && sh >= h, "{err}");
            let list = GimbalDrawing::new(through_the_lock(3), sw, sh).frame(1).unwrap();
            assert_labels_inside(&list);
        }
    }

    #[test]
    fn every_slide_shape_lays_out_without_overlap() {
        for (w, h) in crate::support::SLIDE_SIZES {
            let drawing = GimbalDrawing::new(through_the_lock(91), w, h);
            let layout = drawing.layout();
            assert_eq!(layout.landscape, w as f32 / h as f32 >= 1.5, "{w}x{h}");
            let panels = layout.panels();
            for (i, p) in panels.iter().enumerate() {
                assert!(
                    inside(p, w, h) && p.w > 40.0 && p.h > 40.0,
                    "{w}x{h}: panel {i} {p:?}"
                );
                for q in &panels[i + 1..] {
                    let (a, b) = ([p.x, p.y, p.x + p.w, p.y + p.h], [q.x, q.y, q.x + q.w, q.y + q.h]);
                    assert_eq!(overlap(a, b), 0.0, "{w}x{h}: panels {p:?} and {q:?} overlap");
                }
                assert!(
                    p.y >= layout.header.height - 0.01,
                    "{w}x{h}: panel {i} under the header"
                );
            }
            for index in [0, 44, 45, 90] {
                let list = drawing.frame(index).unwrap();
                assert_labels_inside(&list);
                for s in &list.scenes {
                    assert!(inside(&s.viewport, w, h), "{w}x{h}: viewport {:?}", s.viewport);
                }
                let boxes: Vec<_> = list.overlay.labels.iter().map(|l| (l, label_box(l))).collect();
                for (i, (la, a)) in boxes.iter().enumerate() {
                    assert!(la.size_px >= so3anim::draw::text::MIN_TEXT_PX - 1e-3, "{la:?}");
                    for (lb, b) in &boxes[i + 1..] {
                        // Boxes are whole line boxes (ascent to descent): the tick labels at a
                        // plot's origin touch corners by about a pixel (under 1 % of a box),
                        // which no glyph reaches.
                        let smaller = ((a[2] - a[0]) * (a[3] - a[1])).min((b[2] - b[0]) * (b[3] - b[1]));
                        assert!(
                            overlap(*a, *b) < 0.02 * smaller,
                            "{w}x{h} frame {index}: {:?} {a:?} and {:?} {b:?} overlap",
                            la.text,
                            lb.text
                        );
                    }
                }
                // No caption is cut at the 1280 x 720 design size and up.
                if w >= 1280 && h >= 720 {
                    assert!(
                        list.overlay.labels.iter().all(|l| !l.text.contains('…')),
                        "{w}x{h}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_gallery_example_passes_through_the_lock_at_any_frame_count() {
    for n in (1..=40).chain([89, 90, 91, 120, 1001]) {
        let out = so3anim::cli::OutputOptions {
            dir: "unused".into(),
            frames: n,
            width: 640,
            height: 360,
            data_only: true,
            quiet: true,
            adapter: None,
            msaa: None,
            ..Default::default()
        };
        let example = so3anim::app::gimbal::gallery_example(&out);
        let scene = example.scene();
        let locks = scene.lock_frames();
        assert_eq!(locks.len(), 1, "{n} frames: {locks:?}");
        let lock = scene.frame(locks[0]);
        let e = lock.gimbal.euler_deg;
        assert!(max_diff(e, [45.0, 90.0, 45.0]) < 1e-9, "{n}: {e:?}");
        assert_eq!(scene.frame_count, n);
    }
}
