//! What a reflection method is built from and described by: the build context a method's
//! constructor receives, and the types of the registry's entries. Its own module, so that the
//! methods (which build from [`MethodBuild`]) and the registry (which lists them) both import
//! it and neither imports the other.

use super::scene_draw::ScenePipelines;
use super::texture::TexturePipelines;
use super::ReflectionMethod;
use crate::scene::Scene;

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
    /// The texture method's pipelines, built by its first size and shared by the others.
    pub texture_pipelines: &'a std::cell::OnceCell<TexturePipelines>,
}

/// One of several entries that are the same method with another parameter (the texture
/// method at each resolution). The panel shows a family as one choice with a list of its
/// variants; everything else treats each variant as a method of its own.
pub struct Variant {
    /// The name the variants' names start with, before the `@`.
    pub family: &'static str,
    /// The family's label for people (the panel's radio).
    pub family_label: &'static str,
    /// This variant's label within its family (the panel's list).
    pub label: &'static str,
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
    /// Set when the entry is one variant of a family (its name is `family@parameter`).
    pub variant: Option<Variant>,
    /// Whether it draws a rough floor (`floor.roughness`, `floor.fresnel_f0`) as such; the
    /// others draw every floor as a mirror.
    pub rough_floor: bool,
    /// Why it cannot draw a scene, if it cannot: the page, the API and the CLI refuse it
    /// there, saying this, rather than draw a picture that means nothing.
    pub declines: fn(&Scene) -> Option<&'static str>,
    pub(crate) build: fn(&MethodBuild) -> Box<dyn ReflectionMethod>,
}
