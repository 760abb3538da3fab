//! The example scenes the README shows (examples/scenes/*.rib) render
//! without a warning or a message, at a small size.

use reyes::{render_file, Config};
use ribtools_diag::SourceMap;
use std::path::Path;

#[test]
fn every_example_scene_renders_cleanly() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenes");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("reyes-examples");
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).expect("create the output folder");
    let mut scenes: Vec<_> = std::fs::read_dir(&root)
        .expect("examples/scenes exists")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "rib"))
        .collect();
    scenes.sort();
    assert!(scenes.len() >= 4, "{scenes:?}");
    for scene in &scenes {
        let name = scene.file_stem().unwrap().to_string_lossy().into_owned();
        let config = Config {
            threads: 2,
            output: Some(out.join(format!("{name}.png"))),
            output_dir: Some(out.clone()),
            long_side: Some(96),
            ..Config::default()
        };
        let mut map = SourceMap::new();
        let report = render_file(&mut map, scene, &config)
            .unwrap_or_else(|e| panic!("{}: {e}", scene.display()));
        let mut problems: Vec<String> = report.warnings.iter().map(|w| map.render(w)).collect();
        problems.extend(report.messages.iter().cloned());
        assert!(
            problems.is_empty(),
            "{}:\n{}",
            scene.display(),
            problems.join("\n")
        );
        let last = report.frames.last().expect("a frame");
        assert!(last.micropolygons > 0, "{}", scene.display());
        assert!(out.join(format!("{name}.png")).is_file());
    }
    assert!(
        out.join("shadows.shd").is_file(),
        "the shadow pass wrote its map"
    );
}
