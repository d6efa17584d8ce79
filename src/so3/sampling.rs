//! Seeded noisy estimates of one rotation, for the averaging animations and tests: Gaussian
//! noise on the tangent space and outliers uniform on SO(3).
//!
//! The same seed gives the same samples on every machine (rand's `StdRng`, seeded with
//! `seed_from_u64`, is a portable ChaCha generator).

use nalgebra::{Quaternion, Rotation3, UnitQuaternion, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, StandardNormal};

use super::maps::exp;
use crate::{Error, Result};

/// One estimate of the true rotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// The estimate.
    pub rotation: Rotation3<f64>,
    /// True for an outlier (drawn uniformly on SO(3), unrelated to the truth).
    pub is_outlier: bool,
}

/// A set of noisy estimates of `truth` and the parameters that made them.
#[derive(Clone, Debug, PartialEq)]
pub struct NoisySamples {
    /// The rotation being estimated.
    pub truth: Rotation3<f64>,
    /// The tangent-space standard deviation sigma per axis, radians.
    pub sigma: f64,
    /// The seed of the generator.
    pub seed: u64,
    /// The estimates, outliers at random positions among them.
    pub samples: Vec<Sample>,
}

impl NoisySamples {
    /// The estimates as plain rotations, in order.
    pub fn rotations(&self) -> Vec<Rotation3<f64>> {
        self.samples.iter().map(|s| s.rotation).collect()
    }

    /// How many estimates are outliers.
    pub fn outlier_count(&self) -> usize {
        self.samples.iter().filter(|s| s.is_outlier).count()
    }
}

/// Draws `count` estimates of `truth`, `outliers` of them uniform on SO(3) and the others
///
/// ```text
/// R_i = R_truth exp(eps_i),   eps_i ~ N(0, sigma^2 I_3)
/// ```
///
/// (noise on the right, in the tangent space at the truth). `sigma` is in radians per axis:
/// the command line's `--noise DEG` is `sigma = DEG * pi / 180`. The noise angle |eps_i| then
/// follows a Maxwell distribution, mean 2 sqrt(2 / pi) sigma ~ 1.6 sigma, RMS sqrt(3) sigma.
/// Outliers are Shoemake's uniform quaternions (see [`uniform_rotation`]); which positions are
/// outliers is drawn from the same generator. Reproducible from `seed`.
///
/// Errors: `count == 0`, `sigma` negative or not finite, `outliers > count`.
pub fn noisy_samples(
    truth: &Rotation3<f64>,
    count: usize,
    sigma: f64,
    outliers: usize,
    seed: u64,
) -> Result<NoisySamples> {
    if count == 0 {
        return Err(Error::input("the number of samples must be at least 1"));
    }
    if !sigma.is_finite() || sigma < 0.0 {
        return Err(Error::input(format!(
            "the noise standard deviation must be a finite number >= 0, got {sigma}"
        )));
    }
    if outliers > count {
        return Err(Error::input(format!(
            "{outliers} outliers requested among {count} samples: use at most {count} outliers"
        )));
    }
    let mut rng = StdRng::seed_from_u64(seed);
    let mut is_outlier = vec![false; count];
    for index in rand::seq::index::sample(&mut rng, count, outliers) {
        is_outlier[index] = true;
    }
    let samples = is_outlier
        .into_iter()
        .map(|is_outlier| {
            let rotation = if is_outlier {
                uniform_rotation(&mut rng)
            } else {
                let eps = Vector3::from_fn(|_, _| {
                    let z: f64 = StandardNormal.sample(&mut rng);
                    sigma * z
                });
                truth * exp(&eps)
            };
            Sample { rotation, is_outlier }
        })
        .collect();
    Ok(NoisySamples {
        truth: *truth,
        sigma,
        seed,
        samples,
    })
}

