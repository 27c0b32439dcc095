//! The one list of reflection methods. Everything that lists methods derives from it: the
//! renderer, the CLI's help and errors, `App.methods()` and the panel, the benchmark's
//! matrix, the chart's legend, the failure table's columns, the names in the `.d.ts` (checked
//! by `tests/registry.rs`).
//!
//! Adding a method: write `src/render/NAME.rs` implementing [`ReflectionMethod`] (and its
//! shader in `shaders/`), declare the module in `src/render/mod.rs`, and add its entry here.

use super::scene_draw::ScenePipelines;
use super::{geometric, none, stencil, ReflectionMethod};
use geometric::{CornerSolver, GeometricReflection, TextureMapping};

/// How a method places the screen's reflected corners (what `render --report` gives).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlacedCorners {
    /// It draws no reflection.
    NoReflection,
    /// Exactly: the closed form, or a mirrored render that lands on it.
    Exact,
    /// By the paper's equations (1)-(3) as printed.
    PrintedEquations,
}

/// What building a method's GPU objects may use.
pub(crate) struct MethodBuild<'a> {
    pub device: &'a wgpu::Device,
    pub pipelines: &'a ScenePipelines,
    pub target_format: wgpu::TextureFormat,
}

/// One entry of the registry.
pub struct MethodSpec {
    /// The name used in the URL, the CLI, the API and the benchmark's files.
    pub name: &'static str,
    /// For people: the panel's radio, the chart's legend.
    pub label: &'static str,
    /// One line on what it does (the panel's tooltip).
    pub description: &'static str,
    /// Its colour on the benchmark's chart (sRGB).
    pub chart_colour: [u8; 3],
    /// Whether the benchmark measures it.
    pub benchmarked: bool,
    pub corners: PlacedCorners,
    pub(crate) build: fn(&MethodBuild) -> Box<dyn ReflectionMethod>,
}

fn geometric(
    build: &MethodBuild,
    corners: CornerSolver,
    mapping: TextureMapping,
) -> Box<dyn ReflectionMethod> {
    Box::new(GeometricReflection::new(build, corners, mapping))
}

/// Every method, in the order the panel lists them.
pub static METHODS: &[MethodSpec] = &[
    MethodSpec {
        name: "none",
        label: "None",
        description: "No reflection: the floor alone",
        chart_colour: [120, 120, 120],
        benchmarked: true,
        corners: PlacedCorners::NoReflection,
        build: |_| Box::new(none::NoReflection),
    },
    MethodSpec {
        name: "stencil",
        label: "Stencil",
        description: "Kilgard's stencil reflection: the whole scene drawn again, mirrored",
        chart_colour: [31, 119, 180],
        benchmarked: true,
        corners: PlacedCorners::Exact,
        build: |b| Box::new(stencil::StencilReflection::new(b)),
    },
    MethodSpec {
        name: "geometric",
        label: "Geometric",
        description: "Lee & Lee: the video frame mapped onto its reflected corners, perspective-correct",
        chart_colour: [214, 39, 40],
        benchmarked: true,
        corners: PlacedCorners::Exact,
        build: |b| geometric(b, CornerSolver::ClosedForm, TextureMapping::Projective),
    },
    MethodSpec {
        name: "geometric-affine",
        label: "Geometric (affine)",
        description: "Lee & Lee as the paper has it: per-corner texture coordinates (affine)",
        chart_colour: [255, 127, 14],
        benchmarked: true,
        corners: PlacedCorners::Exact,
        build: |b| geometric(b, CornerSolver::ClosedForm, TextureMapping::Affine),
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
        build: |b| geometric(b, CornerSolver::PrintedEquations, TextureMapping::Projective),
    },
];
