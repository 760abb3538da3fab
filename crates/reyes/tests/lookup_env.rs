//! `$RIBTOOLS_SHADERS` is searched after the scene's search path and before
//! the built-in shaders. In its own test binary, alone, because it sets an
//! environment variable.

use reyes::shaders::{Library, Origin};
use std::path::Path;

#[test]
fn environment_path_comes_after_the_search_path_and_before_builtins() {
    let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join("reyes-lookup-env");
    let _ = std::fs::remove_dir_all(&root);
    let (env_dir, scene_dir) = (root.join("env"), root.join("scene"));
    std::fs::create_dir_all(&env_dir).unwrap();
    std::fs::create_dir_all(&scene_dir).unwrap();
    let sl = |name: &str| format!("surface {name}() {{ Ci = 1; }}\n");
    std::fs::write(env_dir.join("fromenv.sl"), sl("fromenv")).unwrap();
    std::fs::write(env_dir.join("both.sl"), sl("both")).unwrap();
    std::fs::write(scene_dir.join("both.sl"), sl("both")).unwrap();
    std::fs::write(env_dir.join("plastic.sl"), sl("plastic")).unwrap();
    std::env::set_var("RIBTOOLS_SHADERS", &env_dir);
    let lib = Library::new(vec![]);
    std::env::remove_var("RIBTOOLS_SHADERS");

    let search = [scene_dir.display().to_string()];
    let origin = |name: &str| lib.get(name, &search).map(|(_, o)| o);
    assert_eq!(
        origin("fromenv"),
        Some(Origin::Compiled(env_dir.join("fromenv.sl")))
    );
    assert_eq!(
        origin("both"),
        Some(Origin::Compiled(scene_dir.join("both.sl")))
    );
    assert_eq!(
        origin("plastic"),
        Some(Origin::Compiled(env_dir.join("plastic.sl")))
    );
    assert_eq!(origin("matte"), Some(Origin::Builtin));
}
