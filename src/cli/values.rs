//! Parsers of argument values: rotations (ROT), image sizes, method lists. Each returns a
//! checked value or an [`Error::Input`] that says what was wrong and gives an example.

use crate::draw::interp::View;
use crate::so3::direction::direction;
use crate::so3::interp::Method;
use crate::so3::{euler, project, quat};
use crate::{Error, Result};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// Largest ||M^T M - I||_F for which a `matrix:` rotation is accepted as given (then re-orthonormalised).
pub const MATRIX_ORTHOGONALITY_TOLERANCE: f64 = 1e-6;

/// Smallest image side the layouts can draw legibly.
pub const MIN_IMAGE_SIDE: u32 = 64;

/// Largest image side `--size` accepts (the adapter's own limit is checked when it is opened).
pub use crate::draw::fit::MAX_IMAGE_SIDE;

/// Parses `WIDTHxHEIGHT`; each side from [`MIN_IMAGE_SIDE`] to [`MAX_IMAGE_SIDE`].
pub fn parse_size(s: &str) -> Result<(u32, u32)> {
    let bad = || {
        Error::input(format!(
            "--size {s:?}: expected WIDTHxHEIGHT, for example 1280x720"
        ))
    };
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    // Whole numbers of any sign and size parse, so that -64x64 or 99999999999x1 get the range.
    let (w, h): (i128, i128) = (
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    );
    let side = |v: i128| {
        u32::try_from(v)
            .ok()
            .filter(|v| (MIN_IMAGE_SIDE..=MAX_IMAGE_SIDE).contains(v))
            .ok_or_else(|| {
                Error::input(format!(
                    "--size {s}: each side must be from {MIN_IMAGE_SIDE} to {MAX_IMAGE_SIDE} pixels"
                ))
            })
    };
    Ok((side(w)?, side(h)?))
}

/// Parses a comma-separated list of names into values by `parse_one` (which gives its own
/// error for an unknown name), in the order given; a name listed twice is refused with
/// "`flag`: NAME is listed twice", and an empty list with `empty_message`.
pub fn parse_name_list<T: PartialEq>(
    flag: &str,
    s: &str,
    parse_one: impl Fn(&str) -> Result<T>,
    empty_message: &str,
) -> Result<Vec<T>> {
    let mut values: Vec<T> = Vec::new();
    for name in s.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        let value = parse_one(name)?;
        if values.contains(&value) {
            return Err(Error::input(format!("{flag}: {name} is listed twice")));
        }
        values.push(value);
    }
    if values.is_empty() {
        return Err(Error::input(empty_message.to_string()));
    }
    Ok(values)
}

/// Parses a comma-separated list of interpolation method names, rejecting repeats.
pub fn parse_methods(s: &str) -> Result<Vec<Method>> {
    parse_name_list(
        "--methods",
        s,
        |name| {
            name.parse()
                .map_err(|e: Error| Error::input(format!("--methods: {e}")))
        },
        "--methods: give at least one method, e.g. slerp,euler",
    )
}

/// Parses `--views`: a comma-separated list of view names (sphere, ball, quaternion), rejecting
/// unknown names (with the list of views) and repeats.
pub fn parse_views(s: &str) -> Result<Vec<View>> {
    parse_name_list(
        "--views",
        s,
        |name| {
            name.parse()
                .map_err(|e: Error| Error::input(format!("--views: {e}")))
        },
        "--views: give at least one view of sphere, ball, quaternion, e.g. sphere,ball",
    )
}

/// The comma-separated finite numbers of `what` (a flag such as `--target`, or a ROT kind such
/// as `euler`) given as `s`; exactly `n` of them if `n` is given. The errors quote `what`, `s`
/// and `example` (a whole valid value, e.g. `--target 1.2,0.4,0.8`).
pub fn parse_numbers(what: &str, s: &str, n: Option<usize>, example: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if let Some(n) = n
        && parts.len() != n
    {
        return Err(Error::input(format!(
            "{what} {s:?}: expects {n} comma-separated numbers, got {}; for example {example}",
            parts.len()
        )));
    }
    parts
        .iter()
        .map(|p| match p.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(Error::input(format!(
                "{what} {s:?}: {p:?} is not a finite number; for example {example}"
            ))),
        })
        .collect()
}

