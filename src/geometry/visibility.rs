//! In which order several planar polygons hide one another, seen from a point: where the
//! reflections of two screens overlap on the mirror, the eye sees the screen nearer to its
//! own mirror image there, so the geometric method draws the polygons nearest first and lets
//! each cover only what the nearer ones left (see `render/geometric.rs`).
//!
//! Two convex planar polygons that do not cross each other can always be ordered from a
//! point: either one lies wholly beyond the other's plane, or wholly on the point's side of
//! it. Polygons that cross (or a cycle of three or more) have no order; there the nearer
//! centroid goes first, and where they overlap one of them is drawn whole in front, a
//! failure case the stencil method and the truth do not share.

use glam::Vec3;

/// A planar polygon's corners (a screen's four).
pub type Corners = [Vec3; 4];

/// Which side of `polygon`'s plane each of `others`' corners lies on, seen from `eye`: +1
/// all on the eye's side, -1 all beyond, 0 on both sides (or the plane undefined).
fn side_of(polygon: &Corners, eye: Vec3, other: &Corners) -> i8 {
    let normal = (polygon[1] - polygon[0]).cross(polygon[3] - polygon[0]);
    let length = normal.length();
    if length == 0.0 || !length.is_finite() {
        return 0;
    }
    let normal = normal / length;
    let distance = |p: Vec3| normal.dot(p - polygon[0]);
    // A corner shared by both planes (a screen standing on another's edge) is on neither
    // side: a thousandth of the polygon's size away counts as on the plane.
    let size = (polygon[1] - polygon[0]).length();
    let tolerance = 1e-3 * size.max((polygon[3] - polygon[0]).length());
    let eye_distance = distance(eye);
    if eye_distance.abs() <= tolerance {
        return 0;
    }
    let eye_side = eye_distance.signum();
    let sides = other
        .iter()
        .map(|&p| distance(p))
        .filter(|d| d.abs() > tolerance)
        .map(|d| d.signum() * eye_side);
    let (mut front, mut behind) = (false, false);
    for side in sides {
        if side > 0.0 {
            front = true;
        } else {
            behind = true;
        }
    }
    match (front, behind) {
        (true, true) => 0,
        (_, true) => -1,
        _ => 1,
    }
}

/// Whether `a` can hide part of `b` seen from `eye` and `b` can hide none of `a`.
fn hides(a: &Corners, b: &Corners, eye: Vec3) -> bool {
    side_of(a, eye, b) == -1 || side_of(b, eye, a) == 1
}

/// The polygons' indices, each before every polygon it can hide part of, seen from `eye`;
/// where no such order exists (polygons that cross, or hide one another in a cycle), the one
/// whose centroid is nearest the eye goes first.
pub fn front_to_back(eye: Vec3, polygons: &[Corners]) -> Vec<usize> {
    let count = polygons.len();
    if count < 2 {
        return (0..count).collect();
    }
    let centroid_distance: Vec<f32> = polygons
        .iter()
        .map(|p| (p.iter().sum::<Vec3>() / 4.0).distance_squared(eye))
        .collect();
    // hidden_by[b]: how many not yet placed polygons must come before b.
    let before = |a: usize, b: usize| a != b && hides(&polygons[a], &polygons[b], eye);
    let mut hidden_by: Vec<usize> = (0..count)
        .map(|b| {
            (0..count)
                .filter(|&a| before(a, b) && !before(b, a))
                .count()
        })
        .collect();
    let mut placed = vec![false; count];
    let mut order = Vec::with_capacity(count);
    while order.len() < count {
        let nearest = |candidates: &mut dyn Iterator<Item = usize>| {
            candidates.min_by(|&a, &b| centroid_distance[a].total_cmp(&centroid_distance[b]))
        };
        let free = nearest(&mut (0..count).filter(|&i| !placed[i] && hidden_by[i] == 0));
        let next = free
            .or_else(|| nearest(&mut (0..count).filter(|&i| !placed[i])))
            .expect("a polygon is left");
        placed[next] = true;
        order.push(next);
        for b in (0..count).filter(|&b| !placed[b]) {
            if before(next, b) && !before(b, next) {
                hidden_by[b] = hidden_by[b].saturating_sub(1);
            }
        }
    }
    order
}
