//! The IK captions say what the frame shows (issue 17): in-between frames are labelled and
//! flagged as such, the residual plot names its curves, small numbers keep their digits, and
//! every 3D view carries a labelled world triad.

use nalgebra::{Point3, Vector3};
use so3anim::chain::{Chain, SolverKind};
use so3anim::draw::ik::{draw_frame, significant};
use so3anim::draw::{AXIS_COLORS, DrawList, Shape};
use so3anim::scene::ik::{Goal, IkScene, IkSetup};

fn scene(solvers: &[SolverKind], substeps: usize) -> IkScene {
    let chain = Chain::new(&[1.0, 0.8, 0.6]).unwrap();
    let start = chain.rest_configuration();
    IkScene::new(IkSetup {
        chain,
        start,
        goal: Goal::Point(Vector3::new(1.2, 0.9, 0.7)),
        solvers: solvers.to_vec(),
        tolerance: 1e-9,
        max_iterations: 60,
        substeps,
        frames: None,
        jacobian: so3anim::chain::JacobianKind::Exact,
    })
    .unwrap()
}

fn texts(list: &DrawList) -> Vec<&str> {
    list.overlay.labels.iter().map(|l| l.text.as_str()).collect()
}

#[test]
fn in_between_frames_are_labelled_between_two_iterations_and_flagged_in_the_manifest() {
    // The command: `ik --target 1.2,0.9,0.7 --solver all --substeps 3`, frame 6 is half
    // way from iteration 1 to 2 (6 = 1 * 4 + 2).
    let scene = scene(&SolverKind::ALL, 3);
    let manifest = serde_json::to_value(scene.manifest((1280, 720))).unwrap();
    let frames = manifest["frames"].as_array().unwrap();
    for (i, f) in frames.iter().enumerate() {
        let between = i < scene.natural_frames && i % 4 != 0;
        assert_eq!(f["between"], between, "frame {i}");
        let step = if i < scene.natural_frames {
            i / 4
        } else {
            scene.steps()
        };
        assert_eq!(f["iteration"], step, "frame {i}");
        assert!(f.get("sample").is_none());
    }
    let steps = scene.steps();
    let list = draw_frame(&scene, 6, 1280, 720).unwrap();
    let labels = texts(&list);
    assert!(
        labels.contains(&format!("between iterations 1 and 2 of {steps}").as_str()),
        "{labels:?}"
    );
    // No panel claims to show iteration 1: every unfinished run says "between".
    assert!(!labels.contains(&"iteration 1"), "{labels:?}");
    let unfinished = scene.frames[6].solvers.iter().filter(|s| !s.finished).count();
    assert_eq!(
        labels
            .iter()
            .filter(|t| **t == "between iterations 1 and 2")
            .count(),
        unfinished
    );
    // A keyframe still says which iteration it is.
    let on_iterate = draw_frame(&scene, 8, 1280, 720).unwrap();
    assert!(texts(&on_iterate).contains(&"iteration 2"));

    // The single-solver info column says the same.
    let newton = self::scene(&[SolverKind::Newton], 3);
    let list = draw_frame(&newton, 6, 1280, 720).unwrap();
    assert!(
        texts(&list).contains(&"between iterations 1 and 2"),
        "{:?}",
        texts(&list)
    );
}

#[test]
fn the_residual_plot_cursor_stays_on_the_iterate_last_passed() {
    let scene = scene(&[SolverKind::Newton], 3);
    // The plot's cursor line is the only vertical line of the cursor's colour; on frame 6
    // (iteration 1 and a half) and frame 4 (iteration 1) it is at the same x.
    let cursor_x = |i: usize| -> f32 {
        let list = draw_frame(&scene, i, 1280, 720).unwrap();
        let cursors: Vec<f32> = list
            .overlay
            .lines
            .iter()
            .filter(|l| l.color == so3anim::draw::plot::CURSOR && l.points.len() == 2)
            .map(|l| l.points[0][0])
            .collect();
        assert_eq!(cursors.len(), 1, "frame {i}: {cursors:?}");
        cursors[0]
    };
    assert_eq!(cursor_x(6), cursor_x(4));
    assert!(cursor_x(8) > cursor_x(4) + 1.0);
}

#[test]
fn the_residual_plot_of_several_solvers_has_a_legend_naming_each() {
    let scene = scene(&SolverKind::ALL, 1);
    for (w, h) in [(1280, 720), (1920, 1080), (1024, 768)] {
        let list = draw_frame(&scene, 3, w, h).unwrap();
        let labels = texts(&list);
        for name in ["Newton", "transpose", "DLS", "CCD", "FABRIK", "tolerance 1e-9"] {
            assert!(
                labels.contains(&name),
                "{w}x{h}: no legend entry {name} in {labels:?}"
            );
        }
    }
}

#[test]
fn small_numbers_keep_their_significant_digits() {
    assert_eq!(significant(4.0e-6, 3), "4.00e-6");
    assert_eq!(significant(0.175, 3), "0.175");
    assert_eq!(significant(0.0123, 3), "0.0123");
    assert_eq!(significant(1.5, 3), "1.50");
    assert_eq!(significant(123.0, 3), "123");
    assert_eq!(significant(0.0, 3), "0");
    assert_eq!(significant(-2.5e-9, 2), "-2.5e-9");
    // The transpose run's late steps are a few micrometres: drawn with their digits, as the
    // manifest has them.
    let scene = scene(&[SolverKind::Transpose], 0);
    let keyframes = &scene.runs[0].keyframes;
    let k = keyframes
        .iter()
        .position(|kf| kf.step_length < 1e-4 && kf.step_length > 0.0)
        .expect("a small step");
    let list = draw_frame(&scene, k, 1280, 720).unwrap();
    let want = format!("step ‖Δx‖ = {:.2e}", keyframes[k].step_length);
    assert!(
        texts(&list).contains(&want.as_str()),
        "{want} not in {:?}",
        texts(&list)
    );
    assert!(!texts(&list).iter().any(|t| t.contains("= 0.000")));
}

