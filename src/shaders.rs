//! The WGSL modules, compiled into the binary. WGSL has no includes: each module is
//! `shaders/common.wgsl` followed by its own file(s).

macro_rules! wgsl_module {
    ($($file:literal),+) => {
        concat!(include_str!("../shaders/common.wgsl"), $("\n", include_str!(concat!("../shaders/", $file))),+)
    };
}

/// The scene as it is: solids, screen, floor.
pub const SCENE: &str = wgsl_module!("scene.wgsl");
/// The stencil method's mirrored pass; it reuses the scene's stages.
pub const STENCIL: &str = wgsl_module!("scene.wgsl", "stencil.wgsl");
/// The geometric method's reflection polygon.
pub const GEOMETRIC: &str = wgsl_module!("geometric.wgsl");

/// Every module by name, for validation.
pub const ALL: [(&str, &str); 3] = [
    ("scene", SCENE),
    ("stencil", STENCIL),
    ("geometric", GEOMETRIC),
];