/// The comma-separated numbers after a ROT prefix, exactly `n` of them, all finite.
fn numbers(kind: &str, body: &str, n: usize, example: &str) -> Result<Vec<f64>> {
    parse_numbers(kind, body, Some(n), example)
}

/// A parsed ROT: the rotation, and the Euler angles exactly as typed when it was given as
/// `euler:A,B,G` (the Euler interpolation blends those, not the canonical triple).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rot {
    pub rotation: Rotation3<f64>,
    /// (A, B, G) in degrees as typed; None for the other forms.
    pub euler_deg: Option<[f64; 3]>,
}

/// Parses a ROT argument (see [`parse_rot`]) to its rotation.
pub fn parse_rotation(s: &str, project: bool) -> Result<Rotation3<f64>> {
    parse_rot(s, project).map(|r| r.rotation)
}

/// Parses a ROT argument (see the crate docs for the forms), keeping typed Euler angles. A
/// `matrix:` must be a rotation within [`MATRIX_ORTHOGONALITY_TOLERANCE`]; with `project` any
/// non-degenerate matrix is replaced by its nearest rotation.
pub fn parse_rot(s: &str, project: bool) -> Result<Rot> {
    let rotation = parse_rotation_form(s, project)?;
    let euler_deg = match s.split_once(':') {
        Some((kind, body)) if kind.trim() == "euler" => {
            let v = numbers("euler", body, 3, "euler:30,45,60")?;
            Some([v[0], v[1], v[2]])
        }
        _ => None,
    };
    Ok(Rot { rotation, euler_deg })
}

fn parse_rotation_form(s: &str, project: bool) -> Result<Rotation3<f64>> {
    let (kind, body) = s.split_once(':').ok_or_else(|| {
        Error::input(format!(
            "{s:?} is not a rotation; use euler:A,B,G (degrees), rotvec:WX,WY,WZ (radians), \
             axis-angle:X,Y,Z,DEG, quat:W,X,Y,Z or matrix:R00,...,R22"
        ))
    })?;
    match kind.trim() {
        "euler" => {
            let v = numbers("euler", body, 3, "euler:30,45,60")?;
            Ok(euler::from_euler_xyz(
                v[0].to_radians(),
                v[1].to_radians(),
                v[2].to_radians(),
            ))
        }
        "rotvec" => {
            let v = numbers("rotvec", body, 3, "rotvec:0,0,1.5708")?;
            crate::so3::checked_exp(&Vector3::new(v[0], v[1], v[2]), "rotvec")
        }
        "axis-angle" => {
            let v = numbers("axis-angle", body, 4, "axis-angle:0,0,1,90")?;
            // Scaled before normalising: an axis of 1e200,0,0 is the x axis (direction's docs).
            let (axis, _) = direction(&Vector3::new(v[0], v[1], v[2])).ok_or_else(|| {
                Error::input("axis-angle: the axis is zero; give a direction, e.g. axis-angle:0,0,1,90")
            })?;
            crate::so3::checked_exp(&(axis.into_inner() * v[3].to_radians()), "axis-angle")
        }
        "quat" => {
            let v = numbers("quat", body, 4, "quat:1,0,0,0")?;
            quat::from_quaternion_wxyz([v[0], v[1], v[2], v[3]])
                .map_err(|e| Error::input(format!("quat: {e}")))
        }
        "matrix" => {
            let v = numbers("matrix", body, 9, "matrix:1,0,0,0,1,0,0,0,1")?;
            let m = Matrix3::from_row_slice(&v);
            let p = project::project_to_so3(&m);
            let err = project::orthogonality_error(&m);
            if p.degenerate {
                return Err(Error::input(format!(
                    "matrix: rank below 2 (singular values {:.3e}, {:.3e}, {:.3e}); no nearest rotation is defined",
                    p.singular_values[0], p.singular_values[1], p.singular_values[2]
                )));
            }
            if !project && (err > MATRIX_ORTHOGONALITY_TOLERANCE || m.determinant() < 0.0) {
                return Err(Error::input(format!(
                    "matrix: not a rotation: ||M^T M - I||_F = {err:.3e} (tolerance {MATRIX_ORTHOGONALITY_TOLERANCE:e}), \
                     det = {:.6}; pass --project to use the nearest rotation",
                    m.determinant()
                )));
            }
            Ok(p.rotation)
        }
        other => Err(Error::input(format!(
            "unknown rotation kind {other:?} in {s:?}; use euler, rotvec, axis-angle, quat or matrix"
        ))),
    }
}

