//! The averaging animation without a GPU: the manifest's means are the mathematics library's
//! and satisfy their optimality conditions, the samples are reproducible from the seed, the
//! timeline walks through every iterate, and the DrawList shows what it should.

use crate::support::mean_params as params;
use crate::support::{assert_labels_inside, rotation_from_rows};
use so3anim::draw::text::label_box;

use nalgebra::{Matrix3, Rotation3, Vector3};
use so3anim::draw::Shape;
use so3anim::draw::mean::{OUTLIER_COLOR, SAMPLE_ALPHA, TRUTH_LABEL, draw_frame, method_label};
use so3anim::scene::mean::{
    DEFAULT_METHODS, MeanScene, NoiseSweep, Stage, Timeline, iterate_at, iterative_options,
};
use so3anim::so3::average::MeanMethod;
use so3anim::so3::euler::from_euler_xyz_degrees;
use so3anim::so3::log;
use so3anim::so3::metrics::geodesic;

#[test]
fn manifest_means_are_the_averaging_librarys_from_the_manifests_own_samples() {
    let scene = MeanScene::new(params(30, 12.0, 4, 11), 40).unwrap();
    let json = serde_json::to_value(scene.manifest((1280, 720))).unwrap();
    let samples: Vec<Rotation3<f64>> = json["samples"]
        .as_array()
        .unwrap()
        .iter()
        .map(rotation_from_rows)
        .collect();
    assert_eq!(samples.len(), 30);
    assert_eq!(json["outliers"].as_array().unwrap().len(), 4);
    for method in DEFAULT_METHODS {
        let expected = method.mean(&samples, None, &iterative_options(method)).unwrap();
        let got = rotation_from_rows(&json["means"][method.name()]);
        assert!(
            (got.matrix() - expected.matrix()).norm() < 1e-12,
            "{}",
            method.name()
        );
        let error = json["errors_deg"][method.name()].as_f64().unwrap();
        let truth = rotation_from_rows(&json["truth"]);
        assert!((error - geodesic(&truth, &expected).to_degrees()).abs() < 1e-9);
    }
    // The iterations end at the mean and start at the matrix mean.
    for (key, method) in [
        ("karcher_iterations", MeanMethod::Karcher),
        ("median_iterations", MeanMethod::Median),
    ] {
        let its = json[key].as_array().unwrap();
        let first = rotation_from_rows(&its[0]["rotation"]);
        let last = rotation_from_rows(&its[its.len() - 1]["rotation"]);
        let matrix_mean = rotation_from_rows(&json["means"]["matrix"]);
        assert!((first.matrix() - matrix_mean.matrix()).norm() < 1e-12, "{key}");
        let mean = rotation_from_rows(&json["means"][method.name()]);
        assert!((last.matrix() - mean.matrix()).norm() < 1e-15, "{key}");
        assert!(its[its.len() - 1]["step_norm"].as_f64().unwrap() < 1e-12);
    }
}

#[test]
fn karcher_and_median_satisfy_their_optimality_conditions() {
    for (seed, outliers) in [(1, 0), (2, 3), (3, 8)] {
        let scene = MeanScene::new(params(25, 15.0, outliers, seed), 10).unwrap();
        let rotations = scene.set.rotations();
        let karcher = scene.mean_of(MeanMethod::Karcher).unwrap().rotation;
        // Karcher: the tangent-space mean (1/n) sum log(R^T R_i) vanishes.
        let tangent_mean = rotations
            .iter()
            .fold(Vector3::zeros(), |acc, r| acc + log(&(karcher.inverse() * r)))
            / rotations.len() as f64;
        assert!(tangent_mean.norm() < 1e-10, "seed {seed}: {tangent_mean}");
        // Median: the sum of unit tangent vectors vanishes (no sample coincides with it here).
        let median = scene.mean_of(MeanMethod::Median).unwrap().rotation;
        let pull = rotations.iter().fold(Vector3::zeros(), |acc, r| {
            let v = log(&(median.inverse() * r));
            acc + v / v.norm()
        });
        assert!(pull.norm() < 1e-8, "seed {seed}: {pull}");
        // And each minimises its cost against small perturbations.
        let cost = |r: &Rotation3<f64>, p: i32| rotations.iter().map(|s| geodesic(r, s).powi(p)).sum::<f64>();
        for axis in [Vector3::x(), Vector3::y(), Vector3::z()] {
            for h in [1e-3, -1e-3] {
                let nudge = so3anim::so3::exp(&(axis * h));
                assert!(cost(&(karcher * nudge), 2) > cost(&karcher, 2));
                assert!(cost(&(median * nudge), 1) > cost(&median, 1));
            }
        }
    }
}

