//! Golden image of the drawing primitives on one small DrawList (320x180): in a 3D viewport a
//! frame triad, a bone (`Shape::Bone`), spheres and a tube (a helix), with text labels; beside it
//! a plot panel (two series, one dashed, a cursor, a labelled marker, the legend). Compared with
//! tests/golden/primitives_320x180.png; see tests/golden_images/support.rs for the adapter policy and
//! UPDATE_GOLDEN=1.

use crate::support::{self, render, renderer};
use nalgebra::{Point3, Rotation3, Unit, Vector3};
use so3anim::draw::plot::{Marker, Plot, Series};
use so3anim::draw::primitives::{along_with_side, sphere, triad};
use so3anim::draw::style::{self, Sizes};
use so3anim::draw::{Anchor, Camera, DrawList, MeshInstance, Rect, Scene3d, Shape, TextStyle, Tube};
use so3anim::output::compare::Tolerance;

/// A pixel differs when a channel moves by more than 8 (3 % of the range: blending and sRGB
/// rounding between lavapipe builds); at most 0.2 % of the pixels (115 of 57 600, the rims of a few
/// glyphs or thin lines) may differ. Any primitive that moves by a pixel along its whole outline,
/// changes colour or disappears changes far more pixels than that.
const PRIMITIVES_TOLERANCE: Tolerance = Tolerance {
    max_channel_delta: 8,
    max_differing_fraction: 0.002,
    flip_mean: None,
    block: 1,
};

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

/// The 3D half: a triad turned by 40 degrees about (1, 1, 0), a purple bone along (1, 0.6, 0.9)
/// rolled to face +z, a sphere at the bone's tip, a small grey sphere at the origin and a blue
/// helix tube around the z axis.
fn scene(viewport: Rect) -> (Scene3d, Vec<(Point3<f32>, &'static str)>) {
    let camera = Camera::orbit(Point3::new(0.0, 0.0, 0.2), 5.0, 35.0, 22.0, 34.0);
    let mut s = Scene3d::new(viewport, camera);
    s.background = Some(style::PANEL_BACKGROUND);
    let turn = Rotation3::from_axis_angle(
        &Unit::new_normalize(Vector3::new(1.0, 1.0, 0.0)),
        40f32.to_radians(),
    );
    let origin = Point3::origin();
    s.meshes.extend(triad(origin, turn.matrix(), 1.0, 0.035, 1.0));
    let tip = Point3::new(-0.2, -0.9, 0.9);
    let bone = along_with_side(origin, tip, 0.16, &Vector3::z()).expect("distinct points");
    s.meshes.push(MeshInstance {
        shape: Shape::Bone,
        transform: bone,
        color: so3anim::draw::identity::PALETTE[4],
    });
    s.meshes.push(sphere(tip, 0.12, style::BODY));
    s.meshes.push(sphere(origin, 0.07, style::INK));
    let helix: Vec<Point3<f32>> = (0..=120)
        .map(|k| {
            let t = k as f32 / 120.0 * 2.5 * std::f32::consts::TAU;
            Point3::new(0.75 * t.cos(), 0.75 * t.sin(), -0.6 + 0.09 * t)
        })
        .collect();
    s.tubes.push(Tube {
        points: helix,
        radius: 0.025,
        color: so3anim::draw::identity::PALETTE[0],
    });
    let labels = vec![
        (tip + Vector3::new(0.0, 0.0, 0.22), "tip"),
        (origin + turn * Vector3::x() * 1.22, "x"),
    ];
    (s, labels)
}

/// The plot half: sin and a dashed damped cosine over [0, 2 pi], cursor at 2, a marker at the
/// first zero of sin after 0.
fn plot(rect: Rect, scale: f32) -> Plot {
    let xs = (0..=100).map(|k| k as f64 / 100.0 * std::f64::consts::TAU);
    let mut plot = Plot::new(rect, "Two curves");
    plot.scale = scale;
    plot.x_label = "t".into();
    plot.series = vec![
        Series::new(
            "sin t",
            so3anim::draw::identity::PALETTE[0],
            xs.clone().map(|t| [t, t.sin()]).collect(),
        ),
        Series::new(
            "damped",
            so3anim::draw::identity::PALETTE[1],
            xs.map(|t| [t, (-0.3 * t).exp() * t.cos()]).collect(),
        )
        .dashed(),
    ];
    plot.cursor_x = Some(2.0);
    plot.markers.push(Marker {
        at: [std::f64::consts::PI, 0.0],
        color: so3anim::draw::identity::PALETTE[3],
        label: Some("π".into()),
    });
    plot
}

fn primitives_list() -> DrawList {
    let s = Sizes::for_height(HEIGHT);
    let mut list = DrawList::new(WIDTH, HEIGHT, style::BACKGROUND);
    let viewport = Rect::new(4.0, 18.0, 150.0, 158.0);
    let (scene, labels) = scene(viewport);
    for (p, text) in labels {
        let at = scene
            .camera
            .project(&p, &viewport)
            .expect("in front of the camera");
        list.overlay.text(
            text,
            at,
            TextStyle::bold(9.0, style::MUTED_INK).anchored(Anchor::Center),
        );
    }
    list.scenes.push(scene);
    list.overlay.text(
        "Primitives: triad, bone, spheres, tube",
        [4.0, 9.0],
        TextStyle::bold(10.0, style::INK).anchored(Anchor::CenterLeft),
    );
    plot(Rect::new(158.0, 18.0, 158.0, 158.0), s.scale)
        .draw(&mut list.overlay)
        .expect("the plot fits its panel");
    list
}

#[test]
fn primitives() {
    let mut r = renderer();
    let image = render(&mut r, &primitives_list());
    support::check(&r, "primitives_320x180", &image, &PRIMITIVES_TOLERANCE);
}
