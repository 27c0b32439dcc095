//! The one list of reflection methods. Everything that lists methods derives from it: the
//! renderer, the CLI's help and errors, `App.methods()` and the panel, the benchmark's
//! matrix, the chart's legend, the failure table's columns, the names in the `.d.ts` (checked
//! by `tests/registry.rs`).
//!
//! Adding a method: write `src/render/NAME.rs` implementing [`ReflectionMethod`] (and its
//! shader in `shaders/`), declare the module in `src/render/mod.rs`, and add its entry here.

pub use super::method_spec::{MethodSpec, PlacedCorners, Variant};

use super::method_spec::MethodBuild;
use super::{floor_mapped, geometric, none, occluders, stencil, texture, ReflectionMethod};
use crate::scene::Scene;
use geometric::{CornerSolver, GeometricReflection, TextureMapping};
use texture::{RoughBlur, TargetSize, TextureReflection};

/// A method that draws any scene: any number of screens and mirrors.
fn draws_any(_: &Scene) -> Option<&'static str> {
    None
}

/// The floor's fragment stage maps the floor alone.
fn draws_one_mirror(scene: &Scene) -> Option<&'static str> {
    scene
        .has_other_mirrors()
        .then_some("it maps the floor alone, and this scene has several mirrors")
}

/// The glossy polygon (a rough floor's) is the first screen's in the floor alone: its blur
/// and its closed form take one screen's plane and corners, one mirror's plane.
fn rough_floor_needs_one_screen(scene: &Scene) -> Option<&'static str> {
    if scene.floor.is_mirror() {
        None
    } else if scene.has_other_screens() {
        Some("on a rough floor it reflects one screen, and this scene has several")
    } else if scene.has_other_mirrors() {
        Some("on a rough floor it draws one mirror, and this scene has several")
    } else {
        None
    }
}

/// The floor's fragment stage maps floor points to one screen's video coordinates.
fn needs_one_screen(scene: &Scene) -> Option<&'static str> {
    if scene.has_other_screens() {
        Some("it maps the floor to one screen's video, and this scene has several")
    } else {
        draws_one_mirror(scene)
    }
}

/// The printed equations take the plane of incidence to be the one the view's up vector
/// spans with the line of sight: only over a mirror that faces up can that be so (and even
/// there only from a level camera, the failure they are kept to show). Over a wall mirror
/// they have no solution, or a wrong one.
fn paper_needs_a_floor(scene: &Scene) -> Option<&'static str> {
    let faces_up = scene.floor.normal.normalize_or_zero().y >= FLOOR_COSINE;
    if !faces_up {
        Some("the paper's equations are for a floor, and this scene's mirror does not face up")
    } else if scene.has_other_mirrors() {
        Some("the paper's equations are for a floor, and this scene has other mirrors")
    } else {
        None
    }
}

/// How near straight up a mirror's normal must be to count as a floor (within 2.6 degrees).
const FLOOR_COSINE: f32 = 0.999;

fn geometric(
    build: &MethodBuild,
    corners: CornerSolver,
    mapping: TextureMapping,
) -> Box<dyn ReflectionMethod> {
    Box::new(GeometricReflection::new(build, corners, mapping))
}

fn texture(build: &MethodBuild, size: TargetSize) -> Box<dyn ReflectionMethod> {
    blurred_texture(build, size, RoughBlur::Lobe)
}

/// The texture method blurring a rough floor by `blur`.
fn blurred_texture(
    build: &MethodBuild,
    size: TargetSize,
    blur: RoughBlur,
) -> Box<dyn ReflectionMethod> {
    Box::new(TextureReflection::new(build, size, blur))
}

const TEXTURE: &str = "texture";
const TEXTURE_LABEL: &str = "Render to texture";