#[test]
fn the_same_seed_gives_an_identical_manifest_and_another_seed_another() {
    let text = |seed| {
        let scene = MeanScene::new(params(20, 10.0, 3, seed), 24).unwrap();
        serde_json::to_string(&scene.manifest((640, 360))).unwrap()
    };
    assert_eq!(text(5), text(5));
    assert_ne!(text(5), text(6));
}

#[test]
fn the_timeline_walks_every_stage_and_ends_on_the_last_iterate() {
    let scene = MeanScene::new(params(30, 12.0, 4, 11), 60).unwrap();
    assert_eq!(scene.frame_count(), 60);
    let stages: Vec<Stage> = scene.timeline.stages.iter().map(|(s, _)| *s).collect();
    assert_eq!(
        stages,
        [Stage::Direct, Stage::Karcher, Stage::Median, Stage::Final]
    );
    for (stage, method) in [
        (Stage::Karcher, MeanMethod::Karcher),
        (Stage::Median, MeanMethod::Median),
    ] {
        let shown: Vec<usize> = (0..60)
            .map(|i| scene.frame(i))
            .filter(|f| f.stage == stage)
            .map(|f| f.iteration.unwrap())
            .collect();
        let count = scene
            .mean_of(method)
            .unwrap()
            .iterations
            .as_ref()
            .unwrap()
            .iterates
            .len();
        assert_eq!(shown.first(), Some(&0));
        assert_eq!(shown.last(), Some(&(count - 1)));
        assert!(shown.windows(2).all(|w| w[0] <= w[1]), "{shown:?}");
    }
    // Only iterative methods: no closed-form stage.
    let mut only = params(10, 5.0, 0, 1);
    only.methods = vec![MeanMethod::Median];
    let stages: Vec<Stage> = MeanScene::new(only, 20)
        .unwrap()
        .timeline
        .stages
        .iter()
        .map(|(s, _)| *s)
        .collect();
    assert_eq!(stages, [Stage::Median, Stage::Final]);
    // Few frames: a single final stage.
    assert_eq!(
        Timeline::new(&[Stage::Direct, Stage::Karcher, Stage::Final], 2).stages,
        [(Stage::Final, 2)]
    );
}

#[test]
fn iterate_schedule_holds_equally_or_speeds_through_the_tail() {
    // Enough frames: every iterate shown, for about n / K frames each.
    let shown: Vec<usize> = (0..20).map(|j| iterate_at(j, 20, 5)).collect();
    for k in 0..5 {
        let held = shown.iter().filter(|&&s| s == k).count();
        assert!((3..=6).contains(&held), "iterate {k} held {held}: {shown:?}");
    }
    // More iterates than frames: the first steps still one by one, the last iterate at the end.
    let shown: Vec<usize> = (0..30).map(|j| iterate_at(j, 30, 400)).collect();
    assert_eq!(&shown[..2], &[0, 1]);
    assert_eq!(shown[29], 399);
    assert!(shown.windows(2).all(|w| w[0] < w[1]), "{shown:?}");
}

