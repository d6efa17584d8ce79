//! The fuzz harness over chain files and URDF arms: generated files (every field, with extreme,
//! special and wrongly typed values) and arbitrary text never panic, and give either an input
//! error or a chain whose every number, start pose and IK manifest is finite.

use proptest::prelude::*;
use so3anim::chain::SolverKind;
use so3anim::chain::file::parse_chain_toml;
use so3anim::chain::urdf::parse_urdf;
use so3anim::chain::{Chain, Configuration};
use so3anim::scene::ik::{Goal, IkScene, IkSetup};

/// A TOML value where a number is expected: ordinary, extreme, special or of the wrong type.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        24 => (-3.0..3.0f64).prop_map(|v| format!("{v:?}")),
        8 => prop::sample::select(vec![
            "0", "-0.0", "1e300", "-1e300", "2e154", "1e154", "1e-320", "5e-324", "1.7976931348623157e308",
            "1e12", "1.1e12", "inf", "-inf", "nan", "+nan", "3", "-7",
        ])
        .prop_map(String::from),
        3 => any::<f64>().prop_map(|v| if v.is_finite() { format!("{v:?}") } else { "nan".into() }),
        1 => prop::sample::select(vec!["\"1.0\"", "true", "[]", "{}", "[1.0]"]).prop_map(String::from),
    ]
}

fn array(len: std::ops::Range<usize>) -> impl Strategy<Value = String> {
    prop::collection::vec(number(), len).prop_map(|v| format!("[{}]", v.join(", ")))
}

/// A 3-vector, sometimes of the wrong length.
fn vector() -> impl Strategy<Value = String> {
    prop_oneof![6 => array(3..4), 1 => array(0..6)]
}

fn joint() -> impl Strategy<Value = String> {
    prop_oneof![
        2 => Just("\"ball\"".to_owned()),
        3 => vector().prop_map(|a| format!("{{ hinge = {a} }}")),
        1 => Just("\"hinge\"".to_owned()),
    ]
}

fn rotation() -> impl Strategy<Value = String> {
    prop_oneof![3 => vector(), 1 => number()]
}

/// A length: mostly a valid one (so that many files get past the bones), else anything.
fn length() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (0.01..3.0f64).prop_map(|v| format!("{v:?}")),
        1 => prop::sample::select(vec!["1e12", "1.1e12", "1e300", "5e-324", "1e-300"]).prop_map(String::from),
        1 => number(),
    ]
}

/// `n` items of `item`, or (one time in eight) a count off by one, so that the count checks
/// are exercised without most files failing them.
fn about_n<S: Strategy<Value = String> + Clone>(n: usize, item: S) -> impl Strategy<Value = Vec<String>> {
    prop_oneof![7 => Just(n), 1 => Just(n + 1), 1 => Just(n.saturating_sub(1))]
        .prop_flat_map(move |k| prop::collection::vec(item.clone(), k))
}

/// A chain file of 0 to 4 bones with each optional part present or not.
fn chain_file() -> impl Strategy<Value = String> {
    prop_oneof![1 => Just(0usize), 8 => 1..5usize]
        .prop_flat_map(|n| {
            (
                about_n(n, length().boxed()),
                prop::option::of(about_n(n, joint().boxed())),
                prop::option::of(any::<bool>()),
                prop::option::of((vector(), any::<bool>())),
                prop::option::of((
                    prop::option::of(about_n(n, rotation().boxed())),
                    prop::option::of(
                        about_n(n, length().boxed()).prop_map(|l| format!("[{}]", l.join(", "))),
                    ),
                    prop::option::of(vector()),
                )),
            )
        })
        .prop_map(|(bones, joints, extensible, base, start)| {
            let mut text = format!("bones = [{}]\n", bones.join(", "));
            if let Some(j) = joints {
                text += &format!("joints = [{}]\n", j.join(", "));
            }
            if let Some(e) = extensible {
                text += &format!("extensible_bones = {e}\n");
            }
            if let Some((translation, movable)) = base {
                text += &format!("[base]\ntranslation = {translation}\nmovable = {movable}\n");
            }
            if let Some((rotations, lengths, translation)) = start {
                text += "[start]\n";
                if let Some(r) = rotations {
                    text += &format!("rotations = [{}]\n", r.join(", "));
                }
                if let Some(l) = lengths {
                    text += &format!("lengths = {l}\n");
                }
                if let Some(t) = translation {
                    text += &format!("translation = {t}\n");
                }
            }
            text
        })
}

