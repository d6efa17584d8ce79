//! Helpers shared by the scene tests (interp, mean, metrics): reading the manifest's rotations,
//! checking where a DrawList's labels are, the averaging tests' parameters.

use nalgebra::{Matrix3, Rotation3};
use so3anim::draw::DrawList;
use so3anim::draw::text::label_box;
use so3anim::scene::mean::DEFAULT_METHODS;
use so3anim::scene::mean::MeanParams;
use so3anim::so3::euler::from_euler_xyz_degrees;

/// The slide sizes every layout must fit (the team's rules): 16:9 small to large, 4:3, square,
/// portrait 9:16 and a small 16:9.
pub const SLIDE_SIZES: [(u32, u32); 7] = [
    (1280, 720),
    (1920, 1080),
    (3840, 2160),
    (1024, 768),
    (1080, 1080),
    (720, 1280),
    (640, 360),
];

/// A rotation as the manifest writes it: a 3x3 matrix as three rows of three numbers.
pub fn rotation_from_rows(rows: &serde_json::Value) -> Rotation3<f64> {
    let v: Vec<f64> = rows
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
        .collect();
    Rotation3::from_matrix_unchecked(Matrix3::from_row_slice(&v))
}

/// Fails when any label's box leaves the image.
pub fn assert_labels_inside(list: &DrawList) {
    for l in &list.overlay.labels {
        let [x0, y0, x1, y1] = label_box(l);
        assert!(
            x0 >= -0.5 && y0 >= -0.5 && x1 <= list.width as f32 + 0.5 && y1 <= list.height as f32 + 0.5,
            "label {:?} at {:?} leaves the {}x{} image",
            l.text,
            [x0, y0, x1, y1],
            list.width,
            list.height
        );
    }
}

/// The averaging tests' parameters: the truth euler:30,-20,45 and every default method, with
/// `samples` estimates of `noise_deg` noise, `outliers` of them outliers, from `seed`.
pub fn mean_params(samples: usize, noise_deg: f64, outliers: usize, seed: u64) -> MeanParams {
    MeanParams {
        truth: from_euler_xyz_degrees(30.0, -20.0, 45.0),
        samples,
        noise_deg,
        outliers,
        seed,
        methods: DEFAULT_METHODS.to_vec(),
    }
}
