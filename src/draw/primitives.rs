//! Builders that place the unit [`Shape`]s: a shape stretched between two points, arrows,
//! frame triads, wire spheres and ground grids. All return plain data.

use super::{AXIS_COLORS, Color, MeshInstance, Shape, Tube};
use nalgebra::{Matrix3, Matrix4, Point3, Rotation3, Unit, Vector3};

/// A rotation taking +z onto the direction of `d` (any non-zero vector), continuous except
/// at d = -z, where it turns about x.
fn z_onto(d: &Vector3<f32>) -> Rotation3<f32> {
    Rotation3::rotation_between(&Vector3::z(), d)
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f32::consts::PI))
}

/// The transform of a unit shape whose local z axis runs from `from` to `to` and whose x and y
/// axes are scaled by `radius`. `None` when the two points coincide.
pub fn along(from: Point3<f32>, to: Point3<f32>, radius: f32) -> Option<Matrix4<f32>> {
    let d = to - from;
    let len = d.norm();
    if len.is_nan() || len <= 1e-9 {
        return None;
    }
    let rot = z_onto(&d);
    let scale = Matrix3::from_diagonal(&Vector3::new(radius, radius, len));
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&(rot.matrix() * scale));
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&from.coords);
    Some(m)
}

/// Like [`along`] but with a given roll: the shape's local x axis points along the component of
/// `side` perpendicular to the segment (used for bones, whose octahedron is not round).
pub fn along_with_side(
    from: Point3<f32>,
    to: Point3<f32>,
    radius: f32,
    side: &Vector3<f32>,
) -> Option<Matrix4<f32>> {
    let d = to - from;
    let len = d.norm();
    if len.is_nan() || len <= 1e-9 {
        return None;
    }
    let z = d / len;
    let x = side - z * side.dot(&z);
    let x = if x.norm() > 1e-6 {
        x.normalize()
    } else {
        z_onto(&d) * Vector3::x()
    };
    let y = z.cross(&x);
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 1>(0, 0).copy_from(&(x * radius));
    m.fixed_view_mut::<3, 1>(0, 1).copy_from(&(y * radius));
    m.fixed_view_mut::<3, 1>(0, 2).copy_from(&(z * len));
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&from.coords);
    Some(m)
}

/// A sphere of `radius` at `center`.
pub fn sphere(center: Point3<f32>, radius: f32, color: Color) -> MeshInstance {
    let m = Matrix4::new_translation(&center.coords) * Matrix4::new_scaling(radius);
    MeshInstance {
        shape: Shape::Sphere,
        transform: m,
        color,
    }
}

/// A cylinder of `radius` from `from` to `to` (nothing when they coincide).
pub fn cylinder(from: Point3<f32>, to: Point3<f32>, radius: f32, color: Color) -> Option<MeshInstance> {
    along(from, to, radius).map(|transform| MeshInstance {
        shape: Shape::Cylinder,
        transform,
        color,
    })
}

/// An arrow from `from` to `to`: a shaft of `radius` and a cone head of radius 2.2 `radius`
/// and length 5 `radius` (shortened for short arrows). Empty when the points coincide.
pub fn arrow(from: Point3<f32>, to: Point3<f32>, radius: f32, color: Color) -> Vec<MeshInstance> {
    let d = to - from;
    let len = d.norm();
    if len.is_nan() || len <= 1e-9 {
        return Vec::new();
    }
    let head_len = (5.0 * radius).min(0.4 * len);
    let neck = to - d * (head_len / len);
    let mut out: Vec<MeshInstance> = cylinder(from, neck, radius, color).into_iter().collect();
    if let Some(transform) = along(neck, to, 2.2 * radius) {
        out.push(MeshInstance {
            shape: Shape::Cone,
            transform,
            color,
        });
    }
    out
}

/// A frame triad: three arrows of `length` along the columns of `rotation` from `origin`,
/// coloured x red, y green, z blue; `alpha` scales their opacity (ghosted frames).
pub fn triad(
    origin: Point3<f32>,
    rotation: &Matrix3<f32>,
    length: f32,
    radius: f32,
    alpha: f32,
) -> Vec<MeshInstance> {
    (0..3)
        .flat_map(|i| {
            let tip = origin + rotation.column(i).into_owned() * length;
            let mut c = AXIS_COLORS[i];
            c[3] *= alpha;
            arrow(origin, tip, radius, c)
        })
        .collect()
}

/// A great or small circle: `n` + 1 points (closed) of the circle of `radius` about `axis`
/// through `center`.
pub fn circle(center: Point3<f32>, axis: &Unit<Vector3<f32>>, radius: f32, n: usize) -> Vec<Point3<f32>> {
    let u = z_onto(axis) * Vector3::x();
    let v = axis.cross(&u);
    (0..=n)
        .map(|k| {
            let t = k as f32 / n as f32 * std::f32::consts::TAU;
            center + (u * t.cos() + v * t.sin()) * radius
        })
        .collect()
}

