//! The IK animation's scene, layout and manifest: the timeline (keyframes, geodesic substeps,
//! holds), what a frame draws (bones, joint spheres at the FK positions, the target, the residual
//! plot), and the manifest's numbers against an independent solve.

use nalgebra::{Point3, Vector3};
use so3anim::chain::{Chain, SolverKind, SolverOptions, Target, solve};
use so3anim::draw::Shape;
use so3anim::draw::ik::{BONE_COLOR, TARGET_COLOR, draw_frame};
use so3anim::draw::style::INK;
use so3anim::scene::ik::{Goal, HOLD_FRAMES, IkScene, IkSetup, RunStatus, TargetCircle};

fn setup(solvers: &[SolverKind], goal: Goal, substeps: usize, frames: Option<usize>) -> IkSetup {
    let chain = Chain::new(&[1.0, 0.8, 0.6]).unwrap();
    let start = chain.rest_configuration();
    IkSetup {
        chain,
        start,
        goal,
        solvers: solvers.to_vec(),
        tolerance: 1e-9,
        max_iterations: 60,
        substeps,
        frames,
        jacobian: so3anim::chain::JacobianKind::Exact,
    }
}

fn q() -> Vector3<f64> {
    Vector3::new(1.2, 0.9, 0.7)
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) -> bool {
    (a - b).norm() <= tol
}

#[test]
fn substeps_put_k_in_between_frames_per_iteration_and_a_hold_at_the_end() {
    for substeps in [0, 1, 3] {
        let scene = IkScene::new(setup(&[SolverKind::Newton], Goal::Point(q()), substeps, None)).unwrap();
        let steps = scene.steps();
        let trace = &scene.runs[0].solutions[0].trace;
        assert_eq!(steps, trace.len() - 1, "one keyframe per recorded iteration");
        assert_eq!(scene.natural_frames, 1 + steps * (substeps + 1));
        assert_eq!(scene.frame_count(), scene.natural_frames + HOLD_FRAMES);
        let per = substeps + 1;
        for (k, it) in trace.iter().enumerate() {
            // Frame k (K + 1) shows iteration k exactly.
            let f = &scene.frames[k * per].solvers[0];
            assert_eq!(f.pose, it.pose, "keyframe {k} with {substeps} substeps");
            assert_eq!(f.fraction, 0.0);
        }
        // In-between frames follow every joint's geodesic.
        if substeps > 0 {
            let chain = &scene.setup.chain;
            for k in 0..steps {
                for j in 1..=substeps {
                    let s = j as f64 / per as f64;
                    let f = &scene.frames[k * per + j].solvers[0];
                    let expected = chain
                        .interpolate_pose(&trace[k].configuration, &trace[k + 1].configuration, s)
                        .unwrap();
                    assert!((f.fraction - s).abs() < 1e-15);
                    for (a, b) in f.pose.joint_positions.iter().zip(&expected.joint_positions) {
                        assert!(close(a, b, 1e-12), "frame {} joint {a} vs {b}", k * per + j);
                    }
                    assert!((f.residual - (f.pose.end_effector() - q()).norm()).abs() < 1e-12);
                }
            }
        }
        // The hold repeats the final pose.
        let last = &scene.frames[scene.frame_count() - 1].solvers[0];
        assert!(last.finished);
        assert_eq!(last.pose, trace.last().unwrap().pose);
    }
}

#[test]
fn an_explicit_frame_count_holds_the_rest_and_too_few_is_refused() {
    let natural = IkScene::new(setup(&[SolverKind::Newton], Goal::Point(q()), 2, None))
        .unwrap()
        .natural_frames;
    let scene = IkScene::new(setup(
        &[SolverKind::Newton],
        Goal::Point(q()),
        2,
        Some(natural + 30),
    ))
    .unwrap();
    assert_eq!(scene.frame_count(), natural + 30);
    let err = IkScene::new(setup(
        &[SolverKind::Newton],
        Goal::Point(q()),
        2,
        Some(natural - 1),
    ))
    .unwrap_err();
    assert_eq!(err.exit_code(), 2);
    assert!(
        err.to_string().contains(&format!("takes {natural} frames")),
        "{err}"
    );
}

