//! Reflection geometry in plain Rust over glam: no GPU types, so every formula here can be
//! tested on its own (see `tests/geometry.rs`).
//!
//! Conventions: right-handed world, y up. A [`Plane`]'s normal points to the side the viewer
//! is meant to be on; signed distances are positive there.

mod camera;
mod clip;
mod frustum;
mod occluders;
mod paper;
mod plane;
mod reflection;
mod visibility;

pub use camera::Camera;
pub use clip::{clip_polygon, Clippable};
pub use frustum::Frustum;
pub use occluders::{Aabb, OccluderVolume};
pub use paper::{
    paper_reflection_corners, paper_reflection_point, paper_reflection_polygon,
    quad_projective_weights, PaperFailure,
};
pub use plane::{Plane, PlaneError, Rect3};
pub use reflection::{
    clip_to_floor, reflection_corners, reflection_point, reflection_polygon, ReflectionPolygon,
    ReflectionVertex, ScreenVertex, CORNER_UVS, MAX_REFLECTION_VERTICES,
};
pub use visibility::front_to_back;
