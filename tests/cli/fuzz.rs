//! The fuzz harness over the command line: ROT values, number lists, sizes and whole argument
//! vectors of every animation command, with extreme, special and malformed numbers. Nothing
//! panics; a value is either refused with exit code 2 or valid (a rotation is orthonormal with
//! det 1, numbers are finite), and an accepted command runs (data only) to a manifest of finite
//! numbers or an input error, never to the manifest writer's non-finite refusal.

use crate::cli_support::scratch;
use proptest::prelude::*;
use so3anim::cli::values::{parse_numbers, parse_rotation, parse_size};

/// A number as a user might type it: mostly ordinary, sometimes extreme but finite, now and
/// then special (NaN, infinite, overflowing) or malformed.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        24 => (-400.0..400.0f64).prop_map(|v| format!("{v}")),
        4 => (-3i32..4).prop_map(|v| v.to_string()),
        6 => prop::sample::select(vec![
            "1e300", "-1e300", "2e154", "-2e154", "1e154", "1e-320", "5e-324", "-0", "0",
            "1.7976931348623157e308", "1e12", "1e100", "-1e-300",
        ])
        .prop_map(String::from),
        3 => any::<f64>().prop_map(|v| format!("{v:e}")),
        1 => prop::sample::select(vec!["1e400", "nan", "NaN", "inf", "-inf", "infinity"]).prop_map(String::from),
        1 => prop::sample::select(vec!["", " ", "abc", "0x10", "1_0", "--1", "+1", "1e", ".", "1;5", "١"])
            .prop_map(String::from),
        1 => "[-+0-9.eE ]{1,12}",
    ]
}

/// A length in metres: mostly positive and ordinary, else any [`number`].
fn length() -> impl Strategy<Value = String> {
    prop_oneof![6 => (0.05..2.0f64).prop_map(|v| format!("{v}")), 1 => number()]
}

fn list(len: std::ops::Range<usize>) -> impl Strategy<Value = String> {
    prop::collection::vec(number(), len).prop_map(|v| v.join(","))
}

/// A ROT: a kind (known, unknown or missing) and a list of numbers, mostly of the right count.
fn rot() -> impl Strategy<Value = String> {
    let kinds = prop::sample::select(vec![
        ("euler", 3),
        ("rotvec", 3),
        ("axis-angle", 4),
        ("quat", 4),
        ("matrix", 9),
    ]);
    prop_oneof![
        24 => kinds.prop_flat_map(|(kind, n)| {
            prop_oneof![12 => list(n..n + 1), 1 => list(0..11)].prop_map(move |l| format!("{kind}:{l}"))
        }),
        1 => prop_oneof![Just("spin:1,2,3"), Just(":1,2,3"), Just("euler"), Just("EULER:1,2,3")].prop_map(String::from),
        2 => prop::collection::vec(-1.5..1.5f64, 9)
            .prop_map(|m| format!("matrix:{}", m.iter().map(f64::to_string).collect::<Vec<_>>().join(","))),
        1 => "\\PC{0,30}",
    ]
}

fn assert_is_rotation(r: &nalgebra::Rotation3<f64>, text: &str) {
    let m = r.matrix();
    assert!(m.iter().all(|v| v.is_finite()), "{text}: {m}");
    let error = (m.transpose() * m - nalgebra::Matrix3::identity()).norm();
    assert!(
        error < 1e-9 && (m.determinant() - 1.0).abs() < 1e-9,
        "{text}: {m}"
    );
}

fn refused_cleanly(e: &so3anim::Error, text: &str) {
    assert_eq!(e.exit_code(), 2, "{text}: {e}");
    let message = e.to_string();
    assert!(
        !message.is_empty() && message.len() < 600 + text.len(),
        "{text}: {message}"
    );
    assert!(!message.contains("bug"), "{text}: {message}");
}

/// One optional `--flag value` pair.
fn opt(flag: &'static str, value: impl Strategy<Value = String>) -> impl Strategy<Value = Vec<String>> {
    prop::option::of(value).prop_map(move |v| v.map(|v| vec![flag.to_owned(), v]).unwrap_or_default())
}

fn one_of(values: &'static [&'static str]) -> impl Strategy<Value = String> {
    prop::sample::select(values).prop_map(String::from)
}

/// A count: mostly a small valid one.
fn small_count() -> impl Strategy<Value = String> {
    prop_oneof![8 => one_of(&["1", "2", "7", "3"]), 1 => one_of(&["0", "-1", "100001", "abc", "1e3", "3.5", "21"])]
}

/// Mostly one of `good`, now and then one of `bad`.
fn mostly(good: &'static [&'static str], bad: &'static [&'static str]) -> impl Strategy<Value = String> {
    prop_oneof![6 => one_of(good), 1 => one_of(bad)]
}