#[test]
fn all_solvers_run_in_sync_and_the_short_runs_hold_their_final_pose() {
    let scene = IkScene::new(setup(&SolverKind::ALL, Goal::Point(q()), 1, None)).unwrap();
    let lengths: Vec<usize> = scene.runs.iter().map(|r| r.keyframes.len() - 1).collect();
    assert_eq!(scene.steps(), *lengths.iter().max().unwrap());
    for (i, frame) in scene.frames.iter().enumerate() {
        for (run, state) in scene.runs.iter().zip(&frame.solvers) {
            let last = run.keyframes.len() - 1;
            if frame.step >= last {
                assert!(state.finished, "frame {i} {}", run.solver);
                assert_eq!(state.pose, run.keyframes[last].pose);
            } else {
                assert_eq!(state.keyframe, frame.step, "frame {i} {}", run.solver);
            }
        }
    }
    for run in &scene.runs {
        assert!(
            matches!(run.status, RunStatus::Converged { at } if at == run.keyframes.len() - 1),
            "{}: {:?}",
            run.solver,
            run.status
        );
        assert!(run.status.label().starts_with("converged at "));
    }
}

#[test]
fn a_frame_draws_the_bones_the_joints_at_their_fk_positions_the_target_and_the_plot() {
    let scene = IkScene::new(setup(&[SolverKind::Newton], Goal::Point(q()), 0, None)).unwrap();
    let k = 2;
    let it = &scene.runs[0].solutions[0].trace[k];
    let list = draw_frame(&scene, k, 1280, 720).unwrap();
    assert_eq!(list.scenes.len(), 1);
    let view = &list.scenes[0];
    let solid_bones: Vec<_> = view
        .meshes
        .iter()
        .filter(|m| m.shape == Shape::Bone && m.color == BONE_COLOR)
        .collect();
    assert_eq!(solid_bones.len(), 3, "one solid bone per chain bone");
    for (b, pair) in solid_bones.iter().zip(it.pose.joint_positions.windows(2)) {
        let tail = b.transform.transform_point(&Point3::origin());
        let head = b.transform.transform_point(&Point3::new(0.0, 0.0, 1.0));
        assert!((tail.coords.map(f64::from) - pair[0]).norm() < 1e-5);
        assert!((head.coords.map(f64::from) - pair[1]).norm() < 1e-5);
    }
    let ghosts = view
        .meshes
        .iter()
        .filter(|m| m.shape == Shape::Bone && m.color[3] < 1.0)
        .count();
    assert_eq!(ghosts, 3 * k, "iterations 0 .. k-1 as ghosts");
    let joint_centres: Vec<Vector3<f64>> = view
        .meshes
        .iter()
        .filter(|m| m.shape == Shape::Sphere && m.color == INK)
        .map(|m| {
            m.transform
                .transform_point(&Point3::origin())
                .coords
                .map(f64::from)
        })
        .collect();
    assert_eq!(joint_centres.len(), 3);
    for (c, p) in joint_centres.iter().zip(&it.pose.joint_positions) {
        assert!(close(c, p, 1e-5), "joint sphere {c} at FK {p}");
    }
    let target_sphere = view.meshes.iter().find(|m| {
        m.shape == Shape::Sphere
            && m.color[..3] == TARGET_COLOR[..3]
            && (m
                .transform
                .transform_point(&Point3::origin())
                .coords
                .map(f64::from)
                - q())
            .norm()
                < 1e-5
    });
    assert!(target_sphere.is_some(), "the target is drawn at q");
    assert!(
        list.overlay.labels.iter().any(|l| l.text.starts_with("Residual")),
        "the residual plot is drawn"
    );
    let steps = scene.steps();
    assert!(
        list.overlay
            .labels
            .iter()
            .any(|l| l.text == format!("iteration 2 of {steps}"))
    );
    // Every frame's 3D view uses the same camera.
    let last = draw_frame(&scene, scene.frame_count() - 1, 1280, 720).unwrap();
    assert_eq!(last.scenes[0].camera, view.camera);
}

