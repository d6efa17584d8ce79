//! The grid beside the gimbal: the plots of the angles and of E's singular values against l, the
//! lecture's three triples of one rotation, and the (0, 2 pi) dial.

use super::layout::{Dial, GimbalLayout, dial, dial_info_height, strip_heights};
use super::model::{Detail, LOCK, add_gimbal, gimbal_camera};
use crate::Result;
use crate::draw::identity::Identified;
use crate::draw::plot::{Marker, Plot, Series};
use crate::draw::style::{self, MUTED_INK, Sizes};
use crate::draw::text::{MIN_TEXT_PX, TextStyle, fit_text};
use crate::draw::{AXIS_COLORS, Anchor, DrawList, Rect, Scene3d};
use crate::scene::gimbal::{GimbalFrame, GimbalScene, GimbalState, ONE_ROTATION_TRIPLES, TOPOLOGY_FROM_DEG};
use crate::so3::interp::Method;

/// `text` in `style`, shrunk to the text floor and then cut to fit `max_width`, at `pos`.
pub fn fitted_text(list: &mut DrawList, text: &str, pos: [f32; 2], style: TextStyle, max_width: f32) {
    fitted_choice(list, &[text], pos, style, max_width);
}

/// The first of `choices` (longest first) that fits `max_width` in `style` shrunk at most to the
/// text floor, at `pos`; the last one cut with an ellipsis when none fits.
pub fn fitted_choice(list: &mut DrawList, choices: &[&str], pos: [f32; 2], style: TextStyle, max_width: f32) {
    let fits = |text: &str| fit_text(text, style.size_px, style.weight, max_width, MIN_TEXT_PX);
    let chosen = choices
        .iter()
        .map(|t| (t, fits(t)))
        .find(|(t, (fitted, _))| fitted.as_str() == **t)
        .map(|(_, f)| f)
        .unwrap_or_else(|| fits(choices.last().copied().unwrap_or_default()));
    list.overlay.text(chosen.0, pos, style.sized(chosen.1));
}

/// A plot against l in `rect` (titled when drawn, [`draw_titled`]) with the cursor at the frame's
/// l, at the house scale.
fn lambda_plot(rect: Rect, y_label: &str, frame: &GimbalFrame, s: &Sizes) -> Plot {
    let mut plot = Plot::new(rect, "");
    plot.x_label = "λ".into();
    plot.y_label = y_label.into();
    plot.x_range = Some((0.0, 1.0));
    plot.cursor_x = Some(frame.lambda);
    plot.scale = s.scale;
    plot
}

/// `plot` drawn with the first of `titles` that its layout does not cut.
fn draw_titled(list: &mut DrawList, mut plot: Plot, titles: &[&str]) -> Result<()> {
    for title in titles {
        plot.title = (*title).to_owned();
        let laid = plot.layout()?;
        if laid.title.as_ref().is_none_or(|t| t.text == *title) {
            break;
        }
    }
    plot.draw(&mut list.overlay)?;
    Ok(())
}

/// A panel's title strip: `title` bold and centred in the top `title_h` pixels of `rect`, on the
/// panel background (the overlay covers 3D views: only the strip is filled). Returns `title_h`.
pub fn title_strip(list: &mut DrawList, rect: Rect, titles: &[&str], s: &Sizes) -> f32 {
    let (title_h, _) = strip_heights(s);
    list.overlay.rects.push((
        Rect::new(rect.x, rect.y, rect.w, title_h),
        style::PANEL_BACKGROUND,
    ));
    fitted_choice(
        list,
        titles,
        [rect.x + rect.w * 0.5, rect.y + title_h * 0.5],
        TextStyle::bold(s.heading, style::INK).anchored(Anchor::Center),
        rect.w - 8.0 * s.scale,
    );
    title_h
}