/// An argument vector of an animation command (without the output options).
fn command() -> impl Strategy<Value = Vec<String>> {
    let flag =
        |f: &'static str| prop::option::of(Just(vec![f.to_owned()])).prop_map(Option::unwrap_or_default);
    let interp = (
        one_of(&["interp", "winding", "metrics"]),
        rot(),
        rot(),
        opt(
            "--methods",
            mostly(
                &["slerp", "slerp,nlerp", "quat-slerp,euler,matrix,axis-angle"],
                &["bogus", "", "slerp,slerp"],
            ),
        ),
        opt("--turns", small_count()),
        opt("--plane", mostly(&["xy", "zx", "yz"], &["ab"])),
        flag("--project"),
        opt("--frames", small_count()),
    )
        .prop_map(|(mode, from, to, methods, turns, plane, project, frames)| {
            let mut args = vec![mode.clone(), "--from".into(), from, "--to".into(), to];
            match mode.as_str() {
                "interp" => args.extend(methods),
                "winding" => args.extend(turns),
                _ => args.extend(plane),
            }
            args.extend(project.into_iter().chain(frames));
            args
        });
    let mean = (
        rot(),
        opt("--samples", mostly(&["1", "5", "40"], &["0", "-5", "5001"])),
        opt("--noise", number()),
        opt("--outliers", mostly(&["0", "1", "2"], &["-1", "41"])),
        opt(
            "--seed",
            mostly(
                &["0", "7", "18446744073709551615"],
                &["-7", "18446744073709551616"],
            ),
        ),
        opt("--sweep", number()),
        opt(
            "--methods",
            mostly(
                &["karcher,median", "markley", "euler,quaternion,matrix"],
                &["median,median"],
            ),
        ),
        opt("--frames", small_count()),
    )
        .prop_map(
            |(truth, samples, noise, outliers, seed, sweep, methods, frames)| {
                let mut args = vec!["mean".to_owned(), "--truth".into(), truth];
                for part in [samples, noise, outliers, seed, sweep, methods, frames] {
                    args.extend(part);
                }
                args
            },
        );
    let ik = (
        opt(
            "--bones",
            prop::collection::vec(length(), 0..5).prop_map(|v| v.join(",")),
        ),
        prop_oneof![
            8 => list(3..4).prop_map(|t| vec!["--target".to_owned(), t]),
            2 => (list(3..4), length(), prop::option::of(mostly(&["3", "12"], &["2", "721", "4.5"])))
                .prop_map(|(c, r, n)| {
                    let n = n.map(|n| format!(",{n}")).unwrap_or_default();
                    vec!["--target-path".to_owned(), format!("circle:{c},{r}{n}")]
                }),
            1 => Just(Vec::new()),
        ],
        opt(
            "--start",
            prop_oneof![
                Just("rest".to_owned()),
                prop::collection::vec(rot(), 1..4).prop_map(|r| r.join("/"))
            ],
        ),
        opt(
            "--solver",
            mostly(&["newton", "all", "dls,ccd", "fabrik,transpose"], &["magic"]),
        ),
        opt("--max-iters", mostly(&["1", "5", "30"], &["0", "-3", "10001"])),
        opt(
            "--tol",
            prop_oneof![3 => one_of(&["1e-9", "1e-3", "0.5"]), 1 => number()],
        ),
        opt("--substeps", mostly(&["0", "2"], &["-1", "31"])),
        opt("--frames", mostly(&["400", "1000"], &["1", "-1", "100001"])),
    )
        .prop_map(|(bones, target, start, solver, iters, tol, substeps, frames)| {
            let mut args = vec!["ik".to_owned()];
            for part in [bones, target, start, solver, iters, tol, substeps, frames] {
                args.extend(part);
            }
            args
        });
    prop_oneof![3 => interp, 1 => mean, 2 => ik]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    #[test]
    fn a_rot_is_refused_or_a_rotation(text in rot(), project in any::<bool>()) {
        match parse_rotation(&text, project) {
            Ok(r) => assert_is_rotation(&r, &text),
            Err(e) => refused_cleanly(&e, &text),
        }
    }

    #[test]
    fn a_number_list_is_refused_or_finite_numbers(text in list(0..8), n in prop::option::of(0..6usize)) {
        match parse_numbers("--target", &text, n, "--target 1,2,3") {
            Ok(v) => {
                prop_assert!(v.iter().all(|x| x.is_finite()), "{} -> {:?}", text, v);
                prop_assert!(n.is_none_or(|n| v.len() == n), "{} -> {:?}", text, v);
            }
            Err(e) => refused_cleanly(&e, &text),
        }
    }

    #[test]
    fn a_size_is_refused_or_in_range(w in number(), h in number(), sep in one_of(&["x", "X", "*", ""])) {
        let text = format!("{w}{sep}{h}");
        match parse_size(&text) {
            Ok((w, h)) => prop_assert!((64..=16384).contains(&w) && (64..=16384).contains(&h)),
            Err(e) => refused_cleanly(&e, &text),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn a_command_is_refused_or_runs_to_a_finite_manifest(args in command()) {
        let dir = scratch("fuzz-command");
        let out = dir.to_string_lossy().into_owned();
        let mut argv = vec!["so3anim".to_owned()];
        argv.extend(args.iter().cloned());
        argv.extend(["--data-only", "--quiet", "--out", &out].map(String::from));
        let text = argv.join(" ");
        let Ok(cli) = <so3anim::cli::Cli as clap::Parser>::try_parse_from(&argv) else {
            return Ok(()); // clap's own refusal (exit 2): an unknown value such as --frames abc
        };
        match cli.into_task() {
            Ok(so3anim::cli::Task::Bench(job)) => panic!("{text}: no bench is generated, got {job:?}"),
            Ok(so3anim::cli::Task::Job(job)) => {
                let shown = format!("{job:?}");
                prop_assert!(!shown.contains("NaN") && !shown.contains("inf"), "{}: {}", text, shown);
                match so3anim::app::run(job) {
                    Ok(()) => {
                        let manifest = std::fs::read_to_string(dir.join("manifest.json")).expect("manifest");
                        prop_assert!(!manifest.contains("NaN"), "{}", text);
                    }
                    Err(e) => refused_cleanly(&e, &text),
                }
            }
            Err(e) => refused_cleanly(&e, &text),
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
