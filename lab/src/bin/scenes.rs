//! `make scenes`: writes the sample scenes, CC0, into www/scenes/: `paper-room.glb`, the
//! paper's room (the default scene) as glTF, its screen marked `{"video": true}` and its floor
//! `{"mirror": {...}}`. `make test` validates every file there with the Khronos validator
//! (tests/scenes/validate.test.js) and reads it back (tests/scene_import.rs).

use std::path::Path;

use video_reflection::Scene;
use video_reflection_lab::glb::{from_scene, write_glb};

fn main() {
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("../www/scenes");
    let written = std::fs::create_dir_all(&out).and_then(|()| {
        let path = out.join("paper-room.glb");
        std::fs::write(&path, write_glb(&from_scene(&Scene::default())))?;
        Ok(path)
    });
    match written {
        Ok(path) => println!("wrote {}", path.display()),
        Err(error) => {
            eprintln!("scenes: could not write {}: {error}", out.display());
            std::process::exit(1);
        }
    }
}
