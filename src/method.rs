use std::fmt;
use std::str::FromStr;

/// A way of drawing the floor's reflection, chosen at run time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// The scene and the floor, no reflection.
    None,
    /// Kilgard's stencil planar reflection: the whole scene drawn a second time, mirrored.
    Stencil,
    /// Lee & Lee: the video frame drawn on the floor polygon where the screen is reflected,
    /// with perspective-exact (projective) texture coordinates.
    Geometric,
    /// The paper taken literally: the same polygon with plain (u, v) per vertex, interpolated
    /// affinely, which warps the picture and breaks it along the triangles' diagonal.
    GeometricAffine,
    /// The paper's equations (1)-(3) as printed, solved numerically, for the corners, mapped
    /// projectively from those corners: right only for a level camera over a horizontal floor.
    GeometricPaper,
}

/// The name given is none of [`Method::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown reflection method {0:?}: expected one of none, stencil, geometric, geometric-affine, geometric-paper"
)]
pub struct UnknownMethod(pub String);

impl Method {
    /// Every method, in the order the panel lists them.
    pub const ALL: [Method; 5] = [
        Method::None,
        Method::Stencil,
        Method::Geometric,
        Method::GeometricAffine,
        Method::GeometricPaper,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Method::None => "none",
            Method::Stencil => "stencil",
            Method::Geometric => "geometric",
            Method::GeometricAffine => "geometric-affine",
            Method::GeometricPaper => "geometric-paper",
        }
    }

    /// Position in [`Method::ALL`].
    pub(crate) fn index(self) -> usize {
        Self::ALL
            .iter()
            .position(|&m| m == self)
            .expect("every method is listed")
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
        Self::ALL
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| UnknownMethod(name.to_owned()))
    }
}
