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

/// A polygon's plane as seen from the eye: which side the eye is on.
struct SeenPlane {
    /// Unit normal, turned towards the eye; `None` when the plane is undefined or the eye
    /// lies on it.
    towards_eye: Option<Vec3>,
    point: Vec3,
    /// A thousandth of the polygon's size: a corner this near the plane is on it (a screen
    /// standing on another's edge).
    tolerance: f32,
}

impl SeenPlane {
    fn new(polygon: &Corners, eye: Vec3) -> Self {
        let point = polygon[0];
        let (across, down) = (polygon[1] - point, polygon[3] - point);
        let tolerance = 1e-3 * across.length().max(down.length());
        let towards_eye = across.cross(down).try_normalize().and_then(|n| {
            let eye_distance = n.dot(eye - point);
            (eye_distance.abs() > tolerance).then(|| n * eye_distance.signum())
        });
        Self {
            towards_eye,
            point,
            tolerance,
        }
    }

    /// +1 when every corner of `other` is on the eye's side (or on the plane), -1 when every
    /// one is beyond it (or on it, not all), 0 when they are on both sides or the plane is
    /// undefined.
    fn side_of(&self, other: &Corners) -> i8 {
        let Some(normal) = self.towards_eye else {
            return 0;
        };
        let (mut front, mut behind) = (false, false);
        for &corner in other {
            let distance = normal.dot(corner - self.point);
            if distance > self.tolerance {
                front = true;
            } else if distance < -self.tolerance {
                behind = true;
            }
        }
        match (front, behind) {
            (true, true) => 0,
            (_, true) => -1,
            _ => 1,
        }
    }
}

/// The polygons' indices, each before every polygon it can hide part of, seen from `eye`;
/// where no such order exists (polygons that cross, or hide one another in a cycle), the one
/// whose centroid is nearest the eye goes first. Quadratic in the polygons: each pair's
/// planes are compared once.
pub fn front_to_back(eye: Vec3, polygons: &[Corners]) -> Vec<usize> {
    let count = polygons.len();
    if count < 2 {
        return (0..count).collect();
    }
    let planes: Vec<SeenPlane> = polygons.iter().map(|p| SeenPlane::new(p, eye)).collect();
    // `a` can hide part of `b`: `b` lies wholly beyond `a`'s plane, or `a` wholly before
    // `b`'s.
    let hides = |a: usize, b: usize| {
        planes[a].side_of(&polygons[b]) == -1 || planes[b].side_of(&polygons[a]) == 1
    };
    // first[a * count + b]: `a` must come before `b` (it can hide part of `b`, and `b` none
    // of `a`).
    let mut first = vec![false; count * count];
    let mut waiting_for = vec![0usize; count];
    for a in 0..count {
        for b in (a + 1)..count {
            let (ab, ba) = (hides(a, b), hides(b, a));
            if ab && !ba {
                first[a * count + b] = true;
                waiting_for[b] += 1;
            } else if ba && !ab {
                first[b * count + a] = true;
                waiting_for[a] += 1;
            }
        }
    }
    let centroid_distance: Vec<f32> = polygons
        .iter()
        .map(|p| (p.iter().sum::<Vec3>() / 4.0).distance_squared(eye))
        .collect();
    let mut placed = vec![false; count];
    let mut order = Vec::with_capacity(count);
    while order.len() < count {
        let nearest = |free_only: bool| {
            (0..count)
                .filter(|&i| !placed[i] && (!free_only || waiting_for[i] == 0))
                .min_by(|&a, &b| centroid_distance[a].total_cmp(&centroid_distance[b]))
        };
        let next = nearest(true)
            .or_else(|| nearest(false))
            .expect("a polygon is left");
        placed[next] = true;
        order.push(next);
        for b in 0..count {
            if first[next * count + b] && !placed[b] {
                waiting_for[b] -= 1;
            }
        }
    }
    order
}
