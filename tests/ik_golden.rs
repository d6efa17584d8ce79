//! Golden frames of `so3anim ik` (references in tests/golden/, made on lavapipe): a Newton descent
//! mid-step and the five-solver comparison, small so that they stay cheap to store and compare.
//! `UPDATE_GOLDEN=1 cargo test --test ik_golden` rewrites them.

use nalgebra::Vector3;
use so3anim::chain::{Chain, SolverKind};
use so3anim::draw::ik::draw_frame;
use so3anim::output::compare::Tolerance;
use so3anim::output::golden::{check_golden, default_golden_dir, default_out_dir};
use so3anim::render::{Renderer, RendererOptions};
use so3anim::scene::ik::{Goal, IkScene, IkSetup};

fn renderer() -> Renderer {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    Renderer::new(&RendererOptions::default())
        .unwrap_or_else(|e| panic!("no usable graphics adapter, so golden frames cannot be checked: {e}"))
}

fn scene(solvers: &[SolverKind], substeps: usize) -> IkScene {
    let chain = Chain::new(&[1.0, 0.8, 0.6]).unwrap();
    let start = chain.rest_configuration();
    IkScene::new(IkSetup {
        chain,
        start,
        goal: Goal::Point(Vector3::new(1.2, 0.9, 0.7)),
        solvers: solvers.to_vec(),
        tolerance: 1e-9,
        max_iterations: 40,
        substeps,
        frames: None,
    })
    .unwrap()
}

fn check(name: &str, scene: &IkScene, frame: usize, size: (u32, u32)) {
    let mut r = renderer();
    let adapter = r.adapter().name.clone();
    let list = draw_frame(scene, frame, size.0, size.1).unwrap();
    let image = r.render(&list).unwrap();
    if let Err(e) = check_golden(
        name,
        &image,
        &Tolerance::default(),
        &default_golden_dir(),
        &default_out_dir(),
        &adapter,
    ) {
        panic!("{e}");
    }
}

#[test]
fn newton_mid_step_matches_its_golden_frame() {
    // Frame 5 with 2 substeps: two thirds of the way from iteration 1 to iteration 2.
    check(
        "ik_newton_320x180",
        &scene(&[SolverKind::Newton], 2),
        5,
        (320, 180),
    );
}

#[test]
fn five_solvers_match_their_golden_frame() {
    check("ik_all_480x270", &scene(&SolverKind::ALL, 1), 9, (480, 270));
}
