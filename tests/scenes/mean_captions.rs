//! The averaging captions say what the frame shows (issue 17): the zoom shows the whole error
//! rotation (roll about x included), a layout without the zoom says so, the Karcher and
//! Weiszfeld steps are written as computed, and the 3D labels never overlap.

use nalgebra::Vector3;
use so3anim::draw::DrawList;
use so3anim::draw::mean::{draw_frame, draw_sweep_frame, error_vector_deg, method_label, step_formula};
use so3anim::draw::text::{anchor_fraction, measure};
use so3anim::scene::mean::{DEFAULT_METHODS, MeanParams, MeanScene, NoiseSweep, Stage};
use so3anim::so3::average::MeanMethod;
use so3anim::so3::euler::from_euler_xyz_degrees;

fn params(samples: usize, noise_deg: f64, outliers: usize, seed: u64) -> MeanParams {
    MeanParams {
        truth: from_euler_xyz_degrees(30.0, -20.0, 45.0),
        samples,
        noise_deg,
        outliers,
        seed,
        methods: DEFAULT_METHODS.to_vec(),
    }
}

fn texts(list: &DrawList) -> Vec<&str> {
    list.overlay.labels.iter().map(|l| l.text.as_str()).collect()
}

#[test]
fn the_zoom_shows_the_whole_error_rotation_roll_included() {
    let truth = from_euler_xyz_degrees(30.0, -20.0, 45.0);
    // A pure roll about the truth's own x axis: invisible to the x tip, all in e_x.
    let roll = truth * so3anim::so3::exp(&(Vector3::x() * 28f64.to_radians()));
    let e = error_vector_deg(&truth, &roll);
    assert!(
        (e[0] - 28.0).abs() < 1e-9 && e[1].abs() < 1e-9 && e[2].abs() < 1e-9,
        "{e:?}"
    );
    // The run: every mean's error vector has the length of its geodesic error.
    let scene = MeanScene::new(params(40, 25.0, 10, 3), 90).unwrap();
    for mean in &scene.means {
        let e = error_vector_deg(&truth, &mean.rotation);
        let norm = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
        assert!((norm - mean.error.to_degrees()).abs() < 1e-9, "{:?}", mean.method);
    }
    let list = draw_frame(&scene, 89, 1280, 720).unwrap();
    let labels = texts(&list);
    assert!(labels.contains(&"Errors log(R_truthᵀR), degrees"), "{labels:?}");
    assert!(
        labels.contains(&"e_x: the roll about the truth's x axis"),
        "{labels:?}"
    );
    for method in DEFAULT_METHODS {
        assert_eq!(
            labels.iter().filter(|t| **t == method_label(method)).count(),
            3,
            "{method:?}"
        );
    }
}

#[test]
fn a_layout_without_the_zoom_says_so() {
    let scene = MeanScene::new(params(40, 12.0, 6, 7), 90).unwrap();
    let note = |list: &DrawList| {
        list.overlay
            .labels
            .iter()
            .any(|l| l.text.contains("zoom on the errors") || l.text.starts_with("Zoom on the errors"))
    };
    for (w, h) in [(640, 360), (720, 1280), (1024, 768)] {
        let list = draw_frame(&scene, 45, w, h).unwrap();
        let zoom = texts(&list).iter().any(|t| t.starts_with("Errors"));
        assert!(
            zoom != note(&list),
            "{w}x{h}: zoom drawn {zoom}, note {}",
            note(&list)
        );
    }
    assert!(note(&draw_frame(&scene, 45, 640, 360).unwrap()));
    assert!(!note(&draw_frame(&scene, 45, 1280, 720).unwrap()));
}

#[test]
fn each_iterative_stage_writes_its_step_with_the_one_over_n() {
    let scene = MeanScene::new(params(40, 12.0, 6, 7), 90).unwrap();
    let karcher = step_formula(Some(MeanMethod::Karcher));
    assert!(karcher[0].contains("r = (1/n) Σ log(R⁻¹Rᵢ)"));
    for i in 0..90 {
        let stage = scene.frame(i).stage;
        let labels = draw_frame(&scene, i, 1280, 720).unwrap();
        let labels = texts(&labels);
        let has = |m: MeanMethod| step_formula(Some(m)).iter().any(|v| labels.contains(v));
        assert_eq!(
            has(MeanMethod::Karcher),
            stage == Stage::Karcher,
            "frame {i} ({stage:?})"
        );
        assert_eq!(
            has(MeanMethod::Median),
            stage == Stage::Median,
            "frame {i} ({stage:?})"
        );
    }
}

#[test]
fn the_sweeps_sphere_labels_never_overlap() {
    let sweep = NoiseSweep::new(params(40, 12.0, 6, 7), 20.0).unwrap();
    let names: Vec<&str> = DEFAULT_METHODS
        .iter()
        .map(|m| method_label(*m))
        .chain(["truth"])
        .collect();
    for (w, h) in [
        (1280, 720),
        (1920, 1080),
        (1024, 768),
        (1080, 1080),
        (720, 1280),
        (640, 360),
    ] {
        for frame in [0, 30, 89] {
            let list = draw_sweep_frame(&sweep, frame, 90, w, h).unwrap();
            let v = list.scenes[0].viewport;
            let boxes: Vec<[f32; 4]> = list
                .overlay
                .labels
                .iter()
                .filter(|l| names.contains(&l.text.as_str()))
                .map(|l| {
                    let [bw, bh] = measure(&l.text, l.size_px, l.weight);
                    let [fx, fy] = anchor_fraction(l.anchor);
                    let (x, y) = (l.pos[0] - fx * bw, l.pos[1] - fy * bh);
                    [x, y, x + bw, y + bh]
                })
                .filter(|b| b[0] >= v.x && b[2] <= v.x + v.w && b[1] >= v.y && b[3] <= v.y + v.h)
                .collect();
            assert_eq!(boxes.len(), names.len(), "{w}x{h} frame {frame}");
            for (i, a) in boxes.iter().enumerate() {
                for b in &boxes[i + 1..] {
                    let overlap = a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
                    assert!(!overlap, "{w}x{h} frame {frame}: {a:?} overlaps {b:?}");
                }
            }
        }
    }
}