/// Every method, in the order the panel lists them.
pub static METHODS: &[MethodSpec] = &[
    MethodSpec {
        name: "none",
        label: "None",
        description: "No reflection: the floor alone",
        chart_colour: [120, 120, 120],
        benchmarked: true,
        corners: PlacedCorners::NoReflection,
        rough_floor: false,
        declines: draws_any,
        variant: None,
        build: |_| Box::new(none::NoReflection),
    },
    MethodSpec {
        name: "stencil",
        label: "Stencil",
        description: "Kilgard's stencil reflection: the whole scene drawn again, mirrored",
        chart_colour: [31, 119, 180],
        benchmarked: true,
        corners: PlacedCorners::Exact,
        rough_floor: false,
        declines: draws_any,
        variant: None,
        build: |b| Box::new(stencil::StencilReflection::new(b)),
    },
    MethodSpec {
        name: "geometric",
        label: "Geometric",
        description: "Lee & Lee: the video frame mapped onto its reflected corners, perspective-correct",
        chart_colour: [214, 39, 40],
        benchmarked: true,
        corners: PlacedCorners::Exact,
        rough_floor: true,
        declines: rough_floor_needs_one_screen,
        variant: None,
        build: |b| geometric(b, CornerSolver::ClosedForm, TextureMapping::Projective),
    },
    MethodSpec {
        name: "geometric-floor",
        label: "Geometric, in the floor's shader",
        description: "Lee & Lee's reflection evaluated per floor pixel (the corners' map from floor point to video coordinate): the floor drawn once, no polygon over it",
        chart_colour: [188, 189, 34],
        benchmarked: true,
        corners: PlacedCorners::Exact,
        rough_floor: false,
        declines: needs_one_screen,
        variant: None,
        build: |b| Box::new(floor_mapped::FloorMappedReflection::new(b)),
    },
    MethodSpec {
        name: "geometric-affine",
        label: "Geometric (affine)",
        description: "Lee & Lee as the paper has it: per-corner texture coordinates (affine)",
        chart_colour: [255, 127, 14],
        benchmarked: true,
        corners: PlacedCorners::Exact,
        rough_floor: false,
        declines: draws_any,
        variant: None,
        build: |b| geometric(b, CornerSolver::ClosedForm, TextureMapping::Affine),
    },
    MethodSpec {
        name: "geometric-occluders",
        label: "Geometric + occluders",
        description: "Lee & Lee's polygon, plus the mirror images of just the objects that can hide part of it, drawn only inside it",
        chart_colour: [227, 119, 194],
        benchmarked: true,
        corners: PlacedCorners::Exact,
        rough_floor: false,
        declines: draws_any,
        variant: None,
        build: |b| Box::new(occluders::OccluderReflection::new(b)),
    },
    // Not benchmarked: it does the GPU work of `geometric-affine`, and where its corners go
    // wrong is the subject of the failure table (`docs/failure-cases.md`).
    MethodSpec {
        name: "geometric-paper",
        label: "Geometric (paper's equations)",
        description: "Lee & Lee's equations (1)-(3) as printed, solved numerically: right only for a level camera over a level floor",
        chart_colour: [148, 103, 189],
        benchmarked: false,
        corners: PlacedCorners::PrintedEquations,
        rough_floor: false,
        declines: paper_needs_a_floor,
        variant: None,
        build: |b| geometric(b, CornerSolver::PrintedEquations, TextureMapping::Projective),
    },
    // The engines' planar reflector at the resolutions users pick: scales of the drawing
    // size (three.js `ReflectorNode`'s `resolution`, Unreal's `ScreenPercentage`) and the
    // fixed squares of three.js `Reflector` (512) and drei's `MeshReflectorMaterial` (256).
    MethodSpec {
        name: "texture@1",
        label: "Texture, full size",
        description: "Render to texture: the mirrored scene drawn into a target the drawing's size, sampled by the floor (three.js ReflectorNode at resolution 1)",
        chart_colour: [44, 160, 44],
        benchmarked: true,
        corners: PlacedCorners::Exact,
        rough_floor: true,
        declines: draws_any,
        variant: Some(Variant {
            family: TEXTURE,
            family_label: TEXTURE_LABEL,
            label: "full size",
        }),
        build: |b| texture(b, TargetSize::Scale(1.0)),
    },
    MethodSpec {
        name: "texture@0.5",
        label: "Texture, half size",
        description: "Render to texture at half the drawing's width and height (three.js ReflectorNode at resolution 0.5)",
        chart_colour: [60, 190, 110],
        benchmarked: true,
        corners: PlacedCorners::Exact,
        rough_floor: true,
        declines: draws_any,
        variant: Some(Variant {
            family: TEXTURE,
            family_label: TEXTURE_LABEL,
            label: "½ size",
        }),
        build: |b| texture(b, TargetSize::Scale(0.5)),
    },
    MethodSpec {
        name: "texture@0.25",
        label: "Texture, quarter size",
        description: "Render to texture at a quarter of the drawing's width and height",
        chart_colour: [120, 210, 160],
        benchmarked: true,
        corners: PlacedCorners::Exact,
        rough_floor: true,
        declines: draws_any,
        variant: Some(Variant {
            family: TEXTURE,
            family_label: TEXTURE_LABEL,
            label: "¼ size",
        }),
        build: |b| texture(b, TargetSize::Scale(0.25)),
    },
    MethodSpec {
        name: "texture@512",
        label: "Texture, 512×512",
        description: "Render to texture into a 512x512 target, whatever the drawing's size (three.js Reflector's default)",
        chart_colour: [23, 190, 207],
        benchmarked: true,
        corners: PlacedCorners::Exact,
        rough_floor: true,
        declines: draws_any,
        variant: Some(Variant {
            family: TEXTURE,
            family_label: TEXTURE_LABEL,
            label: "512×512",
        }),
        build: |b| texture(b, TargetSize::Square(512)),
    },
    MethodSpec {
        name: "texture@256",
        label: "Texture, 256×256",
        description: "Render to texture into a 256x256 target, whatever the drawing's size (drei MeshReflectorMaterial's default)",
        chart_colour: [140, 86, 75],
        benchmarked: true,
        corners: PlacedCorners::Exact,
        rough_floor: true,
        declines: draws_any,
        variant: Some(Variant {
            family: TEXTURE,
            family_label: TEXTURE_LABEL,
            label: "256×256",
        }),
        build: |b| texture(b, TargetSize::Square(256)),
    },
    // Not benchmarked on the mirror floor, where it is `texture@1`; `bench --glossy`
    // measures it on the rough one.
    MethodSpec {
        name: "texture@1-footprint",
        label: "Texture, full size, lobe footprint",
        description: "Render to texture at the drawing's size; a rough floor reads the reflection's blurred levels four times a pixel, one per quarter of the lobe, each as wide as its quarter at the distance the mirror ray went: engines' blur by depth",
        chart_colour: [0, 110, 70],
        benchmarked: false,
        corners: PlacedCorners::Exact,
        rough_floor: true,
        declines: draws_any,
        variant: Some(Variant {
            family: TEXTURE,
            family_label: TEXTURE_LABEL,
            label: "full size, lobe footprint",
        }),
        build: |b| blurred_texture(b, TargetSize::Scale(1.0), RoughBlur::Footprint),
    },
    // Not benchmarked on the mirror floor, where it is `texture@256`; `bench --glossy`
    // measures it on the rough one.
    MethodSpec {
        name: "texture@256-kawase",
        label: "Texture, 256×256, Kawase blur",
        description: "Render to texture into a 256x256 target; a rough floor blurs it by Kawase passes mixed in by roughness, the same blur near and far (drei MeshReflectorMaterial)",
        chart_colour: [196, 156, 148],
        benchmarked: false,
        corners: PlacedCorners::Exact,
        rough_floor: true,
        declines: draws_any,
        variant: Some(Variant {
            family: TEXTURE,
            family_label: TEXTURE_LABEL,
            label: "256×256, Kawase blur (drei)",
        }),
        build: |b| blurred_texture(b, TargetSize::Square(256), RoughBlur::Kawase),
    },
];
