//! What every golden-image test shares: the renderer on the reference adapter, the adapter
//! record written next to each reference, and the policy that says which tolerance applies.
//!
//! ## Adapter policy
//!
//! The references under `tests/golden/` were rendered on lavapipe (Mesa's Vulkan CPU rasteriser,
//! adapter name "llvmpipe ..."), with the renderer's default antialiasing there (on CPU adapters
//! the edge pass: one sample, the 3D edges at 4x-MSAA coverage); CI installs lavapipe too. So:
//!
//! 1. The tests render on lavapipe whenever it is installed, even on a machine with a GPU, unless
//!    `SO3ANIM_ADAPTER` names another adapter.
//! 2. On the reference adapter family (same name before the version in parentheses, same
//!    backend: `Vulkan: llvmpipe`) the test's own, tight tolerance applies. A different Mesa or
//!    LLVM version is still the reference family; the test prints both records.
//! 3. On any other adapter (a GPU, when lavapipe is missing or `SO3ANIM_ADAPTER` picks one) the
//!    references are not pixel-exact for it: rasterisation rules, MSAA sample positions and
//!    filtering differ. The test says so on stderr and applies [`cross_adapter`], a coarse
//!    tolerance on 8x8-pixel block averages that still fails a wrong picture (a missing panel, a
//!    wrong layout, another frame of the animation) but not antialiasing differences.
//!    `GOLDEN_STRICT=1` applies the tight tolerance on every adapter.
//!
//! No adapter at all is a failure with the renderer's message on what to install: golden tests
//! never skip silently.
//!
//! The cross-adapter path is exercised on one machine with llvmpipe's GL backend:
//! `SO3ANIM_ADAPTER=gl cargo test --test golden_images -- --nocapture`
//! prints the policy line for every reference and passes.

use image::RgbaImage;
use so3anim::draw::DrawList;
use so3anim::output::compare::Tolerance;
use so3anim::output::golden::{check_golden, default_golden_dir, default_out_dir, recorded_adapter};
use so3anim::render::{Renderer, RendererOptions};

/// The substring of the reference adapter's name: lavapipe calls itself "llvmpipe (LLVM ...)".
pub const REFERENCE_ADAPTER: &str = "llvmpipe";
/// Set to anything but empty or `0` to apply each test's tight tolerance on every adapter.
pub const STRICT_ENV: &str = "GOLDEN_STRICT";

/// Which tolerance a golden check uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Policy {
    /// The adapter is the reference one's family: the test's tolerance.
    Reference,
    /// Another adapter: [`cross_adapter`] of the test's tolerance.
    CrossAdapter,
}

/// The coarse tolerance used on an adapter other than the reference one: the images are compared
/// as averages of 8x8-pixel blocks, a block differs beyond a channel delta of 48, and at most
/// 0.1 % of the blocks (3 of a 640x360 frame's 3600) may differ. Block averages absorb
/// antialiasing and rasterisation differences of a pixel or two; an object that moved by a few
/// pixels or vanished still changes whole blocks. Measured on the interp frame
/// (`coarse_policy_still_catches_a_wrong_picture` in tests/golden_images/modes.rs): the same frame from
/// llvmpipe's GL backend (7.4 % of its pixels differ by more than 8; largest block difference 26)
/// and from lavapipe without MSAA (`--msaa 1`, 5.0 %; largest block difference 15) pass it; the
/// next frame of the animation (6 blocks over 48) and the frame with a 3D panel missing (13
/// blocks) fail it.
/// A 0.5 degree change passes it (largest block difference 12): that precision needs the
/// reference adapter.
pub fn cross_adapter(tight: &Tolerance) -> Tolerance {
    Tolerance {
        max_channel_delta: tight.max_channel_delta.max(48),
        max_differing_fraction: tight.max_differing_fraction.max(0.001),
        flip_mean: None,
        block: tight.block.max(8),
    }
}

/// The record of the adapter that rendered, as written next to a reference: first line
/// `BACKEND: NAME` (what the harness compares), then driver and antialiasing
/// ([`so3anim::render::Antialiasing::label`]).
pub fn adapter_description(renderer: &Renderer) -> String {
    let a = renderer.adapter();
    format!(
        "{}: {}\ndriver: {} ({})\nantialiasing: {}\n",
        a.backend,
        a.name,
        a.driver,
        a.driver_info,
        renderer.antialiasing_mode().label()
    )
}

/// The family of a record's first line: `BACKEND: NAME` without the parenthesised version
/// (`Vulkan: llvmpipe (LLVM 15.0.6, 256 bits)` -> `Vulkan: llvmpipe`).
pub fn adapter_family(first_line: &str) -> &str {
    first_line.split(" (").next().unwrap_or(first_line).trim()
}