#[test]
fn every_view_has_a_world_triad_with_its_axes_named() {
    let scene = scene(&SolverKind::ALL, 1);
    for (w, h) in [(1280, 720), (720, 1280), (1080, 1080)] {
        let list = draw_frame(&scene, 0, w, h).unwrap();
        let lowest_joint = scene.frames[0].solvers[0]
            .pose
            .joint_positions
            .iter()
            .map(|p| p.z)
            .fold(f64::INFINITY, f64::min) as f32;
        for view in &list.scenes {
            let v = view.viewport;
            // Three unrotated arrows from one point: red along x, green along y, blue along z.
            let origin = view
                .meshes
                .iter()
                .filter(|m| m.color == AXIS_COLORS[0] && m.shape == Shape::Cylinder)
                .map(|m| m.transform.transform_point(&Point3::origin()))
                .find(|p| {
                    // On the floor, below every joint (joint frames are unrotated at rest too).
                    p.z < lowest_joint - 0.05
                        && view.meshes.iter().any(|m| {
                            m.color == AXIS_COLORS[2]
                                && m.shape == Shape::Cylinder
                                && (m.transform.transform_point(&Point3::origin()) - p).norm() < 1e-5
                                && m.transform.transform_vector(&Vector3::z()).normalize().z > 0.999
                        })
                });
            assert!(origin.is_some(), "{w}x{h}: no world triad");
            for name in ["x", "y", "z"] {
                let label = list
                    .overlay
                    .labels
                    .iter()
                    .find(|l| {
                        l.text == name
                            && l.pos[0] > v.x
                            && l.pos[0] < v.x + v.w
                            && l.pos[1] > v.y
                            && l.pos[1] < v.y + v.h
                    })
                    .unwrap_or_else(|| panic!("{w}x{h}: axis {name} not named inside {v:?}"));
                let axis = ["x", "y", "z"].iter().position(|n| *n == name).unwrap();
                assert_eq!(label.color, AXIS_COLORS[axis]);
            }
        }
    }
}

#[test]
fn an_unreachable_target_plots_its_plateau_against_the_closest_reachable_distance() {
    // The command: `ik --target 2.5,1.5,1.0 --solver all --max-iters 25`.
    let chain = Chain::new(&[1.0, 0.8, 0.6]).unwrap();
    let start = chain.rest_configuration();
    let scene = IkScene::new(IkSetup {
        chain,
        start,
        goal: Goal::Point(Vector3::new(2.5, 1.5, 1.0)),
        solvers: SolverKind::ALL.to_vec(),
        tolerance: 1e-9,
        max_iterations: 25,
        substeps: 0,
        frames: None,
        jacobian: so3anim::chain::JacobianKind::Exact,
    })
    .unwrap();
    // The closest reachable point of a 2.4 m chain of ball joints at the origin: |q| - 2.4.
    let closest = Vector3::new(2.5, 1.5, 1.0).norm() - 2.4;
    let list = draw_frame(&scene, scene.frame_count() - 1, 1280, 720).unwrap();
    let labels = texts(&list);
    let reference = format!("closest reachable {}", so3anim::draw::ik::metres(closest));
    assert!(
        labels.contains(&reference.as_str()),
        "{reference} not in {labels:?}"
    );
    // No tolerance line 1e-9 stretching the axis far below every curve; a linear axis from 0.
    assert!(!labels.iter().any(|t| t.starts_with("tolerance")), "{labels:?}");
    assert!(
        !labels.iter().any(|t| t.contains("10⁻")),
        "a log axis: {labels:?}"
    );
    assert!(labels.contains(&"Residual ‖p − q‖ per iteration"));
}

#[test]
fn a_moving_target_plots_the_iterations_per_sample_and_counts_samples_alike() {
    let chain = Chain::new(&[1.0, 0.8, 0.6]).unwrap();
    let start = chain.rest_configuration();
    let scene = IkScene::new(IkSetup {
        chain,
        start,
        goal: Goal::Circle(so3anim::scene::ik::TargetCircle {
            center: Vector3::new(1.0, 0.0, 0.8),
            radius: 0.6,
            samples: 24,
        }),
        solvers: vec![SolverKind::Newton, SolverKind::Transpose],
        tolerance: 1e-9,
        max_iterations: 200,
        substeps: 0,
        frames: None,
        jacobian: so3anim::chain::JacobianKind::Exact,
    })
    .unwrap();
    let list = draw_frame(&scene, 12, 1280, 720).unwrap();
    let labels = texts(&list);
    for run in &scene.runs {
        let total: usize = run.keyframes.iter().filter_map(|k| k.iterations_used).sum();
        let name = so3anim::draw::identity::short_solver_label(run.solver);
        let entry = format!("{name}: {total} in total");
        assert!(labels.contains(&entry.as_str()), "{entry} not in {labels:?}");
    }
    assert!(
        labels.contains(&"Iterations per target sample, warm-started"),
        "{labels:?}"
    );
    // The header and the panels count the 25 solves alike (24 samples, the first again).
    assert!(labels.contains(&"target sample 13 of 25"), "{labels:?}");
    let last = draw_frame(&scene, scene.frame_count() - 1, 1280, 720).unwrap();
    let last = texts(&last);
    assert!(last.contains(&"target sample 25 of 25"), "{last:?}");
    assert!(
        last.iter()
            .any(|t| t.starts_with("tracked") && t.ends_with("/25 samples")),
        "{last:?}"
    );
}
