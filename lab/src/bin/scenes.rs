//! `make scenes`: writes the sample scenes, CC0, into www/scenes/:
//! - `paper-room.glb`, the paper's room (the default scene) as glTF, its screen marked
//!   `{"video": true}` and its floor `{"mirror": {...}}`;
//! - `showroom.glb`, a room the built-in one cannot describe (lab/src/showroom.rs).
//!
//! `make test` validates every file there with the Khronos validator
//! (tests/scenes/validate.test.js) and reads them back (tests/scene_import.rs).

// Native only: the showroom's images are PNG files the lab encodes natively.
#[cfg(target_arch = "wasm32")]
fn main() {}

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    use std::path::Path;

    use video_reflection::Scene;
    use video_reflection_lab::glb::{from_scene, write_glb};
    use video_reflection_lab::showroom::showroom;

    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("../www/scenes");
    let scenes = [
        ("paper-room.glb", from_scene(&Scene::default())),
        ("showroom.glb", showroom()),
    ];
    if let Err(error) = std::fs::create_dir_all(&out) {
        eprintln!("scenes: could not create {}: {error}", out.display());
        std::process::exit(1);
    }
    for (name, scene) in scenes {
        let path = out.join(name);
        match std::fs::write(&path, write_glb(&scene)) {
            Ok(()) => println!("wrote {}", path.display()),
            Err(error) => {
                eprintln!("scenes: could not write {}: {error}", path.display());
                std::process::exit(1);
            }
        }
    }
}
