//! The paper's method: where the video rectangle's corners appear reflected in the floor, by
//! the exact closed form of `shared/PAPER.md`, and the reflected polygon with projective
//! texture coordinates, clipped to the floor's bounds and to the part of the screen above it.

use glam::{Vec2, Vec3, Vec4};

use super::{clip_polygon, Clippable, Plane, Rect3};

/// At most: 4 corners, +1 from the floor-plane clip, +1 per edge of the floor rectangle.
pub const MAX_REFLECTION_VERTICES: usize = 9;

/// The texture coordinates of the screen's corners, in the corners' order (top-left first).
pub const CORNER_UVS: [Vec2; 4] = [Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y];

/// A point of the screen with its texture coordinate ((0,0) top-left, (1,1) bottom-right).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScreenVertex {
    pub position: Vec3,
    pub uv: Vec2,
}

impl Clippable for ScreenVertex {
    fn position(&self) -> Vec3 {
        self.position
    }

    fn lerp(&self, other: &Self, t: f32) -> Self {
        Self {
            position: self.position.lerp(other.position, t),
            uv: self.uv.lerp(other.uv, t),
        }
    }
}

/// A vertex of the reflection polygon on the floor.
///
/// `projective_uv` is (t u, t v, t) with t = d(O) / (d(O) + d(P)): t is an affine function of
/// the position on the floor, so linear (perspective-correct) interpolation of this triple
/// followed by a division gives the exact (u, v) of the screen point seen at each fragment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReflectionVertex {
    pub position: Vec3,
    pub projective_uv: Vec3,
}

impl ReflectionVertex {
    /// The texture coordinate this vertex shows.
    pub fn uv(&self) -> Vec2 {
        self.projective_uv.truncate() / self.projective_uv.z
    }
}

impl Clippable for ReflectionVertex {
    fn position(&self) -> Vec3 {
        self.position
    }

    fn lerp(&self, other: &Self, t: f32) -> Self {
        Self {
            position: self.position.lerp(other.position, t),
            projective_uv: self.projective_uv.lerp(other.projective_uv, t),
        }
    }
}

/// The convex reflection polygon, in order around its boundary.
#[derive(Debug, Clone, PartialEq)]
pub struct ReflectionPolygon {
    pub vertices: Vec<ReflectionVertex>,
}

impl ReflectionPolygon {
    /// The vertices' `projective_uv` as a function of the point on the floor: it is affine
    /// there, so three rows `r` give `(r[0], r[1], r[2]) . (P, 1)` at any floor point P, inside
    /// the polygon or not (outside it, the uv lies outside [0, 1]², or the screen point is below
    /// the floor). Fitted through the three vertices spanning the largest triangle; all zero
    /// (t = 0: nothing maps) for a polygon of no area.
    pub fn projective_uv_map(&self, floor: &Plane) -> [Vec4; 3] {
        let v = &self.vertices;
        let area = |a: usize, b: usize, c: usize| {
            (v[b].position - v[a].position)
                .cross(v[c].position - v[a].position)
                .length()
        };
        let mut best = (0, 1, 2);
        for a in 0..v.len() {
            for b in a + 1..v.len() {
                for c in b + 1..v.len() {
                    if area(a, b, c) > area(best.0, best.1, best.2) {
                        best = (a, b, c);
                    }
                }
            }
        }
        let (origin, first, second) = (v[best.0], v[best.1], v[best.2]);
        let (x_axis, y_axis) = floor.axes();
        let local = |p: Vec3| {
            Vec2::new(
                x_axis.dot(p - origin.position),
                y_axis.dot(p - origin.position),
            )
        };
        let (a, b) = (local(first.position), local(second.position));
        let det = a.x * b.y - a.y * b.x;
        // A polygon of no area (the screen seen edge-on) maps nothing: t = 0 everywhere.
        if !det.is_normal() {
            return [Vec4::ZERO; 3];
        }
        let (fa, fb) = (
            first.projective_uv - origin.projective_uv,
            second.projective_uv - origin.projective_uv,
        );
        // Per component k: f = f0 + gx x + gy y, (gx, gy) from the two edges by Cramer's rule.
        [0, 1, 2].map(|k| {
            let gx = (fa[k] * b.y - fb[k] * a.y) / det;
            let gy = (a.x * fb[k] - b.x * fa[k]) / det;
            let gradient = gx * x_axis + gy * y_axis;
            gradient.extend(origin.projective_uv[k] - gradient.dot(origin.position))
        })
    }