#[test]
fn the_drawlist_has_one_faint_triad_per_sample_every_mean_and_labels_inside() {
    let (n, k) = (30, 4);
    let scene = MeanScene::new(params(n, 12.0, k, 11), 40).unwrap();
    for size in [(1280, 720), (640, 360)] {
        let last = draw_frame(&scene, 39, size.0, size.1).unwrap();
        let meshes = &last.scenes[0].meshes;
        let cones = |pred: &dyn Fn(&so3anim::draw::MeshInstance) -> bool| {
            meshes
                .iter()
                .filter(|m| m.shape == Shape::Cone && pred(m))
                .count()
        };
        assert_eq!(
            cones(&|m| m.color[3] == SAMPLE_ALPHA),
            3 * (n - k),
            "inlier arrow heads"
        );
        assert_eq!(cones(&|m| m.color == OUTLIER_COLOR), 3 * k, "outlier arrow heads");
        let texts: Vec<&str> = last.overlay.labels.iter().map(|l| l.text.as_str()).collect();
        assert!(texts.contains(&TRUTH_LABEL));
        for method in DEFAULT_METHODS {
            // Its label near the frame, its row in the bar chart and, on a wide image, its
            // label in the zoom on the x tips.
            let count = texts.iter().filter(|t| **t == method_label(method)).count();
            let expected = if size.0 >= 900 { 3 } else { 2 };
            assert_eq!(count, expected, "{}: {texts:?}", method.name());
        }
        assert_labels_inside(&last);
        // The labels in the 3D view do not overlap one another.
        let viewport = last.scenes[0].viewport;
        let boxes: Vec<[f32; 4]> = last
            .overlay
            .labels
            .iter()
            .filter(|l| l.text == TRUTH_LABEL || DEFAULT_METHODS.iter().any(|m| method_label(*m) == l.text))
            .map(label_box)
            .filter(|b| b[0] >= viewport.x && b[2] <= viewport.x + viewport.w)
            .collect();
        assert_eq!(boxes.len(), DEFAULT_METHODS.len() + 1);
        for (i, a) in boxes.iter().enumerate() {
            for b in &boxes[i + 1..] {
                let overlap = a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
                assert!(!overlap, "{a:?} overlaps {b:?}");
            }
        }
    }
}

#[test]
fn an_iterative_frame_counts_its_iterations_and_draws_the_current_iterate() {
    let scene = MeanScene::new(params(30, 12.0, 4, 11), 40).unwrap();
    let index = (0..40)
        .find(|&i| scene.frame(i).stage == Stage::Karcher && scene.frame(i).iteration == Some(2))
        .expect("a frame shows Karcher iterate 2");
    let list = draw_frame(&scene, index, 1280, 720).unwrap();
    let karcher = scene
        .mean_of(MeanMethod::Karcher)
        .unwrap()
        .iterations
        .as_ref()
        .unwrap();
    let caption = format!("Karcher iteration 2/{}", karcher.iterations());
    assert!(
        list.overlay
            .labels
            .iter()
            .any(|l| l.text.starts_with(&caption) && l.text.contains("‖r‖ =")),
        "{caption}"
    );
    assert!(list.overlay.labels.iter().any(|l| l.text == "Karcher k = 2"));
    // The median has not started: no label of it near a frame, its bar says it comes next.
    assert!(!list.overlay.labels.iter().any(|l| l.text.starts_with("median k")));
    // The path of the three tips over iterates 0..=2.
    assert_eq!(
        list.scenes[0]
            .tubes
            .iter()
            .filter(|t| t.points.len() == 3)
            .count(),
        3
    );
    assert_labels_inside(&list);
}

#[test]
fn the_noise_sweep_is_exact_without_noise_and_grows_with_it() {
    let sweep = NoiseSweep::new(params(20, 0.0, 0, 3), 30.0).unwrap();
    assert_eq!(sweep.levels_deg[0], 0.0);
    assert_eq!(sweep.max_noise_deg(), 30.0);
    for (method, errors) in DEFAULT_METHODS.iter().zip(&sweep.errors_deg) {
        let first = errors[0].unwrap();
        let last = errors[errors.len() - 1].unwrap();
        assert!(first < 1e-6, "{}: {first}", method.name());
        // At 30 degrees per axis the mean of 20 samples is a few degrees off.
        assert!(last > 1.0 && last < 20.0, "{}: {last}", method.name());
    }
    // With outliers but no noise the median still finds the truth; the naive means do not.
    let robust = NoiseSweep::new(params(20, 0.0, 4, 3), 10.0).unwrap();
    let at_zero =
        |m: MeanMethod| robust.errors_deg[DEFAULT_METHODS.iter().position(|x| *x == m).unwrap()][0].unwrap();
    assert!(at_zero(MeanMethod::Median) < 1e-6);
    assert!(at_zero(MeanMethod::Matrix) > 0.5);
    let json = serde_json::to_value(robust.manifest((320, 180), 4)).unwrap();
    assert_eq!(
        json["noise_levels_deg"].as_array().unwrap().len(),
        sweep.levels_deg.len()
    );
    assert_eq!(json["frame_noise_deg"][3].as_f64().unwrap(), 10.0);
    let list = so3anim::draw::mean::draw_sweep_frame(&robust, 2, 4, 1280, 720).unwrap();
    assert_labels_inside(&list);
}

