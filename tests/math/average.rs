//! Rotation averaging: every mean against SciPy/numpy references computed from the same samples
//! (scripts/scipy_mean_reference.py), optimality conditions, weights, robustness, errors.

use nalgebra::{Matrix3, Rotation3, Vector3};
use so3anim::so3::average::{
    IterativeOptions, MeanMethod, axis_angle_mean, euler_mean, geodesic_median, karcher_mean, markley_mean,
    matrix_mean, quaternion_mean,
};
use so3anim::so3::metrics::geodesic;
use so3anim::so3::sampling::noisy_samples;
use so3anim::so3::{exp, log};

fn matrix_from_rows(rows: &serde_json::Value) -> Rotation3<f64> {
    let m = Matrix3::from_fn(|i, j| rows[i][j].as_f64().expect("a number"));
    Rotation3::from_matrix_unchecked(m)
}

fn rot(x: f64, y: f64, z: f64) -> Rotation3<f64> {
    exp(&Vector3::new(x, y, z))
}

/// sum_i log(R^T R_i), by the matrix log of so3::maps (not the quaternion route of the means).
fn sum_of_logs(r: &Rotation3<f64>, samples: &[Rotation3<f64>]) -> Vector3<f64> {
    samples.iter().map(|ri| log(&(r.inverse() * ri))).sum()
}

/// sum_i log(R^T R_i) / |log(R^T R_i)|, the negative subgradient of the L1 cost.
fn sum_of_unit_logs(r: &Rotation3<f64>, samples: &[Rotation3<f64>]) -> Vector3<f64> {
    samples
        .iter()
        .map(|ri| log(&(r.inverse() * ri)).normalize())
        .sum()
}

fn median_options() -> IterativeOptions {
    IterativeOptions {
        max_iters: 2000,
        ..IterativeOptions::default()
    }
}

#[test]
fn every_mean_matches_the_scipy_reference() {
    let text = std::fs::read_to_string("tests/data/scipy_mean_reference.json").expect("reference file");
    let doc: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    let cases = doc["cases"].as_array().expect("cases");
    assert_eq!(cases.len(), 4);
    for case in cases {
        let name = case["name"].as_str().expect("name");
        let samples: Vec<_> = case["samples"]
            .as_array()
            .expect("samples")
            .iter()
            .map(matrix_from_rows)
            .collect();
        let weights: Option<Vec<f64>> = case["weights"]
            .as_array()
            .map(|w| w.iter().map(|x| x.as_f64().expect("weight")).collect());
        let weights = weights.as_deref();
        for method in MeanMethod::all() {
            let key = if method == MeanMethod::Markley {
                "markley"
            } else {
                method.name()
            };
            let expected = matrix_from_rows(&case["means"][key]);
            let got = method.mean(&samples, weights, &median_options()).expect("a mean");
            let error = (got.matrix() - expected.matrix()).norm();
            assert!(
                error < 1e-10,
                "{name}/{}: |R - R_scipy|_F = {error:e}",
                method.name()
            );
        }
    }
}

#[test]
fn markley_equals_the_projected_matrix_mean() {
    let set = noisy_samples(&rot(0.5, 2.0, -1.0), 200, 0.6, 20, 7).expect("samples");
    let r = set.rotations();
    let a = markley_mean(&r, None).expect("markley");
    let b = matrix_mean(&r, None).expect("matrix");
    assert!(geodesic(&a, &b) < 1e-12);
}