/// The plots of the angles (degrees, as typed, with the lock levels of beta dashed) and of E's
/// singular values, with a cursor at the frame's l.
pub fn draw_plots(
    list: &mut DrawList,
    layout: &GimbalLayout,
    scene: &GimbalScene,
    frame: &GimbalFrame,
) -> Result<()> {
    let s = &layout.sizes;
    let along = |f: &dyn Fn(&crate::scene::gimbal::DenseSample) -> f64| -> Vec<[f64; 2]> {
        scene.dense.iter().map(|d| [d.lambda, f(d)]).collect()
    };
    let names = [
        "α (outer, about x)",
        "β (middle, about y′)",
        "γ (inner, about z″)",
    ];
    let mut angles = lambda_plot(layout.angles, "degrees", frame, s);
    angles.series = (0..3)
        .map(|k| Series::new(names[k], AXIS_COLORS[k], along(&|d| d.euler_deg[k])))
        .collect();
    // The lock levels beta = 90 + 180 k that the path crosses, as one dashed series broken
    // between levels (a non-finite point breaks a curve).
    let betas = scene.dense.iter().map(|d| d.euler_deg[1]);
    let (lo, hi) = betas.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), b| {
        (lo.min(b), hi.max(b))
    });
    let levels: Vec<[f64; 2]> = (((lo - 90.0) / 180.0).ceil() as i64..=((hi - 90.0) / 180.0).floor() as i64)
        .flat_map(|k| {
            let level = 90.0 + 180.0 * k as f64;
            [[f64::NAN, f64::NAN], [0.0, level], [1.0, level]]
        })
        .skip(1)
        .collect();
    if !levels.is_empty() {
        angles
            .series
            .push(Series::new("β at the lock (±90°)", style::with_alpha(LOCK, 0.8), levels).dashed());
    }
    draw_titled(
        list,
        angles,
        &["Euler angles, linear in λ as typed", "Euler angles as typed"],
    )?;

    let mut sigmas = lambda_plot(layout.singular_values, "|ω| per unit |(α̇, β̇, γ̇)|", frame, s);
    let colors = [style::INK, MUTED_INK, LOCK];
    let labels = ["σ₁ = √(1 + |sin β|)", "σ₂ = 1", "σ₃ = |cos β| / σ₁"];
    sigmas.series = (0..3)
        .map(|k| Series::new(labels[k], colors[k], along(&|d| d.singular_values[k])))
        .collect();
    sigmas.markers = scene
        .dense
        .iter()
        .filter(|d| d.singular_values[2] == 0.0 || GimbalState::new(d.euler_deg).locked)
        .map(|d| Marker {
            at: [d.lambda, 0.0],
            color: LOCK,
            label: Some("lock".into()),
        })
        .collect();
    sigmas.y_range = Some((0.0, 2.0));
    draw_titled(
        list,
        sigmas,
        &["Singular values of the Euler-rate map E", "Singular values of E"],
    )
}

/// The lecture's three triples of one rotation, each in a small gimbal: the rings differ, the
/// body does not.
pub fn draw_triples(list: &mut DrawList, rect: Rect, s: &Sizes) {
    let title_h = title_strip(list, rect, &["One rotation, three triples", "One rotation"], s);
    let (_, line_h) = strip_heights(s);
    let caption_h = line_h * 1.2;
    let view_w = rect.w / 3.0;
    // Views about as tall as wide, with their labels under them, centred in the space left.
    let room = rect.h - title_h - caption_h;
    let view_h = (room - line_h).min(view_w * 1.1).max(1.0);
    let top = rect.y + title_h + (room - view_h - line_h) * 0.5;
    let fill = |list: &mut DrawList, y0: f32, y1: f32| {
        list.overlay
            .rects
            .push((Rect::new(rect.x, y0, rect.w, y1 - y0), style::PANEL_BACKGROUND));
    };
    fill(list, rect.y + title_h, top);
    fill(list, top + view_h, rect.y + rect.h);
    let text = TextStyle::regular(s.small, style::INK).anchored(Anchor::TopCenter);
    for (k, triple) in ONE_ROTATION_TRIPLES.iter().enumerate() {
        let viewport = Rect::new(rect.x + k as f32 * view_w, top, view_w, view_h);
        let detail = Detail::SMALL;
        let mut scene = Scene3d::new(viewport, gimbal_camera(viewport.w / viewport.h, detail));
        scene.background = Some(style::PANEL_BACKGROUND);
        add_gimbal(&mut scene, &GimbalState::new(*triple), 0.0, detail);
        list.scenes.push(scene);
        let [a, b, g] = triple.map(|v| v.round() as i64);
        fitted_text(
            list,
            &format!("({a}°, {b}°, {g}°)"),
            [viewport.x + view_w * 0.5, top + view_h],
            text,
            view_w - 2.0,
        );
    }
    fitted_text(
        list,
        "Rx(α) Ry(90°) Rz(γ) = Rx(α + γ) Ry(90°)",
        [rect.x + rect.w * 0.5, rect.y + rect.h - caption_h * 0.5],
        TextStyle::regular(s.small, MUTED_INK).anchored(Anchor::Center),
        rect.w - 8.0 * s.scale,
    );
}

