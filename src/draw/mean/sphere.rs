//! The averaging layout's 3D panel: the samples as faint frames with their axis tips, the truth,
//! the means on screen (bold when current) with their labels, the iterates' paths, and the
//! camera that shows the truth's axes longest.

use super::{
    MEAN_RADIUS, OUTLIER_COLOR, SAMPLE_ALPHA, SAMPLE_RADIUS, TRUTH_COLOR, TRUTH_LABEL, Text, method_label,
    to_f32,
};
use crate::draw::identity::Identified;
use crate::draw::labels::{PointLabel, place_labels};
use crate::draw::primitives::{sphere, triad};
use crate::draw::sphere_view::{sphere_camera, unit_sphere_backdrop};
use crate::draw::style::{self, Sizes, lighten, with_alpha};
use crate::draw::text::{MIN_TEXT_PX, fit_variant};
use crate::draw::{AXIS_COLORS, Anchor, Camera, DrawList, Rect, Scene3d, TextStyle, Tube, Weight};
use crate::scene::mean::{MeanFrame, MeanScene, Stage};
use crate::so3::average::MeanMethod;
use nalgebra::{Point3, Rotation3};

/// What the 3D panel's top strip says at this frame, in wordings from the fullest to the
/// shortest, and the method under way.
fn stage_caption(scene: &MeanScene, frame: &MeanFrame) -> (Vec<String>, Option<MeanMethod>) {
    let iterations = frame
        .stage
        .method()
        .and_then(|m| Some((m, scene.mean_of(m)?.iterations.as_ref()?, frame.iteration?)));
    match (frame.stage, iterations) {
        (Stage::Direct, _) => (
            vec![
                "Closed-form means of the estimates".into(),
                "Closed-form means".into(),
            ],
            None,
        ),
        (_, Some((method, it, k))) => {
            let name = if method == MeanMethod::Karcher {
                "Karcher"
            } else {
                "Weiszfeld median"
            };
            let step = format_step(it.step_norms.get(k).copied().unwrap_or(0.0));
            let n = it.iterations();
            let short = if method == MeanMethod::Karcher {
                "Karcher"
            } else {
                "Weiszfeld"
            };
            (
                vec![
                    format!("{name} iteration {k}/{n}, ‖r‖ = {step}"),
                    format!("{short} k = {k}/{n}, ‖r‖ = {step}"),
                    format!("{short} k = {k}/{n}"),
                ],
                Some(method),
            )
        }
        _ => (vec!["Every mean, converged".into()], None),
    }
}

/// A step norm in radians, "1.2e-4 rad" style (0 as "0").
fn format_step(v: f64) -> String {
    if v == 0.0 {
        "0 rad".into()
    } else {
        format!("{v:.1e} rad").replace('-', "\u{2212}")
    }
}

