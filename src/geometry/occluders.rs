//! Which objects can hide part of the screen's reflection: the `geometric-occluders` method
//! draws mirrored only those, inside the reflection polygon.
//!
//! The eye E sees a floor point P of the reflection polygon along the line to the screen's
//! mirror image; mirrored back, that line runs from the eye's mirror image E' through P up to
//! the screen. An object hides the reflection at P exactly when its part above the floor
//! crosses that segment. So every object that can hide any of the polygon lies in the volume
//! swept by those segments: the pyramid from E' through the polygon, cut by the floor plane
//! below and by the screen's plane above. It is convex, bounded by one plane per polygon edge
//! (through E'), the floor's plane and the screen's plane; an object whose bounding box lies
//! wholly outside any one of them is skipped. The test is conservative: a box near an edge of
//! the volume may be kept though it misses it, never the other way round.

use glam::Vec3;

use super::{reflection_polygon, Plane, Rect3, ReflectionPolygon};

/// An axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Aabb {
    /// The smallest box holding every point; `None` for no points.
    pub fn enclosing(points: impl IntoIterator<Item = Vec3>) -> Option<Self> {
        points.into_iter().fold(None, |bounds, p| {
            Some(match bounds {
                None => Self { min: p, max: p },
                Some(b) => Self {
                    min: b.min.min(p),
                    max: b.max.max(p),
                },
            })
        })
    }

    /// The same box moved by `offset`.
    pub fn translated(self, offset: Vec3) -> Self {
        Self {
            min: self.min + offset,
            max: self.max + offset,
        }
    }

    /// The corner farthest along `direction`: if it is behind a plane facing `direction`,
    /// the whole box is.
    pub(super) fn farthest_along(&self, direction: Vec3) -> Vec3 {
        Vec3::select(direction.cmpge(Vec3::ZERO), self.max, self.min)
    }
}

/// A half-space `normal . x + offset >= 0`, the normal not necessarily of unit length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct HalfSpace {
    pub(super) normal: Vec3,
    pub(super) offset: f32,
}

impl HalfSpace {
    /// Through `point`, keeping the side `normal` points to.
    fn through(point: Vec3, normal: Vec3) -> Self {
        Self {
            normal,
            offset: -normal.dot(point),
        }
    }

    fn distance(&self, x: Vec3) -> f32 {
        self.normal.dot(x) + self.offset
    }

    /// Whether `bounds` lies wholly outside, by more than `tolerance` (a distance).
    pub(super) fn excludes(&self, bounds: &Aabb, tolerance: f32) -> bool {
        let corner = bounds.farthest_along(self.normal);
        self.distance(corner) < -tolerance * self.normal.length()
    }

    /// Whether `bounds` lies wholly inside, off the plane.
    fn holds_all_of(&self, bounds: &Aabb) -> bool {
        self.distance(bounds.farthest_along(-self.normal)) > 0.0
    }
}

/// The volume where an object can hide part of the reflection polygon (see the module's
/// comment).
#[derive(Debug, Clone, PartialEq)]
pub struct OccluderVolume {
    /// The polygon's edges', the floor's, and last the screen's.
    half_spaces: Vec<HalfSpace>,
    /// How far outside a half-space a box must lie to be skipped: single precision on the
    /// planes' offsets, relative to the scene's size.
    tolerance: f32,
}

impl OccluderVolume {
    /// The volume for `polygon` (the reflection polygon on `floor` of the screen `corners`,
    /// seen from `eye`, as [`super::reflection_polygon`] gives it).
    pub fn new(floor: &Plane, eye: Vec3, corners: &[Vec3; 4], polygon: &ReflectionPolygon) -> Self {
        let apex = floor.mirror_point(eye);
        let points = &polygon.vertices;
        let centroid = points.iter().map(|v| v.position).sum::<Vec3>() / points.len().max(1) as f32;
        let mut half_spaces: Vec<HalfSpace> = points
            .iter()
            .zip(points.iter().cycle().skip(1))
            .map(|(a, b)| {
                let normal = (a.position - apex).cross(b.position - apex);
                // Facing the polygon's inside, whichever way round its vertices run. A
                // degenerate edge gives a zero normal, which skips nothing.
                let normal = if normal.dot(centroid - apex) < 0.0 {
                    -normal
                } else {
                    normal
                };
                HalfSpace::through(apex, normal)
            })
            .collect();
        // Above the floor: whatever is below it is cut away before it would be mirrored.
        half_spaces.push(HalfSpace::through(floor.point(), floor.normal()));
        // On E''s side of the screen: what is beyond the screen is hidden behind it.
        let [top_left, top_right, _, bottom_left] = *corners;
        let screen_normal = (top_right - top_left).cross(bottom_left - top_left);
        let screen = HalfSpace::through(top_left, screen_normal);
        half_spaces.push(if screen.distance(apex) < 0.0 {
            HalfSpace::through(top_left, -screen_normal)
        } else {
            screen
        });
        let scale = corners
            .iter()
            .chain([&eye, &apex])
            .map(|p| p.abs().max_element())
            .fold(1.0f32, f32::max);
        Self {
            half_spaces,
            tolerance: scale * 1e-5,
        }
    }

    /// The volume for the screen `corners`' reflection in `floor` seen from `eye`; `None`
    /// where there is no reflection polygon, so nothing to hide.
    pub fn for_reflection(floor: &Rect3, eye: Vec3, corners: &[Vec3; 4]) -> Option<Self> {
        let polygon = reflection_polygon(floor, eye, corners)?;
        Some(Self::new(floor.plane(), eye, corners, &polygon))
    }

    /// Whether anything inside `bounds` may lie in the volume: false only when the box lies
    /// wholly outside one of its half-spaces.
    pub fn may_hold(&self, bounds: &Aabb) -> bool {
        !self
            .half_spaces
            .iter()
            .any(|h| h.excludes(bounds, self.tolerance))
    }

    /// Whether `bounds` lies wholly before the screen's plane, on the side of the eye's
    /// mirror image: nothing in it is hidden behind the screen, so no cut at that plane can
    /// take any of it away.
    pub fn lies_before_screen(&self, bounds: &Aabb) -> bool {
        self.half_spaces
            .last()
            .is_some_and(|screen| screen.holds_all_of(bounds))
    }
}
