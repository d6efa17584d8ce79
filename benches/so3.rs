//! Timings of the rotation core: `cargo bench --bench so3` (release). Prints ns per call for
//! each operation, the best of 7 rounds over 1024 varied inputs; nalgebra's own routines are
//! timed next to ours where they exist. Also prints, for the record, the round-trip error of
//! nalgebra's log near pi, which is why so3::maps::log exists.

use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Instant;

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use so3anim::se3::{self, Se3Tangent};
use so3anim::so3::interp::{Interpolation, Method};
use so3anim::so3::maps::{exp, left_jacobian, log};
use so3anim::so3::{from_euler_xyz, project_to_so3, quat, to_euler_xyz, to_quaternion};

const INPUTS: usize = 1024;

/// A small deterministic generator (splitmix64) so runs are comparable.
struct Numbers(u64);

impl Numbers {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / u64::MAX as f64 * 2.0 - 1.0
    }

    fn rotvec(&mut self) -> Vector3<f64> {
        Vector3::new(self.next(), self.next(), self.next()) * 1.8
    }
}

/// Runs `f` over the inputs in 7 rounds of ~30 ms each and prints the fastest round's ns per
/// call (the minimum is the figure least disturbed by other processes on a shared machine).
fn time<T, R>(name: &str, inputs: &[T], mut f: impl FnMut(&T) -> R) {
    let mut best = f64::INFINITY;
    for _ in 0..7 {
        let mut calls = 0u64;
        let start = Instant::now();
        while start.elapsed().as_secs_f64() < 0.03 {
            for input in inputs {
                black_box(f(black_box(input)));
            }
            calls += inputs.len() as u64;
        }
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / calls as f64);
    }
    println!("{name:<46} {best:>8.1} ns/op");
}

fn main() {
    let mut numbers = Numbers(2026);
    let rotvecs: Vec<Vector3<f64>> = (0..INPUTS).map(|_| numbers.rotvec()).collect();
    let rotations: Vec<Rotation3<f64>> = rotvecs.iter().map(exp).collect();
    let near_pi: Vec<Rotation3<f64>> = rotvecs
        .iter()
        .map(|w| exp(&(w.normalize() * (PI - 1e-7))))
        .collect();
    let angles: Vec<[f64; 3]> = rotvecs.iter().map(|w| [w.x, 0.8 * w.y, w.z]).collect();
    let pairs: Vec<(Rotation3<f64>, Rotation3<f64>, f64)> = rotations
        .iter()
        .zip(rotations.iter().rev())
        .map(|(a, b)| (*a, *b, 0.5 * (numbers.next() + 1.0)))
        .collect();
    let quaternions: Vec<(UnitQuaternion<f64>, UnitQuaternion<f64>, f64)> = pairs
        .iter()
        .map(|(a, b, l)| (to_quaternion(a), to_quaternion(b), *l))
        .collect();
    let noisy: Vec<Matrix3<f64>> = rotations
        .iter()
        .map(|r| r.matrix() + Matrix3::from_fn(|_, _| 0.05 * numbers.next()))
        .collect();
    let slerps: Vec<(Interpolation, f64)> = pairs
        .iter()
        .map(|(a, b, l)| (Interpolation::new(Method::Slerp, *a, *b), *l))
        .collect();
    let tangents: Vec<Se3Tangent> = rotvecs.iter().map(|w| Se3Tangent::new(w.yzx(), *w)).collect();

    println!("so3anim rotation core, {INPUTS} varied inputs per operation");
    time("so3::exp (Rodrigues)", &rotvecs, exp);
    time("nalgebra Rotation3::new (exp)", &rotvecs, |w| Rotation3::new(*w));
    time("so3::log", &rotations, log);
    time("so3::log near pi", &near_pi, log);
    time("nalgebra Rotation3::scaled_axis (log)", &rotations, |r| {
        r.scaled_axis()
    });
    time("so3::maps::left_jacobian", &rotvecs, left_jacobian);
    time("so3::euler::from_euler_xyz", &angles, |a| {
        from_euler_xyz(a[0], a[1], a[2])
    });
    time("so3::euler::to_euler_xyz", &rotations, to_euler_xyz);
    time("so3::quat::to_quaternion", &rotations, to_quaternion);
    time("nalgebra UnitQuaternion::from_rotation_matrix", &rotations, |r| {
        UnitQuaternion::from_rotation_matrix(r)
    });
    time("Interpolation::new(Slerp)", &pairs, |(a, b, _)| {
        Interpolation::new(Method::Slerp, *a, *b)
    });
    time("Interpolation::at (Slerp, precomputed)", &slerps, |(s, l)| {
        s.at(*l)
    });
    time(
        "slerp from scratch R1 exp(l log(R1^T R2))",
        &pairs,
        |(a, b, l)| a * exp(&(log(&(a.inverse() * b)) * *l)),
    );
    time("so3::quat::quaternion_slerp", &quaternions, |(a, b, l)| {
        quat::quaternion_slerp(a, b, *l)
    });
    time("nalgebra UnitQuaternion::slerp", &quaternions, |(a, b, l)| {
        a.slerp(&quat::aligned_to(b, a), *l)
    });
    time("so3::quat::quaternion_nlerp", &quaternions, |(a, b, l)| {
        quat::quaternion_nlerp(a, b, *l)
    });
    time("so3::project::project_to_so3 (SVD)", &noisy, project_to_so3);
    time("se3::exp (true exponential)", &tangents, se3::exp);

    // Accuracy near pi, for the record: max |log(exp(w)) - w| over the near-pi inputs.
    let worst = |f: &dyn Fn(&Rotation3<f64>) -> Vector3<f64>| {
        rotvecs
            .iter()
            .map(|w| {
                let w = w.normalize() * (PI - 1e-7);
                (f(&exp(&w)) - w).norm()
            })
            .fold(0.0, f64::max)
    };
    println!(
        "round trip at |w| = pi - 1e-7: so3::log error {:.1e}, nalgebra scaled_axis error {:.1e}",
        worst(&|r| log(r)),
        worst(&|r| r.scaled_axis())
    );
}