/// A wire sphere of `radius` at the origin: `parallels` circles of latitude (equator included
/// when odd) and `meridians` half-circles of longitude, as tubes of `tube_radius`.
pub fn wire_sphere(
    radius: f32,
    parallels: usize,
    meridians: usize,
    tube_radius: f32,
    color: Color,
) -> Vec<Tube> {
    let mut tubes = Vec::new();
    for k in 1..=parallels {
        let lat = std::f32::consts::PI * (k as f32 / (parallels + 1) as f32 - 0.5);
        let c = Point3::new(0.0, 0.0, radius * lat.sin());
        tubes.push(Tube {
            points: circle(c, &Vector3::z_axis(), radius * lat.cos(), 96),
            radius: tube_radius,
            color,
        });
    }
    for k in 0..meridians {
        let az = std::f32::consts::PI * k as f32 / meridians as f32;
        let axis = Unit::new_normalize(Vector3::new(-az.sin(), az.cos(), 0.0));
        tubes.push(Tube {
            points: circle(Point3::origin(), &axis, radius, 96),
            radius: tube_radius,
            color,
        });
    }
    tubes
}

/// A square ground grid in the plane z = `z`, centred at the origin, with `cells` cells of
/// `spacing` per side, as tubes of `tube_radius`.
pub fn ground_grid(z: f32, cells: usize, spacing: f32, tube_radius: f32, color: Color) -> Vec<Tube> {
    let half = cells as f32 * spacing / 2.0;
    (0..=cells)
        .flat_map(|k| {
            let s = -half + k as f32 * spacing;
            [
                Tube {
                    points: vec![Point3::new(s, -half, z), Point3::new(s, half, z)],
                    radius: tube_radius,
                    color,
                },
                Tube {
                    points: vec![Point3::new(-half, s, z), Point3::new(half, s, z)],
                    radius: tube_radius,
                    color,
                },
            ]
        })
        .collect()
}

/// A small asymmetric "airplane" whose orientation is unmistakable: a fuselage along the local
/// +x axis with a pointed nose, wings along y, and one tail fin pointing up +z. `rotation` and
/// `origin` place it; `size` is its length.
pub fn oriented_body(
    origin: Point3<f32>,
    rotation: &Matrix3<f32>,
    size: f32,
    color: Color,
) -> Vec<MeshInstance> {
    let place = |local: Matrix4<f32>| {
        let mut world = Matrix4::identity();
        world.fixed_view_mut::<3, 3>(0, 0).copy_from(&(rotation * size));
        world.fixed_view_mut::<3, 1>(0, 3).copy_from(&origin.coords);
        world * local
    };
    let cube = |center: [f32; 3], half: [f32; 3]| {
        Matrix4::new_translation(&Vector3::from(center))
            * Matrix4::new_nonuniform_scaling(&Vector3::from(half))
    };
    let nose =
        along(Point3::new(0.3, 0.0, 0.0), Point3::new(0.5, 0.0, 0.0), 0.07).unwrap_or_else(Matrix4::identity);
    let darker = [color[0] * 0.75, color[1] * 0.75, color[2] * 0.75, color[3]];
    vec![
        MeshInstance {
            shape: Shape::Cube,
            transform: place(cube([-0.05, 0.0, 0.0], [0.35, 0.07, 0.07])),
            color,
        },
        MeshInstance {
            shape: Shape::Cone,
            transform: place(nose),
            color,
        },
        MeshInstance {
            shape: Shape::Cube,
            transform: place(cube([0.05, 0.0, 0.0], [0.1, 0.42, 0.018])),
            color: darker,
        },
        MeshInstance {
            shape: Shape::Cube,
            transform: place(cube([-0.33, 0.0, 0.12], [0.07, 0.015, 0.12])),
            color: darker,
        },
        MeshInstance {
            shape: Shape::Cube,
            transform: place(cube([-0.36, 0.0, 0.0], [0.05, 0.16, 0.012])),
            color: darker,
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn along_maps_the_unit_axis_onto_the_segment() {
        let (a, b) = (Point3::new(1.0, 2.0, 3.0), Point3::new(1.0, 4.0, 3.0));
        let m = along(a, b, 0.5).unwrap();
        let tip = m.transform_point(&Point3::new(0.0, 0.0, 1.0));
        let rim = m.transform_point(&Point3::new(1.0, 0.0, 0.0));
        assert!((tip - b).norm() < 1e-6);
        assert!(((rim - a).norm() - 0.5).abs() < 1e-6);
        assert!(along(a, a, 1.0).is_none());
    }

    #[test]
    fn triad_tips_follow_the_rotation_columns() {
        let r = *Rotation3::from_axis_angle(&Vector3::z_axis(), 0.5).matrix();
        let meshes = triad(Point3::origin(), &r, 1.0, 0.02, 1.0);
        let cones: Vec<_> = meshes.iter().filter(|m| m.shape == Shape::Cone).collect();
        assert_eq!(cones.len(), 3);
        for (i, c) in cones.iter().enumerate() {
            let tip = c.transform.transform_point(&Point3::new(0.0, 0.0, 1.0));
            assert!((tip.coords - r.column(i)).norm() < 1e-5);
            assert_eq!(c.color, AXIS_COLORS[i]);
        }
    }
}