fn strict_from_env() -> bool {
    std::env::var(STRICT_ENV).is_ok_and(|v| !v.is_empty() && v != "0")
}

/// The policy for a reference recorded as `recorded` (first line) when rendering on `current`.
/// With no record (a reference about to be made) the tight tolerance applies.
pub fn policy(recorded: Option<&str>, current: &str, strict: bool) -> Policy {
    let current = current.lines().next().unwrap_or("");
    match recorded {
        Some(r) if !strict && adapter_family(r) != adapter_family(current) => Policy::CrossAdapter,
        _ => Policy::Reference,
    }
}

/// Opens the renderer the golden tests use: the adapter `SO3ANIM_ADAPTER` names if set, else
/// lavapipe if installed, else the default adapter (then the cross-adapter policy applies).
/// Panics, with the renderer's message on what to install, when there is no adapter at all.
pub fn renderer() -> Renderer {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // Some Mesa GL/EGL paths want a runtime dir; harmless elsewhere.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    let pinned = std::env::var("SO3ANIM_ADAPTER").is_ok_and(|v| !v.trim().is_empty());
    if !pinned {
        let reference = RendererOptions {
            adapter: Some(REFERENCE_ADAPTER.into()),
            msaa: None,
        };
        match Renderer::new(&reference) {
            Ok(r) => return r,
            Err(e) => eprintln!(
                "golden: the reference adapter (lavapipe, \"{REFERENCE_ADAPTER}\") is not available \
                 ({e}); rendering on the default adapter under the cross-adapter policy"
            ),
        }
    }
    Renderer::new(&RendererOptions::default())
        .unwrap_or_else(|e| panic!("no usable graphics adapter, so the golden images cannot be checked: {e}"))
}

/// Renders `list`, failing the test with the renderer's message if it cannot.
pub fn render(renderer: &mut Renderer, list: &DrawList) -> RgbaImage {
    renderer
        .render(list)
        .unwrap_or_else(|e| panic!("rendering failed: {e}"))
}

/// Checks `image` against `tests/golden/NAME.png` under `tight` (or the cross-adapter policy, see
/// the module docs), writing `out/golden/NAME.{actual,diff}.png` on failure; `UPDATE_GOLDEN=1`
/// rewrites the reference and its `NAME.adapter.txt`. Panics with the harness' report on failure.
pub fn check(renderer: &Renderer, name: &str, image: &RgbaImage, tight: &Tolerance) {
    let golden_dir = default_golden_dir();
    let description = adapter_description(renderer);
    let recorded = recorded_adapter(&golden_dir, name);
    let current = description.lines().next().unwrap_or("");
    let (tolerance, policy_note) = match policy(recorded.as_deref(), &description, strict_from_env()) {
        Policy::Reference => (
            *tight,
            format!("policy: reference adapter family, the test's tolerance ({current})"),
        ),
        Policy::CrossAdapter => {
            let coarse = cross_adapter(tight);
            let note = format!(
                "policy: this run uses adapter \"{current}\", but the reference was made on \"{}\"; \
                 cross-adapter policy: coarse tolerance {coarse:?} instead of the test's {tight:?} \
                 ({STRICT_ENV}=1 applies the test's own)",
                recorded.as_deref().unwrap_or("")
            );
            eprintln!("golden {name}: {note}");
            (coarse, note)
        }
    };
    if let Err(e) = check_golden(
        name,
        image,
        &tolerance,
        &golden_dir,
        &default_out_dir(),
        &description,
    ) {
        panic!("{e}\n  {policy_note}");
    }
}

#[test]
fn policy_follows_the_adapter_family() {
    let lavapipe = "Vulkan: llvmpipe (LLVM 15.0.6, 256 bits)";
    let newer = "Vulkan: llvmpipe (LLVM 19.1.7, 256 bits)\ndriver: llvmpipe (Mesa 25)\nmsaa: 4\n";
    assert_eq!(adapter_family(lavapipe), "Vulkan: llvmpipe");
    assert_eq!(policy(Some(lavapipe), newer, false), Policy::Reference);
    assert_eq!(policy(None, "Vulkan: NVIDIA H100", false), Policy::Reference);
    assert_eq!(
        policy(Some(lavapipe), "Vulkan: NVIDIA H100", false),
        Policy::CrossAdapter
    );
    assert_eq!(
        policy(Some(lavapipe), "Gl: llvmpipe (LLVM 15.0.6)", false),
        Policy::CrossAdapter
    );
    assert_eq!(
        policy(Some(lavapipe), "Vulkan: NVIDIA H100", true),
        Policy::Reference
    );
    let coarse = cross_adapter(&Tolerance::default());
    assert!(coarse.max_channel_delta > Tolerance::default().max_channel_delta);
    assert_eq!(coarse.block, 8);
}
