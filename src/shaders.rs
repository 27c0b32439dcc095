//! The WGSL modules, compiled into the binary. WGSL has no includes: each module is
//! `shaders/common.wgsl` followed by its own file(s).

macro_rules! wgsl_module {
    ($($file:literal),+) => {
        concat!(include_str!("../shaders/common.wgsl"), $("\n", include_str!(concat!("../shaders/", $file))),+)
    };
}

/// The scene as it is: solids, screen, floor.
pub const SCENE: &str = wgsl_module!("scene.wgsl");
/// The stencil method: the scene's stages, and the mirrored scene's.
pub const STENCIL: &str = wgsl_module!("scene.wgsl", "mirrored.wgsl");
/// The geometric method's reflection polygon.
pub const GEOMETRIC: &str = wgsl_module!("geometric.wgsl");

/// The texture method: the mirrored scene's stages, and the floor that samples it.
pub const TEXTURE: &str = wgsl_module!("scene.wgsl", "mirrored.wgsl", "texture.wgsl");

/// Every module by name, for validation.
pub const ALL: [(&str, &str); 4] = [
    ("scene", SCENE),
    ("stencil", STENCIL),
    ("geometric", GEOMETRIC),
    ("texture", TEXTURE),
];