/// A parsed chain's own numbers (bones, axes, mounts, base; joint limits may be infinite by
/// design), its start configuration and pose, and a short IK run's manifest are all finite (or
/// the IK scene refuses the setup with an input error).
fn assert_finite_everywhere(chain: &Chain, start: &Configuration) {
    let shown = format!(
        "{:?} {:?} {:?} {:?} {:?} {start:?}",
        chain.bone_lengths(),
        chain.joints(),
        chain.mounts(),
        chain.bone_directions(),
        chain.base_translation()
    );
    assert!(!shown.contains("NaN") && !shown.contains("inf"), "{shown}");
    let pose = chain
        .forward_kinematics(start)
        .expect("a parsed start pose is valid");
    assert!(pose.end_effector().iter().all(|c| c.is_finite()), "{pose:?}");
    let setup = IkSetup {
        chain: chain.clone(),
        start: start.clone(),
        goal: Goal::Point(nalgebra::Vector3::new(0.5, 0.4, 0.3)),
        solvers: vec![SolverKind::Newton, SolverKind::Fabrik],
        tolerance: 1e-9,
        max_iterations: 8,
        substeps: 1,
        frames: None,
        jacobian: so3anim::chain::JacobianKind::Manifold,
    };
    match IkScene::new(setup) {
        Ok(scene) => so3anim::output::manifest::check_finite(&scene.manifest((640, 360)))
            .expect("the IK manifest of an accepted chain is finite"),
        Err(e) => assert_eq!(e.exit_code(), 2, "{e}"),
    }
}

/// `n` numbers separated by spaces, as URDF attributes hold them (sometimes another count).
fn urdf_triple() -> impl Strategy<Value = String> {
    prop_oneof![8 => Just(3usize), 1 => 0..5usize]
        .prop_flat_map(|n| prop::collection::vec(number(), n))
        .prop_map(|v| v.join(" "))
}

/// One URDF joint between links `l{i}` and `l{i+1}`: a type (mostly one a chain takes), an
/// origin, an axis and limits, each present or not.
fn urdf_joint(i: usize) -> impl Strategy<Value = String> {
    (
        prop_oneof![
            3 => Just("revolute"), 2 => Just("continuous"), 2 => Just("prismatic"), 1 => Just("fixed"),
            1 => Just("floating"), 1 => Just("spinning"),
        ],
        prop::option::of((urdf_triple(), urdf_triple())),
        prop::option::of(urdf_triple()),
        prop::option::of((number(), number())),
    )
        .prop_map(move |(kind, origin, axis, limit)| {
            let mut text = format!(
                "  <joint name=\"j{i}\" type=\"{kind}\">\n    <parent link=\"l{i}\"/>\n    <child link=\"l{}\"/>\n",
                i + 1
            );
            if let Some((xyz, rpy)) = origin {
                text += &format!("    <origin xyz=\"{xyz}\" rpy=\"{rpy}\"/>\n");
            }
            if let Some(axis) = axis {
                text += &format!("    <axis xyz=\"{axis}\"/>\n");
            }
            if let Some((lower, upper)) = limit {
                text += &format!(
                    "    <limit lower=\"{lower}\" upper=\"{upper}\" effort=\"1\" velocity=\"1\"/>\n"
                );
            }
            text + "  </joint>\n"
        })
}

/// A serial URDF robot of 0 to 4 joints.
fn urdf_file() -> impl Strategy<Value = String> {
    (0..5usize)
        .prop_flat_map(|n| (Just(n), (0..n).map(urdf_joint).collect::<Vec<_>>()))
        .prop_map(|(n, joints)| {
            let mut text = String::from("<?xml version=\"1.0\"?>\n<robot name=\"fuzz\">\n");
            for i in 0..=n {
                text += &format!("  <link name=\"l{i}\"/>\n");
            }
            text + &joints.concat() + "</robot>\n"
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn generated_chain_files_give_an_input_error_or_a_finite_chain(text in chain_file()) {
        match parse_chain_toml(&text, "fuzz.toml") {
            Ok(file) => assert_finite_everywhere(&file.chain, &file.start),
            Err(e) => {
                prop_assert_eq!(e.exit_code(), 2);
                prop_assert!(e.to_string().starts_with("fuzz.toml"), "{}", e);
                // Vectors are quoted [x, y, z], not as nalgebra's [[x, y, z]] (TOML's own errors
                // quote the file, which may hold nested arrays).
                prop_assert!(text.contains("[[") || !e.to_string().contains("[["), "{}", e);
            }
        }
    }

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}", bytes in prop::collection::vec(any::<u8>(), 0..64)) {
        for t in [text.clone(), String::from_utf8_lossy(&bytes).into_owned(), format!("bones = [1.0]\n{text}")] {
            if let Ok(file) = parse_chain_toml(&t, "fuzz.toml") {
                assert_finite_everywhere(&file.chain, &file.start);
            }
            if let Ok(arm) = parse_urdf(&t, "fuzz.urdf", None, None) {
                assert_finite_everywhere(&arm.chain, &arm.start);
            }
        }
    }

    #[test]
    fn generated_urdf_arms_give_an_input_error_or_a_finite_chain(text in urdf_file()) {
        match parse_urdf(&text, "fuzz.urdf", None, None) {
            Ok(arm) => assert_finite_everywhere(&arm.chain, &arm.start),
            Err(e) => {
                prop_assert_eq!(e.exit_code(), 2);
                prop_assert!(e.to_string().contains("fuzz.urdf"), "{}", e);
                prop_assert!(text.contains('[') || !e.to_string().contains("[["), "{}", e);
            }
        }
    }
}
