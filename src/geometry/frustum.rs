//! What a view can see, for culling: the frustum of a clip-from-world matrix as six
//! half-spaces in world space (Gribb and Hartmann's planes, for wgpu's clip space, where
//! -w <= x, y <= w and 0 <= z <= w), tested against objects' bounding boxes. Applied to the
//! mirrored view's matrix (clip from world times the mirror), the half-spaces bound what the
//! mirror shows in the unmirrored world: an object's own box is tested, never its mirror's.

use glam::{Mat4, Vec3};

use super::occluders::{Aabb, HalfSpace};
use super::Plane;

/// A box is culled only when it lies this far (world units) outside a half-space: single
/// precision on the planes, at the render origin's scale, is far finer.
const TOLERANCE: f32 = 1e-3;

#[derive(Debug, Clone, PartialEq)]
pub struct Frustum {
    half_spaces: Vec<HalfSpace>,
}

impl Frustum {
    /// The frustum of `clip_from_world`.
    pub fn from_clip(clip_from_world: Mat4) -> Self {
        let row = |i: usize| clip_from_world.row(i);
        let (x, y, z, w) = (row(0), row(1), row(2), row(3));
        let half_spaces = [w + x, w - x, w + y, w - y, z, w - z]
            .into_iter()
            .map(|p| HalfSpace {
                normal: Vec3::new(p.x, p.y, p.z),
                offset: p.w,
            })
            .collect();
        Self { half_spaces }
    }

    /// Also cut at `plane`, keeping its front: the mirrored passes cut away what is below the
    /// floor.
    pub fn in_front_of(mut self, plane: &Plane) -> Self {
        let normal = plane.normal();
        self.half_spaces.push(HalfSpace {
            normal,
            offset: -normal.dot(plane.point()),
        });
        self
    }

    /// Whether anything inside `bounds` may be seen: false only when the box lies wholly
    /// outside one of the half-spaces.
    pub fn may_hold(&self, bounds: &Aabb) -> bool {
        !self
            .half_spaces
            .iter()
            .any(|h| h.excludes(bounds, TOLERANCE))
    }
}
