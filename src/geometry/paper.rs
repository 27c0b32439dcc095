//! The paper's printed formulation, kept to show where it fails: Lee & Lee (2009), equations
//! (1)-(3), solved numerically, with U the view's up vector and equation (2) taken with the
//! corrected triple product (see `shared/PAPER.md`):
//!
//! 1. equal angles, both measured on the viewer's side: (O-R).n/|O-R| = (P-R).n/|P-R|
//! 2. R in the plane through O spanned by U and OP: (U x OP) . OR = 0
//! 3. R on the floor plane
//!
//! (2) and (3) put R on a line; (1) is then one equation in one unknown along it, found by a
//! scan for a sign change and bisection. The construction is right only when U is parallel to
//! the floor's normal (a level camera over a horizontal floor): otherwise the plane of (2) is
//! not the plane of incidence and the point found is wrong, or there is none.

use glam::Vec3;

use super::{clip_to_floor, Plane, Rect3, ReflectionPolygon, ReflectionVertex, CORNER_UVS};

/// Why the printed formulation gives no point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum PaperFailure {
    /// U is parallel to OP: equation (2) names no plane.
    #[error("the up vector is parallel to the line of sight: equation (2) names no plane")]
    DegeneratePlane,
    /// The plane of (2) is parallel to the floor: (2) and (3) share no line.
    #[error("the plane of equation (2) is parallel to the floor")]
    NoLine,
    /// Equation (1) has no root along the line, or the bisection did not settle.
    #[error("equation (1) has no solution along the line of equations (2) and (3)")]
    NotConverged,
}

/// Samples scanned for a sign change of equation (1) along the line.
const SCAN: usize = 400;
const BISECTIONS: usize = 60;

/// The point R the printed equations give for the eye `eye` with view up `up` and the point
/// `point`, both above `floor`.
pub fn paper_reflection_point(
    floor: &Plane,
    eye: Vec3,
    up: Vec3,
    point: Vec3,
) -> Result<Vec3, PaperFailure> {
    let n = floor.normal();
    let plane_normal = up.cross(point - eye);
    if plane_normal.length_squared() < 1e-12 * (point - eye).length_squared() {
        return Err(PaperFailure::DegeneratePlane);
    }
    let m = plane_normal.normalize();
    let direction = n.cross(m);
    if direction.length_squared() < 1e-10 {
        return Err(PaperFailure::NoLine);
    }
    // The line where n.x = n.B meets m.x = m.O.
    let (h1, h2) = (n.dot(floor.point()), m.dot(eye));
    let origin = (h1 * m.cross(direction) + h2 * direction.cross(n)) / direction.length_squared();
    let direction = direction.normalize();
    let at = |s: f32| origin + s * direction;
    let equation_1 = |s: f32| {
        let r = at(s);
        (eye - r).normalize().dot(n) - (point - r).normalize().dot(n)
    };
    // Scan around the feet of the eye and the point on the line, widely enough for grazing
    // views, for the first sign change.
    let (s_eye, s_point) = (
        (eye - origin).dot(direction),
        (point - origin).dot(direction),
    );
    let reach = (s_eye - s_point).abs()
        + floor.signed_distance(eye).abs()
        + floor.signed_distance(point).abs()
        + 1.0;
    let (low, high) = (s_eye.min(s_point) - reach, s_eye.max(s_point) + reach);
    let step = (high - low) / SCAN as f32;
    let mut bracket = None;
    let mut previous = (low, equation_1(low));
    for i in 1..=SCAN {
        let s = low + step * i as f32;
        let value = equation_1(s);
        if value.is_finite() && previous.1.is_finite() && (value <= 0.0) != (previous.1 <= 0.0) {
            bracket = Some((previous.0, s));
            break;
        }
        previous = (s, value);
    }
    let (mut a, mut b) = bracket.ok_or(PaperFailure::NotConverged)?;
    let sign_a = equation_1(a) <= 0.0;
    for _ in 0..BISECTIONS {
        let middle = 0.5 * (a + b);
        if (equation_1(middle) <= 0.0) == sign_a {
            a = middle;
        } else {
            b = middle;
        }
    }
    let s = 0.5 * (a + b);
    if equation_1(s).abs() > 1e-3 {
        return Err(PaperFailure::NotConverged);
    }
    Ok(at(s))
}

/// The points R_i the printed equations give for the screen's four `corners`, unclipped, in
/// the corners' order (the twin of `reflection_corners`); the first failure when any corner
/// has none.
pub fn paper_reflection_corners(
    floor: &Plane,
    eye: Vec3,
    up: Vec3,
    corners: &[Vec3; 4],
) -> Result<[Vec3; 4], PaperFailure> {
    let mut points = [Vec3::ZERO; 4];
    for (point, &corner) in points.iter_mut().zip(corners) {
        *point = paper_reflection_point(floor, eye, up, corner)?;
    }
    Ok(points)
}

/// The polygon the printed formulation draws: its four points R_i, clipped to the floor's
/// rectangle, texture-mapped by the projective map of that quad onto the video (see
/// [`quad_projective_weights`]), so that it differs from the exact polygon only by where its
/// corners are. `Ok(None)` when the points lie wholly off the floor; an error when any corner
/// has no point, in which case nothing is drawn.
pub fn paper_reflection_polygon(
    floor: &Rect3,
    eye: Vec3,
    up: Vec3,
    corners: &[Vec3; 4],
) -> Result<Option<ReflectionPolygon>, PaperFailure> {
    let points = paper_reflection_corners(floor.plane(), eye, up, corners)?;
    // A quad that is not convex has no such map: its (u, v) are then interpolated plainly.
    let weights = quad_projective_weights(&points).unwrap_or([1.0; 4]);
    let vertices = points
        .iter()
        .zip(CORNER_UVS)
        .zip(weights)
        .map(|((&position, uv), q)| ReflectionVertex {
            position,
            projective_uv: (uv * q).extend(q),
        })
        .collect();
    Ok(clip_to_floor(floor, vertices))
}

/// Weights q_i for the corners of a planar quad such that (q_i u_i, q_i v_i, q_i), interpolated
/// linearly and divided per fragment, is the projective map of the quad onto the unit square:
/// q_i = (d_i + d_(i+2)) / d_(i+2), with d_i the distance from corner i to the point where the
/// diagonals cross. `None` unless the quad is strictly convex.
pub fn quad_projective_weights(quad: &[Vec3; 4]) -> Option<[f32; 4]> {
    let (diagonal_0, diagonal_1) = (quad[2] - quad[0], quad[3] - quad[1]);
    let normal = diagonal_0.cross(diagonal_1);
    let area = normal.length_squared();
    if area <= f32::EPSILON * diagonal_0.length_squared() * diagonal_1.length_squared() {
        return None;
    }
    // The crossing is at quad[0] + a diagonal_0 = quad[1] + b diagonal_1.
    let between = quad[1] - quad[0];
    let a = between.cross(diagonal_1).dot(normal) / area;
    let b = between.cross(diagonal_0).dot(normal) / area;
    let inside = |f: f32| f > 0.0 && f < 1.0;
    (inside(a) && inside(b)).then(|| [1.0 / (1.0 - a), 1.0 / (1.0 - b), 1.0 / a, 1.0 / b])
}