    /// The polygon as a triangle list (a fan from the first vertex).
    pub fn triangles(&self) -> impl Iterator<Item = [ReflectionVertex; 3]> + '_ {
        let v = &self.vertices;
        (1..v.len().saturating_sub(1)).map(move |i| [v[0], v[i], v[i + 1]])
    }
}

/// Where the eye sees `point` reflected in `mirror`: the crossing of the segment from the eye
/// to the mirrored point with the plane, R = (d(P) O + d(O) P') / (d(O) + d(P)).
/// `None` when the eye is on or behind the mirror, or the point is behind it.
pub fn reflection_point(mirror: &Plane, eye: Vec3, point: Vec3) -> Option<Vec3> {
    let (d_eye, d_point) = (mirror.signed_distance(eye), mirror.signed_distance(point));
    (d_eye > 0.0 && d_point >= 0.0).then(|| reflect(mirror, eye, d_eye, point, d_point).0)
}

/// The closed form for an eye at distance `d_eye > 0` and a point at `d_point >= 0`: both
/// weights are positive, so nothing cancels. Also returns t = d(O) / (d(O) + d(P)), the
/// fraction of the way from the eye to the mirrored point at which R lies.
fn reflect(mirror: &Plane, eye: Vec3, d_eye: f32, point: Vec3, d_point: f32) -> (Vec3, f32) {
    let sum = d_eye + d_point;
    let r = (d_point * eye + d_eye * mirror.mirror_point(point)) / sum;
    (r, d_eye / sum)
}

/// The four reflection points R_i of the screen's corners, unclipped, in the corners' order;
/// `None` when any of them does not exist (see [`reflection_point`]).
pub fn reflection_corners(mirror: &Plane, eye: Vec3, corners: &[Vec3; 4]) -> Option<[Vec3; 4]> {
    let r = corners.map(|p| reflection_point(mirror, eye, p));
    Some([r[0]?, r[1]?, r[2]?, r[3]?])
}

/// The reflection polygon of the screen `corners` (top-left, top-right, bottom-right,
/// bottom-left) in the floor `floor`, seen from `eye`: the screen is first clipped to the part
/// above the floor plane, then the reflected polygon to the floor's rectangle.
/// `None` when nothing is reflected: the eye on or below the floor, or the screen wholly below
/// it, or the reflection wholly off the floor.
pub fn reflection_polygon(
    floor: &Rect3,
    eye: Vec3,
    corners: &[Vec3; 4],
) -> Option<ReflectionPolygon> {
    let plane = floor.plane();
    let d_eye = plane.signed_distance(eye);
    // NaN (a non-finite eye) reflects nothing either.
    if d_eye.is_nan() || d_eye <= 0.0 {
        return None;
    }
    let screen: Vec<ScreenVertex> = corners
        .iter()
        .zip(CORNER_UVS)
        .map(|(&position, uv)| ScreenVertex { position, uv })
        .collect();
    let above = plane.clip(&screen);
    if above.len() < 3 {
        return None;
    }
    let on_floor: Vec<ReflectionVertex> = above
        .iter()
        .map(|s| {
            // The clip leaves d >= 0 up to rounding; clamp the rounding away.
            let d_point = plane.signed_distance(s.position).max(0.0);
            let (position, t) = reflect(plane, eye, d_eye, s.position, d_point);
            ReflectionVertex {
                position,
                projective_uv: (s.uv * t).extend(t),
            }
        })
        .collect();
    clip_to_floor(floor, on_floor)
}

/// The part of a convex polygon lying in the floor's plane that is inside its rectangle;
/// `None` when less than a triangle is left.
pub fn clip_to_floor(floor: &Rect3, polygon: Vec<ReflectionVertex>) -> Option<ReflectionPolygon> {
    let half = floor.half_size();
    let edges = [
        (Vec2::X, half.x),
        (Vec2::NEG_X, half.x),
        (Vec2::Y, half.y),
        (Vec2::NEG_Y, half.y),
    ];
    let clipped = edges.iter().fold(polygon, |polygon, &(axis, limit)| {
        clip_polygon(&polygon, |v| limit - floor.local(v.position).dot(axis))
    });
    (clipped.len() >= 3).then_some(ReflectionPolygon { vertices: clipped })
}