/// The closed-form means recomputed here with nalgebra's own log/exp, SVD and quaternions (not
/// the crate's routines), from the scene's samples.
#[test]
fn closed_form_means_match_an_independent_computation() {
    use nalgebra::{UnitQuaternion, Vector4};
    let scene = MeanScene::new(params(35, 14.0, 5, 21), 10).unwrap();
    let rs = scene.set.rotations();
    let n = rs.len() as f64;
    let close = |method: MeanMethod, expected: &Rotation3<f64>, tol: f64| {
        let got = scene.mean_of(method).unwrap().rotation;
        let d = geodesic(&got, expected);
        assert!(d < tol, "{}: {d:e} rad off", method.name());
    };
    // Angle-axis: exp(mean of the rotation vectors).
    let w = rs.iter().fold(Vector3::zeros(), |a, r| a + r.scaled_axis()) / n;
    close(MeanMethod::AxisAngle, &Rotation3::from_scaled_axis(w), 1e-12);
    // Matrix: U V^T of the SVD of the sum (these samples are far from a reflection).
    let m = rs.iter().fold(Matrix3::zeros(), |a, r| a + r.matrix()) / n;
    let svd = m.svd(true, true);
    let (u, vt) = (svd.u.unwrap(), svd.v_t.unwrap());
    let d = (u * vt).determinant().signum();
    let projected = u * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * vt;
    close(
        MeanMethod::Matrix,
        &Rotation3::from_matrix_unchecked(projected),
        1e-12,
    );
    // Quaternion: signs aligned to the first, summed, normalised.
    let q0 = UnitQuaternion::from_rotation_matrix(&rs[0]).into_inner().coords;
    let sum = rs.iter().fold(Vector4::zeros(), |a, r| {
        let q = UnitQuaternion::from_rotation_matrix(r).into_inner().coords;
        a + if q.dot(&q0) < 0.0 { -q } else { q }
    });
    let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::from(sum));
    close(MeanMethod::Quaternion, &q.to_rotation_matrix(), 1e-12);
    // Euler (R = Rx(a) Ry(b) Rz(g)): a = atan2(-r12, r22), b = asin(r02), g = atan2(-r01, r00).
    let angles = rs.iter().fold(Vector3::zeros(), |acc, r| {
        let m = r.matrix();
        acc + Vector3::new(
            (-m[(1, 2)]).atan2(m[(2, 2)]),
            m[(0, 2)].asin(),
            (-m[(0, 1)]).atan2(m[(0, 0)]),
        )
    }) / n;
    let euler = Rotation3::from_axis_angle(&Vector3::x_axis(), angles.x)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), angles.y)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), angles.z);
    close(MeanMethod::Euler, &euler, 1e-9);
}

#[test]
fn the_zoom_measures_the_error_rotation_in_degrees_in_the_truths_frame() {
    use so3anim::draw::mean::error_vector_deg;
    let truth = from_euler_xyz_degrees(30.0, -20.0, 45.0);
    let e = error_vector_deg(&truth, &truth);
    assert!(e.iter().all(|c| c.abs() < 1e-12), "{e:?}");
    // Turning by a about the truth's own axis k puts a into component k, and nothing else.
    let a = 4.0f64;
    for k in 0..3 {
        let axis = Vector3::ith(k, 1.0);
        let e = error_vector_deg(&truth, &(truth * so3anim::so3::exp(&(axis * a.to_radians()))));
        for (i, c) in e.iter().enumerate() {
            let want = if i == k { a } else { 0.0 };
            assert!((c - want).abs() < 1e-9, "axis {k}: {e:?}");
        }
    }
}

#[test]
fn a_tall_image_lays_out_or_names_a_size_and_never_panics() {
    // Found by the size search of draw::fit: on tall images (600x4096, and the wider sizes the
    // search then tries) a label line was taller than the label placer's room, and
    // f32::clamp(top, bottom) with bottom < top panicked.
    let scene = MeanScene::new(params(40, 12.0, 6, 7), 12).unwrap();
    for (width, height) in [(600, 4096), (600, 16384), (3000, 9000)] {
        for index in [0, 11] {
            if let Err(e) = draw_frame(&scene, index, width, height) {
                assert!(e.to_string().contains("give at least"), "{width}x{height}: {e}");
            }
        }
    }
}