/// The frames-at-the-origin panel: samples, truth, the means on screen, iterate paths, labels.
pub(super) fn sphere_panel(
    list: &mut DrawList,
    scene: &MeanScene,
    frame: &MeanFrame,
    rect: Rect,
    s: &Sizes,
    t: &Text,
) {
    let title_h = t.heading + 14.0 * s.scale;
    // Three lines: what the frames and dots are, and the step of the iteration under way.
    let info_h = 3.0 * t.small + 18.0 * s.scale;
    let viewport = style::panel_strips(list, rect, title_h, info_h);
    let (captions, active) = stage_caption(scene, frame);
    let caption_color = active.map_or(style::INK, |m| m.identity().ink());
    let (caption, caption_px) = fit_variant(&captions, t.heading, Weight::Bold, rect.w - 8.0, MIN_TEXT_PX);
    list.overlay.text(
        caption,
        [rect.x + rect.w * 0.5, rect.y + title_h * 0.5],
        TextStyle::bold(caption_px, caption_color).anchored(Anchor::Center),
    );
    let camera = camera_for(&scene.params.truth, viewport.w / viewport.h);
    let mut scene3d = Scene3d::new(viewport, camera);
    scene3d.background = Some(style::PANEL_BACKGROUND);
    unit_sphere_backdrop(&mut scene3d);
    let origin = Point3::origin();

    // Samples: faint frames and their tips.
    for sample in &scene.set.samples {
        let r = to_f32(&sample.rotation);
        if sample.is_outlier {
            let grey = triad(origin, &r, 1.0, SAMPLE_RADIUS, 1.0)
                .into_iter()
                .map(|mut m| {
                    m.color = OUTLIER_COLOR;
                    m
                });
            scene3d.meshes.extend(grey);
        } else {
            scene3d
                .meshes
                .extend(triad(origin, &r, 1.0, SAMPLE_RADIUS, SAMPLE_ALPHA));
        }
        for (axis, axis_color) in AXIS_COLORS.iter().enumerate() {
            let tip = Point3::from(r.column(axis).into_owned());
            let color = if sample.is_outlier {
                OUTLIER_COLOR
            } else {
                with_alpha(lighten(*axis_color, 0.2), 0.85)
            };
            scene3d.meshes.push(sphere(tip, 0.02, color));
        }
    }

    // The truth: long, thin, black.
    let truth = to_f32(&scene.params.truth);
    scene3d
        .meshes
        .extend(triad(origin, &truth, 1.22, 0.011, 1.0).into_iter().map(|mut m| {
            m.color = TRUTH_COLOR;
            m
        }));
    let mut labels = vec![(
        Point3::from(truth.column(0).into_owned() * 1.3),
        TRUTH_LABEL.to_string(),
        TRUTH_COLOR,
    )];

    // The means on screen: bold when current, thin otherwise.
    for mean in &scene.means {
        if !scene.shows(mean.method, frame) {
            continue;
        }
        let identity = mean.method.identity();
        let color = identity.color;
        let (rotation, _) = scene.shown_rotation(mean, frame);
        let r = to_f32(&rotation);
        let bold = match active {
            Some(m) => m == mean.method,
            None => true,
        };
        let (radius, alpha) = if bold { (MEAN_RADIUS, 1.0) } else { (0.008, 0.45) };
        scene3d
            .meshes
            .extend(triad(origin, &r, 1.0, radius, 1.0).into_iter().map(|mut m| {
                m.color = with_alpha(color, alpha);
                m
            }));
        if bold {
            let text = match (active, frame.iteration) {
                (Some(_), Some(k)) => format!("{} k = {k}", method_label(mean.method)),
                _ => method_label(mean.method).to_string(),
            };
            labels.push((
                Point3::from(r.column(0).into_owned() * 1.08),
                text,
                identity.ink(),
            ));
        }
        // The path of the iterates so far, during the method's own stage.
        if let (Some(it), Some(k), true) = (&mean.iterations, frame.iteration, active == Some(mean.method)) {
            for axis in 0..3 {
                let points: Vec<Point3<f32>> = it.iterates[..=k]
                    .iter()
                    .map(|q| Point3::from(to_f32(q).column(axis).into_owned()))
                    .collect();
                for p in &points {
                    scene3d.meshes.push(sphere(*p, 0.014, lighten(color, 0.25)));
                }
                if points.len() >= 2 {
                    scene3d.tubes.push(Tube {
                        points,
                        radius: 0.006,
                        color: lighten(color, 0.25),
                    });
                }
            }
        }
    }
    scene3d.meshes.push(sphere(origin, 0.04, style::INK));
    if let Some(centre) = camera.project(&Point3::origin(), &viewport) {
        let labels = labels
            .into_iter()
            .filter_map(|(p, text, color)| {
                camera
                    .project(&p, &viewport)
                    .map(|anchor| PointLabel { anchor, text, color })
            })
            .collect();
        place_labels(&mut list.overlay, &viewport, centre, labels, t.small);
    }
    list.scenes.push(scene3d);

    let inliers = scene.params.samples - scene.set.outlier_count();
    let outliers = scene.set.outlier_count();
    let lines = [
        if outliers > 0 {
            format!("faint frames: {inliers} estimates, dots: their axis tips; grey: {outliers} outliers")
        } else {
            format!("faint frames: {inliers} estimates, dots: their axis tips")
        },
        "long frame: the truth   bold: the means, by method".to_string(),
    ];
    let formula: Vec<String> = step_formula(active).iter().map(|v| v.to_string()).collect();
    let lines: Vec<Vec<String>> = lines
        .into_iter()
        .map(|l| vec![l])
        .chain((!formula.is_empty()).then_some(formula))
        .collect();
    for (k, variants) in lines.iter().enumerate() {
        // The shortest wording that fits the panel's width, shrunk where none would.
        let (line, size) = fit_variant(variants, t.small, Weight::Regular, rect.w - 8.0, MIN_TEXT_PX);
        let ink = if k == 2 { style::INK } else { style::MUTED_INK };
        list.overlay.text(
            line,
            [
                rect.x + rect.w * 0.5,
                rect.y + rect.h - info_h + 5.0 * s.scale + k as f32 * (t.small + 4.0 * s.scale),
            ],
            TextStyle::regular(size, ink).anchored(Anchor::TopCenter),
        );
    }
}

