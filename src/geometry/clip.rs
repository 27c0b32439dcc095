use super::Plane;

/// A polygon vertex that can be clipped: it has a position and attributes that vary linearly
/// along an edge.
pub trait Clippable: Copy {
    fn position(&self) -> glam::Vec3;
    /// The point a fraction `t` of the way from `self` to `other`.
    fn lerp(&self, other: &Self, t: f32) -> Self;
}

/// Sutherland-Hodgman: the part of a convex polygon where `inside_distance(vertex) >= 0`.
/// New vertices are placed where the (linear) distance crosses zero, so attributes that are
/// affine in the position stay exact.
pub fn clip_polygon<V: Clippable>(polygon: &[V], inside_distance: impl Fn(&V) -> f32) -> Vec<V> {
    let mut out = Vec::with_capacity(polygon.len() + 1);
    for (i, current) in polygon.iter().enumerate() {
        let next = &polygon[(i + 1) % polygon.len()];
        let (d_current, d_next) = (inside_distance(current), inside_distance(next));
        if d_current >= 0.0 {
            out.push(*current);
        }
        if (d_current >= 0.0) != (d_next >= 0.0) {
            let t = d_current / (d_current - d_next);
            out.push(current.lerp(next, t));
        }
    }
    out
}

impl Plane {
    /// The part of `polygon` on the normal's side of this plane (d >= 0).
    pub fn clip<V: Clippable>(&self, polygon: &[V]) -> Vec<V> {
        clip_polygon(polygon, |v| self.signed_distance(v.position()))
    }
}
