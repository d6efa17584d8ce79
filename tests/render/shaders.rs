//! Every WGSL file under shaders/ parses and validates with naga (no GPU needed), and the
//! entry points the renderer names exist.

use std::path::Path;

fn validate(path: &Path) -> naga::Module {
    let src = std::fs::read_to_string(path).unwrap();
    let module = naga::front::wgsl::parse_str(&src)
        .unwrap_or_else(|e| panic!("{} does not parse:\n{}", path.display(), e.emit_to_string(&src)));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .unwrap_or_else(|e| {
        panic!(
            "{} does not validate:\n{}",
            path.display(),
            e.emit_to_string(&src)
        )
    });
    module
}

#[test]
fn every_wgsl_file_validates() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "wgsl"))
        .collect();
    files.sort();
    assert!(files.len() >= 2, "expected the shaders in {}", dir.display());
    for f in &files {
        validate(f);
    }
}

#[test]
fn the_entry_points_the_renderer_uses_exist() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let cases = [
        ("scene.wgsl", &["vs_lit", "fs_lit"][..]),
        (
            "overlay.wgsl",
            &["vs_overlay", "fs_solid", "fs_stroke", "fs_text"][..],
        ),
    ];
    for (file, entries) in cases {
        let m = validate(&dir.join(file));
        for e in entries {
            assert!(
                m.entry_points.iter().any(|ep| ep.name == *e),
                "{file} lacks entry point {e}"
            );
        }
    }
}