/// The step the iteration under way takes, as the animation computes it (n samples R_i, the
/// current iterate R): Manton's Karcher step is the mean of the logs, with its 1/n (the slide
/// writes the bare sum, which is n times too long); Weiszfeld's is their weighted mean with
/// weights 1/|v_i|.
/// Each as wordings from the fullest to the shortest; empty outside an iterative stage.
pub fn step_formula(method: Option<MeanMethod>) -> &'static [&'static str] {
    match method {
        Some(MeanMethod::Karcher) => &[
            "Karcher step: r = (1/n) Σ log(R⁻¹Rᵢ),  R ← R exp(r)",
            "Karcher: r = (1/n) Σ log(R⁻¹Rᵢ)",
        ],
        Some(MeanMethod::Median) => &[
            "Weiszfeld step: r = Σ vᵢ/‖vᵢ‖ / Σ 1/‖vᵢ‖,  vᵢ = log(R⁻¹Rᵢ),  R ← R exp(r)",
            "Weiszfeld: r = Σ vᵢ/‖vᵢ‖ / Σ 1/‖vᵢ‖, vᵢ = log(R⁻¹Rᵢ)",
            "r = Σ vᵢ/‖vᵢ‖ / Σ 1/‖vᵢ‖",
        ],
        _ => &[],
    }
}

/// The shared sphere camera, orbited to the view (azimuth every 10 degrees, elevation 10 to
/// 40) in which the truth's three axes look longest: the largest smallest projected length
/// sqrt(1 - (a_i . d)^2) over the axes a_i, d the view direction; ties go to the house view
/// (azimuth 32, elevation 20).
pub fn camera_for(truth: &Rotation3<f64>, aspect: f32) -> Camera {
    let base = sphere_camera(aspect);
    let distance = (base.eye - base.target).norm();
    let r = to_f32(truth);
    let score = |az: f32, el: f32| {
        let d = Camera::orbit_direction(az, el);
        let shortest = (0..3)
            .map(|i| (1.0 - r.column(i).dot(&d).powi(2)).max(0.0).sqrt())
            .fold(f32::INFINITY, f32::min);
        shortest - 1e-4 * ((az - 32.0).abs() + (el - 20.0).abs())
    };
    let mut best = (32.0, 20.0, score(32.0, 20.0));
    for az in (0..36).map(|k| k as f32 * 10.0) {
        for el in [10.0, 20.0, 30.0, 40.0] {
            let sc = score(az, el);
            if sc > best.2 {
                best = (az, el, sc);
            }
        }
    }
    Camera::orbit(base.target, distance, best.0, best.1, base.fov_y_deg)
}