/// The (0, 2 pi) dial: rotations about x, Rx(theta), as a circle with theta = +-180 deg at the
/// top. The linear Euler path from alpha = 170 deg to -170 deg runs 340 deg round through 0 (inner
/// arc); the geodesic between the same rotations runs 20 deg through 180 (outer arc).
pub fn draw_topology(list: &mut DrawList, rect: Rect, frame: &GimbalFrame, s: &Sizes) {
    let title_h = title_strip(
        list,
        rect,
        &["(0, 2π): 340° the long way round", "(0, 2π): 340° for 20°"],
        s,
    );
    list.overlay.rects.push((
        Rect::new(rect.x, rect.y + title_h, rect.w, rect.h - title_h),
        style::PANEL_BACKGROUND,
    ));
    let (_, line_h) = strip_heights(s);
    let info_h = dial_info_height(s);
    let tick = TextStyle::regular(s.small, MUTED_INK);
    let gap = 2.0 * s.scale;
    let Dial {
        center: [cx, cy],
        radius: r,
    } = dial(rect, s);
    // theta measured from the bottom of the dial, counterclockwise on screen: 0 at the bottom,
    // 90 on the right, 180 at the top.
    let at = |theta_deg: f64, radius: f32| {
        let t = theta_deg.to_radians() as f32;
        [cx + radius * t.sin(), cy + radius * t.cos()]
    };
    let arc = |from: f64, to: f64, radius: f32| -> Vec<[f32; 2]> {
        let n = (((to - from).abs() / 3.0).ceil() as usize).max(1);
        (0..=n)
            .map(|k| at(from + (to - from) * k as f64 / n as f64, radius))
            .collect()
    };
    let thin = (1.0 * s.scale).max(1.0);
    list.overlay.line(arc(0.0, 360.0, r), thin, style::GUIDE);
    for (theta, text, anchor) in [
        (0.0, "0°", Anchor::TopCenter),
        (90.0, "90°", Anchor::CenterLeft),
        (180.0, "±180°", Anchor::BottomCenter),
        (-90.0, "−90°", Anchor::CenterRight),
    ] {
        let inner = at(theta, r * 0.93);
        let outer = at(theta, r * 1.07);
        list.overlay.line(vec![inner, outer], thin, MUTED_INK);
        let p = at(theta, r * 1.07 + gap);
        list.overlay.text(text, p, tick.anchored(anchor));
    }
    let euler = Method::Euler.identity();
    let geodesic = Method::Slerp.identity();
    let t = &frame.topology;
    let start = TOPOLOGY_FROM_DEG[0];
    let width = (3.0 * s.scale).max(1.5);
    let (r_euler, r_geo) = (r * 0.78, r);
    // The whole paths faint, the parts travelled so far solid.
    list.overlay.line(
        arc(start, start - 340.0, r_euler),
        width,
        style::with_alpha(euler.color, 0.25),
    );
    list.overlay.line(
        arc(start, start + 20.0, r_geo),
        width,
        style::with_alpha(geodesic.color, 0.25),
    );
    list.overlay
        .line(arc(start, t.euler_alpha_deg, r_euler), width, euler.color);
    list.overlay.line(
        arc(start, start + t.geodesic_turned_deg, r_geo),
        width,
        geodesic.color,
    );
    for (theta, radius, color) in [
        (t.euler_alpha_deg, r_euler, euler.color),
        (start + t.geodesic_turned_deg, r_geo, geodesic.color),
    ] {
        crate::draw::plot::paint::dot(&mut list.overlay, at(theta, radius), 3.2 * width, color);
    }
    let ends = TextStyle::bold(s.small, style::INK);
    // R1 lies right of the top (170 deg), R2 left of it (190 deg): their labels go outwards.
    list.overlay.text(
        "R₁",
        at(start, r_euler - 4.0 * s.scale),
        ends.anchored(Anchor::TopLeft),
    );
    list.overlay.text(
        "R₂",
        at(start + 20.0, r_euler - 4.0 * s.scale),
        ends.anchored(Anchor::TopRight),
    );

    let info_top = rect.y + rect.h - info_h + 2.0 * s.scale;
    let max_w = rect.w - 8.0 * s.scale;
    let turned = |v: f64| degrees(v, 0);
    let lines: [([String; 2], TextStyle); 3] = [
        (
            [
                format!(
                    "Euler α {} → {}: turned {}",
                    degrees(start, 0),
                    degrees(t.euler_alpha_deg, 0),
                    turned(t.euler_turned_deg)
                ),
                format!("Euler: turned {}", turned(t.euler_turned_deg)),
            ],
            TextStyle::regular(s.small, euler.ink()),
        ),
        (
            [
                format!(
                    "geodesic Rx(170°) → Rx(190°): turned {}",
                    turned(t.geodesic_turned_deg)
                ),
                format!("geodesic: turned {}", turned(t.geodesic_turned_deg)),
            ],
            TextStyle::regular(s.small, geodesic.ink()),
        ),
        (
            [
                "R₁ = Rx(170°) and R₂ = Rx(−170°) are 20° apart".to_owned(),
                "R₁, R₂ 20° apart".to_owned(),
            ],
            TextStyle::regular(s.small, MUTED_INK),
        ),
    ];
    for (k, (choices, style)) in lines.iter().enumerate() {
        let choices = choices.each_ref().map(String::as_str);
        fitted_choice(
            list,
            &choices,
            [rect.x + rect.w * 0.5, info_top + k as f32 * line_h],
            style.anchored(Anchor::TopCenter),
            max_w,
        );
    }
}

/// `value` degrees with `decimals` decimals, a true minus sign and no negative zero: "−10°".
pub fn degrees(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    let text = match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_owned(),
        Some(rest) => format!("−{rest}"),
        None => text,
    };
    format!("{text}°")
}