/// A rotation uniform on SO(3) (Haar measure) by Shoemake's method: for u1, u2, u3 uniform on
/// [0, 1),
///
/// ```text
/// q = (sqrt(1 - u1) sin(2 pi u2), sqrt(1 - u1) cos(2 pi u2), sqrt(u1) sin(2 pi u3), sqrt(u1) cos(2 pi u3))
/// ```
///
/// is uniform on the unit sphere S^3 (K. Shoemake, "Uniform random rotations", Graphics Gems
/// III, 1992), and so its rotation is uniform on SO(3).
pub fn uniform_rotation<R: Rng + ?Sized>(rng: &mut R) -> Rotation3<f64> {
    let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let q = Quaternion::new(
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
        b * (tau * u3).cos(),
    );
    UnitQuaternion::from_quaternion(q).to_rotation_matrix()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::so3::maps::log;
    use nalgebra::Matrix3;

    fn truth() -> Rotation3<f64> {
        exp(&Vector3::new(0.3, -1.0, 0.6))
    }

    #[test]
    fn the_same_seed_gives_the_same_samples_and_another_seed_others() {
        let a = noisy_samples(&truth(), 50, 0.2, 10, 1234).unwrap();
        let b = noisy_samples(&truth(), 50, 0.2, 10, 1234).unwrap();
        let c = noisy_samples(&truth(), 50, 0.2, 10, 1235).unwrap();
        assert_eq!(a, b);
        assert_ne!(a.samples, c.samples);
        assert_eq!(a.outlier_count(), 10);
        assert_eq!(a.rotations().len(), 50);
    }

    #[test]
    fn tangent_noise_has_the_requested_covariance() {
        // eps_i = log(R_truth^T R_i) recovers the noise; E[eps eps^T] = sigma^2 I.
        let (sigma, n) = (0.1, 20_000);
        let set = noisy_samples(&truth(), n, sigma, 0, 99).unwrap();
        let t = set.truth.inverse();
        let cov = set.samples.iter().fold(Matrix3::zeros(), |acc, s| {
            let eps = log(&(t * s.rotation));
            acc + eps * eps.transpose()
        }) / n as f64;
        // Standard error of a variance estimate: sigma^2 sqrt(2 / n) ~ 1e-4 here.
        assert!(
            (cov - Matrix3::identity() * sigma * sigma).abs().max() < 6e-4,
            "{cov}"
        );
    }

    #[test]
    fn zero_noise_gives_the_truth() {
        let set = noisy_samples(&truth(), 5, 0.0, 0, 3).unwrap();
        assert!(set.samples.iter().all(|s| s.rotation == truth() && !s.is_outlier));
    }

    #[test]
    fn outliers_are_uniform_on_so3() {
        // Under the Haar measure E[R] = 0, and the angle has density (1 - cos t) / pi, whose
        // mean is pi / 2 + 2 / pi.
        let n = 20_000;
        let set = noisy_samples(&truth(), n, 0.0, n, 5).unwrap();
        let mean = set
            .samples
            .iter()
            .fold(Matrix3::zeros(), |acc, s| acc + s.rotation.matrix())
            / n as f64;
        assert!(mean.abs().max() < 0.03, "{mean}");
        let mean_angle = set.samples.iter().map(|s| log(&s.rotation).norm()).sum::<f64>() / n as f64;
        let expected = std::f64::consts::FRAC_PI_2 + 2.0 / std::f64::consts::PI;
        assert!((mean_angle - expected).abs() < 0.02, "{mean_angle} vs {expected}");
    }

    #[test]
    fn bad_parameters_are_input_errors() {
        for (count, sigma, outliers, what) in [
            (0, 0.1, 0, "at least 1"),
            (5, -1.0, 0, ">= 0"),
            (5, f64::NAN, 0, "finite"),
            (5, 0.1, 6, "at most 5 outliers"),
        ] {
            let err = noisy_samples(&truth(), count, sigma, outliers, 0).unwrap_err();
            assert_eq!(err.exit_code(), 2);
            assert!(err.to_string().contains(what), "{err}");
        }
    }
}