/// The largest |coordinate| of a POSE's translation, world units: beyond it the drawing's
/// single-precision geometry loses the body (and squares overflow long before f64 does).
pub const MAX_POSE_COORDINATE: f64 = 1e6;

/// An example of a good POSE, quoted by every POSE error.
pub const POSE_EXAMPLE: &str = "axis-angle:0,0,1,120@1,0.5,0";

/// Parses a POSE, `ROT@X,Y,Z`: the rotation (any ROT form, see [`parse_rot`]) and the position
/// of the body's origin, each coordinate finite and at most [`MAX_POSE_COORDINATE`] in size.
pub fn parse_pose(s: &str, project: bool) -> Result<Isometry3<f64>> {
    let (rot, position) = s.rsplit_once('@').ok_or_else(|| {
        Error::input(format!(
            "{s:?} is not a pose: give ROT@X,Y,Z, a rotation and the origin's position, for example \
             {POSE_EXAMPLE}"
        ))
    })?;
    let rotation = parse_rotation(rot, project)
        .map_err(|e| Error::input(format!("{e} (a pose is ROT@X,Y,Z, for example {POSE_EXAMPLE})")))?;
    let p = parse_numbers("the position", position, Some(3), POSE_EXAMPLE)
        .map_err(|e| Error::input(format!("{s:?}: {e}")))?;
    if let Some(big) = p.iter().find(|v| v.abs() > MAX_POSE_COORDINATE) {
        return Err(Error::input(format!(
            "{s:?}: the coordinate {big:e} is beyond ±{MAX_POSE_COORDINATE:e}; give the position in \
             smaller units, for example {POSE_EXAMPLE}"
        )));
    }
    Ok(Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        UnitQuaternion::from_rotation_matrix(&rotation),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_too_large_for_exp_are_refused_not_nan() {
        for rot in ["rotvec:1e300,0,0", "axis-angle:1,0,0,1e300"] {
            let err = parse_rotation(rot, false).expect_err(rot);
            assert_eq!(err.exit_code(), 2, "{rot}");
            assert!(err.to_string().contains("modulo a full turn"), "{rot}: {err}");
            assert!(
                err.to_string().len() < 200,
                "{rot}: the message echoes a short number: {err}"
            );
        }
        // Large but representable angles still parse, to a finite rotation.
        let r = parse_rotation("rotvec:1e100,0,0", false).unwrap();
        assert!(r.matrix().iter().all(|v| v.is_finite()));
    }

    #[test]
    fn huge_and_tiny_axes_and_quaternions_are_scaled_before_normalising() {
        let quarter_turn_x = parse_rotation("axis-angle:1,0,0,90", false).unwrap();
        for rot in [
            "axis-angle:1e200,0,0,90",
            "axis-angle:1e-320,0,0,90",
            "quat:1e300,1e300,0,0",
            "quat:2e-300,2e-300,0,0",
            "rotvec:1.5707963267948966,0,0",
        ] {
            let r = parse_rotation(rot, false).unwrap_or_else(|e| panic!("{rot}: {e}"));
            assert!(
                (r.matrix() - quarter_turn_x.matrix()).norm() < 1e-15,
                "{rot}: {r}"
            );
        }
        let zero = parse_rotation("quat:0,0,0,0", false).unwrap_err().to_string();
        assert!(zero.contains("[0, 0, 0, 0] is zero"), "{zero}");
    }
}
