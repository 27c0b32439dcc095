use std::fmt;
use std::str::FromStr;

use crate::render::registry::{MethodSpec, PlacedCorners, Variant, METHODS};

/// A way of drawing the floor's reflection, chosen at run time: a name in the registry of
/// methods ([`crate::render::registry::METHODS`]), which says everything else about it. The
/// constants name the methods that code refers to; every method is in [`Method::all`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Method(&'static str);

/// A method asked to draw a scene it declines ([`Method::declines`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("{method} cannot draw this scene: {why}")]
pub struct Declined {
    pub method: Method,
    pub why: &'static str,
}

/// The name given is none of [`Method::all`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown reflection method {:?}: expected one of {}", .0, Method::names().join(", "))]
pub struct UnknownMethod(pub String);

impl Method {
    /// The scene and the floor, no reflection.
    pub const NONE: Method = Method("none");
    /// Kilgard's stencil planar reflection: the whole scene drawn a second time, mirrored.
    pub const STENCIL: Method = Method("stencil");
    /// Lee & Lee: the video frame drawn on the floor polygon where the screen is reflected,
    /// with perspective-exact (projective) texture coordinates.
    pub const GEOMETRIC: Method = Method("geometric");
    /// `geometric`, plus the mirror images of the objects that can hide part of the
    /// reflection, drawn inside its polygon.
    pub const GEOMETRIC_OCCLUDERS: Method = Method("geometric-occluders");
    /// `geometric` evaluated in the floor's fragment stage: the floor drawn once, no polygon.
    pub const GEOMETRIC_FLOOR: Method = Method("geometric-floor");
    /// The paper taken literally: the same polygon with plain (u, v) per vertex, interpolated
    /// affinely, which warps the picture and breaks it along the triangles' diagonal.
    pub const GEOMETRIC_AFFINE: Method = Method("geometric-affine");
    /// The paper's equations (1)-(3) as printed, solved numerically, for the corners, mapped
    /// projectively from those corners: right only for a level camera over a horizontal floor.
    pub const GEOMETRIC_PAPER: Method = Method("geometric-paper");
    /// The engines' render-to-texture reflection, its target the drawing's size; the other
    /// sizes are the other `texture@…` entries of [`Method::all`].
    pub const TEXTURE: Method = Method("texture@1");
    /// `texture@256` with drei's blur on a rough floor (Kawase passes, mixed in by roughness).
    pub const TEXTURE_KAWASE: Method = Method("texture@256-kawase");
    /// `texture@1` with the engines' blur by depth on a rough floor: four lookups a pixel.
    pub const TEXTURE_FOOTPRINT: Method = Method("texture@1-footprint");

    /// Every method, in the registry's order (the order the panel lists them).
    pub fn all() -> impl Iterator<Item = Method> {
        METHODS.iter().map(|spec| Method(spec.name))
    }

    /// Every method's name, in the registry's order.
    pub fn names() -> Vec<&'static str> {
        METHODS.iter().map(|spec| spec.name).collect()
    }

    pub(crate) fn spec(self) -> &'static MethodSpec {
        &METHODS[self.index()]
    }

    /// Position in the registry.
    pub(crate) fn index(self) -> usize {
        METHODS
            .iter()
            .position(|spec| spec.name == self.0)
            .unwrap_or_else(|| panic!("method {:?} is not in the registry", self.0))
    }

    /// The name used everywhere: the URL, the CLI, the API, the benchmark's files.
    pub fn name(self) -> &'static str {
        self.spec().name
    }

    /// A short label for people (the panel, the chart's legend).
    pub fn label(self) -> &'static str {
        self.spec().label
    }

    /// One line on what the method does.
    pub fn description(self) -> &'static str {
        self.spec().description
    }

    /// The method's colour on the benchmark's chart (sRGB).
    pub fn chart_colour(self) -> [u8; 3] {
        self.spec().chart_colour
    }

    /// Whether the benchmark measures it.
    pub fn benchmarked(self) -> bool {
        self.spec().benchmarked
    }

    /// Whether it draws a rough floor as such; the others draw every floor as a mirror.
    pub fn draws_rough_floor(self) -> bool {
        self.spec().rough_floor
    }

    /// Why it cannot draw `scene`, if it cannot (the registry's `declines`); a scene without
    /// a mirror only `none` draws.
    pub fn declines(self, scene: &crate::Scene) -> Option<&'static str> {
        if scene.mirror_absent && self != Method::NONE {
            return Some("the scene has no mirror, so there is no reflection to draw");
        }
        (self.spec().declines)(scene)
    }

    /// `Ok` when it can draw `scene`; else the refusal the API and the CLI give.
    pub fn draws(self, scene: &crate::Scene) -> Result<(), Declined> {
        match self.declines(scene) {
            Some(why) => Err(Declined { method: self, why }),
            None => Ok(()),
        }
    }

    /// The family it is a variant of (`texture` for every `texture@…`), if any.
    pub fn variant(self) -> Option<&'static Variant> {
        self.spec().variant.as_ref()
    }

    /// How the method places the screen's reflected corners.
    pub fn placed_corners(self) -> PlacedCorners {
        self.spec().corners
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = UnknownMethod;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        Self::all()
            .find(|m| m.name() == name)
            .ok_or_else(|| UnknownMethod(name.to_owned()))
    }
}