#[test]
fn karcher_first_order_condition_holds_at_the_result() {
    for (seed, sigma_deg) in [(1, 5.0), (2, 30.0), (3, 45.0)] {
        let set =
            noisy_samples(&rot(-1.0, 0.4, 2.5), 300, f64::to_radians(sigma_deg), 0, seed).expect("samples");
        let r = set.rotations();
        let mean = karcher_mean(&r, None, &IterativeOptions::default()).expect("converges");
        // The unnormalised sum of the lecture, sum_i log(R^T R_i).
        let residual = sum_of_logs(&mean.rotation, &r);
        assert!(
            residual.norm() < 1e-10,
            "sigma {sigma_deg}: |sum log| = {:e}",
            residual.norm()
        );
        assert_eq!(mean.rotation, *mean.iterates.last().expect("iterates"));
        assert_eq!(mean.step_norms.len(), mean.iterates.len());
        assert!(*mean.step_norms.last().expect("steps") < 1e-12);
        // Manton's step is a descent: the cost never rises along the iterates.
        let cost = |x: &Rotation3<f64>| r.iter().map(|ri| geodesic(x, ri).powi(2)).sum::<f64>();
        for pair in mean.iterates.windows(2) {
            assert!(cost(&pair[1]) <= cost(&pair[0]) + 1e-12);
        }
    }
}

#[test]
fn karcher_mean_of_1000_rotations_with_30_degrees_spread_needs_at_most_10_iterations() {
    let set = noisy_samples(&rot(0.4, -0.7, 1.1), 1000, f64::to_radians(30.0), 0, 42).expect("samples");
    let mean = karcher_mean(&set.rotations(), None, &IterativeOptions::default()).expect("converges");
    assert!(mean.iterations() <= 10, "{} iterations", mean.iterations());
}

#[test]
fn karcher_mean_reports_non_convergence_instead_of_capping() {
    let set = noisy_samples(&rot(0.0, 0.0, 0.0), 50, 0.5, 0, 3).expect("samples");
    let options = IterativeOptions {
        tol: 1e-12,
        max_iters: 1,
    };
    let err = karcher_mean(&set.rotations(), None, &options).expect_err("one iteration is not enough");
    assert!(
        err.to_string().contains("did not converge in 1 iterations"),
        "{err}"
    );
}

#[test]
fn median_sum_of_unit_tangent_vectors_vanishes() {
    let set = noisy_samples(&rot(1.0, 1.0, 0.0), 200, 0.3, 40, 11).expect("samples");
    let r = set.rotations();
    let median = geodesic_median(&r, None, &median_options()).expect("converges");
    let residual = sum_of_unit_logs(&median.rotation, &r) / r.len() as f64;
    assert!(
        residual.norm() < 1e-9,
        "|mean unit vector| = {:e}",
        residual.norm()
    );
    // And it is a minimum of the L1 cost: small moves only raise it.
    let cost = |x: &Rotation3<f64>| r.iter().map(|ri| geodesic(x, ri)).sum::<f64>();
    let c0 = cost(&median.rotation);
    for d in [Vector3::x(), Vector3::y(), Vector3::z(), -Vector3::x()] {
        assert!(cost(&(median.rotation * exp(&(d * 1e-4)))) > c0);
    }
}

#[test]
fn median_stops_at_a_sample_carrying_the_majority() {
    // Three copies of A and two others: A is the median (the pull of the others, at most 2, is
    // below A's weight 3), and the iteration must reach it without dividing by zero.
    let a = rot(0.3, 0.0, 0.0);
    let samples = [a, a, a, rot(0.0, 0.2, 0.0), rot(0.0, 0.0, 0.25)];
    let median = geodesic_median(&samples, None, &median_options()).expect("converges");
    assert!(
        geodesic(&median.rotation, &a) < 1e-11,
        "{}",
        geodesic(&median.rotation, &a)
    );
    assert!(median.rotation.matrix().iter().all(|x| x.is_finite()));
}