#[test]
fn every_joint_of_every_frame_projects_inside_its_viewport() {
    for goal in [
        Goal::Point(q()),
        Goal::Point(Vector3::new(-1.0, -1.5, -0.8)),
        Goal::Circle(TargetCircle {
            center: Vector3::new(1.0, 0.5, 0.4),
            radius: 0.5,
            samples: 12,
        }),
    ] {
        let scene = IkScene::new(setup(&SolverKind::ALL, goal, 1, None)).unwrap();
        for (size, i) in [((1280, 720), 0), ((640, 360), scene.frame_count() / 2)] {
            let list = draw_frame(&scene, i, size.0, size.1).unwrap();
            for (view, state) in list.scenes.iter().zip(&scene.frames[i].solvers) {
                for p in state.pose.joint_positions.iter().chain([&state.target]) {
                    let p = Point3::new(p.x as f32, p.y as f32, p.z as f32);
                    let [x, y] = view.camera.project(&p, &view.viewport).unwrap();
                    let v = view.viewport;
                    assert!(
                        x > v.x && x < v.x + v.w && y > v.y && y < v.y + v.h,
                        "{p} lands at ({x}, {y}) outside {v:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_manifest_holds_the_numbers_of_an_independent_solve() {
    let scene = IkScene::new(setup(
        &[SolverKind::Newton, SolverKind::Ccd],
        Goal::Point(q()),
        2,
        None,
    ))
    .unwrap();
    let m = serde_json::to_value(scene.manifest((1280, 720))).unwrap();
    assert_eq!(m["mode"], "ik");
    assert_eq!(m["frame_count"], scene.frame_count());
    assert_eq!(m["frames"].as_array().unwrap().len(), scene.frame_count());
    let chain = Chain::new(&[1.0, 0.8, 0.6]).unwrap();
    for kind in [SolverKind::Newton, SolverKind::Ccd] {
        let options = SolverOptions {
            tolerance: 1e-9,
            max_iterations: 60,
            // The scene's setup: the exact Jacobian of the angle-axis parameters.
            jacobian: so3anim::chain::JacobianKind::Exact,
            ..SolverOptions::default()
        };
        let solution = solve(&chain, &Target::position(q()), kind, &options).unwrap();
        let entry = &m["solvers"][kind.name()];
        assert_eq!(entry["converged"], true, "{kind}");
        let iterations = entry["iterations"].as_array().unwrap();
        assert_eq!(iterations.len(), solution.trace.len());
        for (e, it) in iterations.iter().zip(&solution.trace) {
            assert_eq!(e["residual"].as_f64().unwrap(), it.position_residual);
            let positions = e["joint_positions"].as_array().unwrap();
            assert_eq!(positions.len(), 4, "joint 0 .. end effector");
            for (p, expected) in positions.iter().zip(&it.pose.joint_positions) {
                let p: Vec<f64> = p
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect();
                assert_eq!(Vector3::new(p[0], p[1], p[2]), *expected);
            }
            let rotations = e["joint_rotations"].as_array().unwrap();
            for (w, expected) in rotations.iter().zip(&it.configuration.joint_rotations) {
                let w: Vec<f64> = w
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect();
                assert_eq!(Vector3::new(w[0], w[1], w[2]), *expected);
            }
        }
        let last = iterations.last().unwrap()["residual"].as_f64().unwrap();
        assert!(last <= 1e-9, "{kind} ends at {last}");
    }
}

#[test]
fn tracking_a_circle_warm_starts_each_sample_from_the_last_solution() {
    let circle = TargetCircle {
        center: Vector3::new(1.0, 0.6, 0.5),
        radius: 0.5,
        samples: 16,
    };
    let scene = IkScene::new(setup(&[SolverKind::Dls], Goal::Circle(circle.clone()), 1, None)).unwrap();
    let run = &scene.runs[0];
    assert_eq!(run.keyframes.len(), 17, "16 samples and the first again");
    assert_eq!(
        run.status,
        RunStatus::Tracked {
            converged: 17,
            samples: 17
        }
    );
    let points = circle.points();
    assert!(close(&points[0], &points[16], 1e-12), "the loop closes");
    for (j, (k, p)) in run.keyframes.iter().zip(&points).enumerate() {
        assert!(close(&k.target, p, 0.0));
        assert!(close(&k.pose.end_effector(), p, 1e-9), "sample {j}");
        assert!(((p - circle.center).norm() - 0.5).abs() < 1e-12);
        assert!((p.z - 0.5).abs() < 1e-15, "a horizontal circle");
    }
    for j in 1..run.solutions.len() {
        assert_eq!(
            run.solutions[j].trace[0].configuration,
            run.solutions[j - 1].configuration,
            "sample {j} starts where sample {} ended",
            j - 1
        );
    }
    // Warm starts need far fewer iterations than the cold first solve.
    let warm: usize = run.solutions[1..].iter().map(|s| s.iterations).max().unwrap();
    assert!(
        warm < run.solutions[0].iterations,
        "warm {warm} vs cold {}",
        run.solutions[0].iterations
    );
    // In-between frames move the target along the chord between samples.
    let f = &scene.frames[1].solvers[0];
    assert!(close(&f.target, &((points[0] + points[1]) * 0.5), 1e-12));
    let f = &scene.frames[3].solvers[0];
    assert!(close(&f.target, &((points[1] + points[2]) * 0.5), 1e-12));
    let m = serde_json::to_value(scene.manifest((640, 360))).unwrap();
    assert_eq!(m["target_path"]["samples"], 16);
    assert_eq!(m["solvers"]["dls"]["samples"].as_array().unwrap().len(), 17);
    assert_eq!(m["solvers"]["dls"]["converged"], true);
    let total: usize = run.solutions.iter().map(|s| s.trace.len()).sum();
    assert_eq!(m["solvers"]["dls"]["iterations"].as_array().unwrap().len(), total);
}

#[test]
fn an_unreachable_target_is_labelled_with_the_closest_distance() {
    let far = Vector3::new(3.0, 1.0, 1.0);
    let scene = IkScene::new(setup(&[SolverKind::Dls], Goal::Point(far), 0, None)).unwrap();
    let expected = far.norm() - 2.4;
    match scene.runs[0].status {
        RunStatus::Unreachable { closest, .. } => assert!((closest - expected).abs() < 1e-6, "{closest}"),
        other => panic!("expected unreachable, got {other:?}"),
    }
    assert_eq!(
        scene.runs[0].status.label(),
        format!("unreachable: closest {expected:.3} m")
    );
    let list = draw_frame(&scene, scene.frame_count() - 1, 640, 360).unwrap();
    assert!(
        list.overlay
            .labels
            .iter()
            .any(|l| l.text.starts_with("unreachable: closest"))
    );
}

#[test]
fn hitting_the_iteration_cap_is_labelled_stopped() {
    let mut capped = setup(&[SolverKind::Transpose], Goal::Point(q()), 0, None);
    capped.max_iterations = 3;
    let scene = IkScene::new(capped).unwrap();
    assert_eq!(scene.runs[0].status, RunStatus::Stopped { at: 3 });
    assert_eq!(scene.runs[0].status.label(), "stopped at 3");
    assert_eq!(scene.steps(), 3);
    let m = serde_json::to_value(scene.manifest((640, 360))).unwrap();
    assert_eq!(m["solvers"]["transpose"]["converged"], false);
    assert_eq!(m["solvers"]["transpose"]["outcome"], "iteration-cap");
}

#[test]
fn lengths_whose_squares_overflow_are_refused_before_solving() {
    use so3anim::scene::ik::MAX_LENGTH;
    let far = Vector3::new(1e200, 0.0, 0.0);
    let err = IkScene::new(setup(&[SolverKind::Newton], Goal::Point(far), 0, None)).unwrap_err();
    assert_eq!(err.exit_code(), 2);
    assert!(err.to_string().contains("beyond"), "{err}");
    let mut long_bones = setup(&[SolverKind::Dls], Goal::Point(q()), 0, None);
    long_bones.start.bone_lengths[0] = 2.0 * MAX_LENGTH;
    assert!(IkScene::new(long_bones).is_err());
}
