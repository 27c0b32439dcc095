//! The WGSL modules, compiled into the binary. WGSL has no includes: each module is
//! `shaders/common.wgsl` followed by its own file(s). The files are compiled in without their
//! comments (`build.rs` writes them so into OUT_DIR), each line where it is in the source.

macro_rules! wgsl_module {
    ($($file:literal),+) => {
        concat!(
            include_str!(concat!(env!("OUT_DIR"), "/shaders/common.wgsl")),
            $("\n", include_str!(concat!(env!("OUT_DIR"), "/shaders/", $file))),+
        )
    };
}

/// The scene as it is: solids, screen, floor.
pub const SCENE: &str = wgsl_module!("scene.wgsl");
/// The mirrored scene, drawn by the stencil and texture methods; the scene's stages too.
pub const MIRRORED: &str = wgsl_module!("scene.wgsl", "mirrored.wgsl");
/// The geometric method's reflection polygon (its floor around the polygon is drawn by the
/// scene module's stages, already compiled).
pub const GEOMETRIC: &str = wgsl_module!("geometric.wgsl");

/// The geometric method with mirrored occluders: the scene's and the polygon's stages, and
/// its own for the occluders.
pub const OCCLUDERS: &str = wgsl_module!("scene.wgsl", "geometric.wgsl", "occluders.wgsl");

/// The geometric method evaluated in the floor's own stage (bind group 2: its mapping).
pub const FLOOR_MAPPED: &str = wgsl_module!("scene.wgsl", "floor_mapped.wgsl");

/// The texture method's floor, which samples its reflection target (bind group 2: a module
/// of its own, since the GL backend wants every binding a module declares in the layout).
pub const TEXTURE: &str = wgsl_module!("scene.wgsl", "texture.wgsl");

/// `geometric` on a rough floor: the polygon's vertex layout, the rough screen's uniforms and
/// chain (bind group 2), the two estimates (the lobe sampled, and the screen as an LTC area
/// light), each in a coarse pass and at full resolution over its coarse estimate (bind group
/// 3).
pub const GEOMETRIC_GLOSSY: &str = wgsl_module!(
    "geometric.wgsl",
    "ggx.wgsl",
    "glossy_screen.wgsl",
    "geometric_ltc.wgsl",
    "geometric_glossy.wgsl"
);

/// The texture method on a rough floor: the mirrored scene's stages that also write each
/// point's distance from the floor, and the glossy floor (bind group 2: the reflection target
/// with its levels).
pub const TEXTURE_GLOSSY: &str = wgsl_module!(
    "scene.wgsl",
    "mirrored.wgsl",
    "ggx.wgsl",
    "texture_glossy.wgsl"
);

/// A full-screen pass's vertex stage, then one file of passes that bind nothing of the scene's.
macro_rules! fullscreen_module {
    ($file:literal) => {
        concat!(
            include_str!(concat!(env!("OUT_DIR"), "/shaders/fullscreen.wgsl")),
            "\n",
            include_str!(concat!(env!("OUT_DIR"), "/shaders/", $file))
        )
    };
}

/// The prefiltered video chain's passes, and the mip chains' next levels.
pub const PREFILTER: &str = fullscreen_module!("prefilter.wgsl");

/// The Kawase blur passes of `texture@256-kawase` (drei's blur).
pub const KAWASE: &str = fullscreen_module!("kawase.wgsl");

/// Every module by name, for validation.
pub const ALL: [(&str, &str); 10] = [
    ("scene", SCENE),
    ("mirrored", MIRRORED),
    ("geometric", GEOMETRIC),
    ("texture", TEXTURE),
    ("occluders", OCCLUDERS),
    ("floor_mapped", FLOOR_MAPPED),
    ("geometric_glossy", GEOMETRIC_GLOSSY),
    ("texture_glossy", TEXTURE_GLOSSY),
    ("prefilter", PREFILTER),
    ("kawase", KAWASE),
];