#[test]
fn median_starting_on_a_sample_that_is_optimal_takes_no_step() {
    // The matrix mean of I, Rx(t), Rx(-t) is exactly I, a sample; the other two pull in opposite
    // directions, so I is optimal at once.
    let samples = [Rotation3::identity(), rot(0.3, 0.0, 0.0), rot(-0.3, 0.0, 0.0)];
    let median = geodesic_median(&samples, None, &IterativeOptions::default()).expect("converges");
    assert_eq!(median.iterations(), 0);
    assert!(geodesic(&median.rotation, &Rotation3::identity()) < 1e-14);
    // The same with pairs about all three axes: seven samples, so the coincident one (I) goes
    // through the four-sample inner loop, not only the one-sample route.
    let mut samples = vec![Rotation3::identity()];
    for (x, y, z) in [(0.3, 0.0, 0.0), (0.0, 0.4, 0.0), (0.0, 0.0, 0.2)] {
        samples.extend([rot(x, y, z), rot(-x, -y, -z)]);
    }
    let median = geodesic_median(&samples, None, &IterativeOptions::default()).expect("converges");
    assert_eq!(median.iterations(), 0);
    assert!(geodesic(&median.rotation, &Rotation3::identity()) < 1e-14);
}

#[test]
fn median_is_more_robust_than_the_mean_with_30_percent_outliers() {
    let truth = rot(0.2, -1.2, 0.7);
    for seed in 0..5 {
        let set = noisy_samples(&truth, 100, f64::to_radians(5.0), 30, seed).expect("samples");
        assert_eq!(set.outlier_count(), 30);
        let r = set.rotations();
        let karcher = karcher_mean(&r, None, &IterativeOptions::default()).expect("karcher");
        let median = geodesic_median(&r, None, &median_options()).expect("median");
        let (e_mean, e_median) = (
            geodesic(&karcher.rotation, &truth),
            geodesic(&median.rotation, &truth),
        );
        assert!(
            e_median < e_mean,
            "seed {seed}: median {e_median} vs mean {e_mean}"
        );
        assert!(
            e_median < f64::to_radians(5.0),
            "seed {seed}: median error {e_median}"
        );
    }
}

#[test]
fn integer_weights_equal_repeated_samples() {
    let base = [
        rot(0.1, 0.2, 0.3),
        rot(-0.4, 0.1, 0.2),
        rot(0.3, -0.5, 0.1),
        rot(0.2, 0.2, -0.6),
    ];
    let weights = [2.0, 1.0, 3.0, 1.0];
    let repeated: Vec<_> = base
        .iter()
        .zip(weights)
        .flat_map(|(r, w)| std::iter::repeat_n(*r, w as usize))
        .collect();
    for method in MeanMethod::all() {
        let weighted = method
            .mean(&base, Some(&weights), &median_options())
            .expect("weighted");
        let plain = method.mean(&repeated, None, &median_options()).expect("repeated");
        assert!(geodesic(&weighted, &plain) < 1e-10, "{}", method.name());
    }
    // A zero weight removes a sample.
    let w0 = [1.0, 1.0, 0.0, 1.0];
    let without: Vec<_> = [base[0], base[1], base[3]].to_vec();
    let a = karcher_mean(&base, Some(&w0), &IterativeOptions::default()).expect("karcher");
    let b = karcher_mean(&without, None, &IterativeOptions::default()).expect("karcher");
    assert!(geodesic(&a.rotation, &b.rotation) < 1e-12);
}

#[test]
fn all_means_agree_for_tight_samples_near_the_identity() {
    // The lecture: near I the Karcher mean is the geometric mean; for close samples, the matrix mean.
    let set = noisy_samples(&rot(0.01, -0.02, 0.015), 50, 1e-3, 0, 5).expect("samples");
    let r = set.rotations();
    let karcher = karcher_mean(&r, None, &IterativeOptions::default())
        .expect("karcher")
        .rotation;
    for method in MeanMethod::all() {
        let m = method.mean(&r, None, &median_options()).expect("mean");
        let tol = if method == MeanMethod::Median { 1e-3 } else { 1e-6 };
        assert!(
            geodesic(&m, &karcher) < tol,
            "{}: {}",
            method.name(),
            geodesic(&m, &karcher)
        );
    }
}

#[test]
fn naive_means_fail_where_the_lecture_says() {
    // Two rotations about z at +-170 degrees: the Karcher mean is the rotation by 180 degrees,
    // the Euler and angle-axis means average the wrapped angles to about the identity.
    let a = rot(0.0, 0.0, f64::to_radians(170.0));
    let b = rot(0.0, 0.0, f64::to_radians(-170.0));
    let half_turn = rot(0.0, 0.0, std::f64::consts::PI);
    let karcher = karcher_mean(&[a, b], None, &IterativeOptions::default())
        .expect("karcher")
        .rotation;
    assert!(geodesic(&karcher, &half_turn) < 1e-12);
    for m in [euler_mean(&[a, b], None), axis_angle_mean(&[a, b], None)] {
        assert!(geodesic(&m.expect("mean"), &Rotation3::identity()) < 1e-12);
    }
    let q = quaternion_mean(&[a, b], None).expect("quaternion");
    assert!(geodesic(&q, &half_turn) < 1e-12);
}

#[test]
fn bad_input_is_an_input_error() {
    let r = [rot(0.1, 0.0, 0.0), rot(0.0, 0.1, 0.0)];
    let opts = IterativeOptions::default();
    for method in MeanMethod::all() {
        for (samples, weights, what) in [
            (&r[..0], None, "zero rotations"),
            (&r[..], Some(&[1.0][..]), "1 weights for 2 samples"),
            (&r[..], Some(&[1.0, -1.0][..]), "must be finite and >= 0"),
            (&r[..], Some(&[0.0, 0.0][..]), "sum to zero"),
            (&r[..], Some(&[1.0, f64::NAN][..]), "must be finite"),
        ] {
            let err = method.mean(samples, weights, &opts).expect_err(what);
            assert_eq!(err.exit_code(), 2);
            assert!(err.to_string().contains(what), "{}: {err}", method.name());
        }
    }
    let bad_tol = IterativeOptions {
        tol: 0.0,
        max_iters: 10,
    };
    assert!(karcher_mean(&r, None, &bad_tol).is_err());
}

#[test]
fn symmetric_samples_make_the_chordal_mean_an_error_not_nan() {
    // I and the half turn about z: M = diag(0, 0, 1) has rank 1, every rotation about z ties.
    let samples = [Rotation3::identity(), rot(0.0, 0.0, std::f64::consts::PI)];
    assert!(
        matrix_mean(&samples, None)
            .expect_err("rank 1")
            .to_string()
            .contains("not unique")
    );
    assert!(
        markley_mean(&samples, None)
            .expect_err("tie")
            .to_string()
            .contains("not unique")
    );
}

#[test]
fn karcher_iterates_start_at_the_matrix_mean() {
    let set = noisy_samples(&rot(2.0, 0.0, 0.5), 40, 0.4, 0, 9).expect("samples");
    let r = set.rotations();
    let mean = karcher_mean(&r, None, &IterativeOptions::default()).expect("karcher");
    let start = matrix_mean(&r, None).expect("matrix");
    assert!(geodesic(&mean.iterates[0], &start) < 1e-14);
    assert!(mean.iterations() >= 1);
    // Each update is R <- R exp(r) with the recorded step length.
    for (k, pair) in mean.iterates.windows(2).enumerate() {
        let step = log(&(pair[0].inverse() * pair[1])).norm();
        assert!((step - mean.step_norms[k]).abs() < 1e-12);
    }
}

/// `cargo test --release --test math -- --ignored karcher_mean_of_1000`: the speed goal of the issue.
#[test]
#[ignore = "timing: run in release with --ignored"]
fn karcher_mean_of_1000_rotations_under_200_microseconds() {
    let report = so3anim::bench::mean::run(1000, 42).expect("bench");
    println!("{report}");
    assert!(report.karcher_iterations <= 10);
    assert!(report.karcher_micros < 200.0, "{report}");
}
