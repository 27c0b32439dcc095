use glam::{Mat4, Vec2, Vec3, Vec4};

/// Why a plane or rectangle description cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlaneError {
    /// The normal is zero, NaN or infinite.
    #[error("the normal {0} has no direction (zero, NaN or infinite)")]
    DegenerateNormal(Vec3),
    /// A coordinate of the point is NaN or infinite.
    #[error("the point {0} is not finite")]
    NonFinitePoint(Vec3),
    /// The rectangle has no area.
    #[error("the size {0} must be positive and finite in both directions")]
    DegenerateSize(Vec2),
}

/// An infinite plane through `point` with unit `normal`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    point: Vec3,
    normal: Vec3,
}

impl Plane {
    /// A plane through `point`, facing `normal` (normalised here).
    pub fn new(point: Vec3, normal: Vec3) -> Result<Self, PlaneError> {
        if !point.is_finite() {
            return Err(PlaneError::NonFinitePoint(point));
        }
        let unit = normal
            .try_normalize()
            .ok_or(PlaneError::DegenerateNormal(normal))?;
        Ok(Self {
            point,
            normal: unit,
        })
    }

    pub fn point(&self) -> Vec3 {
        self.point
    }

    pub fn normal(&self) -> Vec3 {
        self.normal
    }

    /// d(X) = (X - B) . n: positive on the side the normal points to.
    pub fn signed_distance(&self, x: Vec3) -> f32 {
        (x - self.point).dot(self.normal)
    }

    /// M(X) = X - 2 d(X) n.
    pub fn mirror_point(&self, x: Vec3) -> Vec3 {
        x - 2.0 * self.signed_distance(x) * self.normal
    }

    /// The mirror as a 4x4 matrix (linear part I - 2 n n^T, determinant -1, its own inverse).
    /// Named target-from-source: it takes a point of the world to its mirror image.
    pub fn mirror_from_world(&self) -> Mat4 {
        let n = self.normal;
        let offset = 2.0 * self.point.dot(n) * n;
        Mat4::from_cols(
            (Vec3::X - 2.0 * n.x * n).extend(0.0),
            (Vec3::Y - 2.0 * n.y * n).extend(0.0),
            (Vec3::Z - 2.0 * n.z * n).extend(0.0),
            offset.extend(1.0),
        )
    }

    /// (n, -n . B): `dot(plane, (X, 1))` is the signed distance; the form shaders take.
    pub fn to_vec4(&self) -> Vec4 {
        self.normal.extend(-self.normal.dot(self.point))
    }

    /// Two unit axes spanning the plane, with `u x v = n`. The first is the world x axis
    /// projected onto the plane (the z axis when the plane is nearly perpendicular to x).
    pub fn axes(&self) -> (Vec3, Vec3) {
        let n = self.normal;
        let reference = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Z };
        let u = (reference - reference.dot(n) * n).normalize();
        (u, n.cross(u))
    }
}

/// A rectangle lying in a plane: the floor's bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect3 {
    plane: Plane,
    half_size: Vec2,
}

impl Rect3 {
    /// A `size.x` by `size.y` rectangle centred on `center`, along the plane's [`Plane::axes`].
    pub fn new(center: Vec3, normal: Vec3, size: Vec2) -> Result<Self, PlaneError> {
        if !(size.is_finite() && size.x > 0.0 && size.y > 0.0) {
            return Err(PlaneError::DegenerateSize(size));
        }
        Ok(Self {
            plane: Plane::new(center, normal)?,
            half_size: size * 0.5,
        })
    }

    pub fn plane(&self) -> &Plane {
        &self.plane
    }

    pub fn half_size(&self) -> Vec2 {
        self.half_size
    }

    /// The corners, counter-clockwise seen from the normal's side.
    pub fn corners(&self) -> [Vec3; 4] {
        let (u, v) = self.plane.axes();
        let c = self.plane.point();
        let (hu, hv) = (u * self.half_size.x, v * self.half_size.y);
        [c - hu - hv, c + hu - hv, c + hu + hv, c - hu + hv]
    }

    /// The point's coordinates along the rectangle's axes, relative to its centre.
    pub fn local(&self, x: Vec3) -> Vec2 {
        let (u, v) = self.plane.axes();
        let offset = x - self.plane.point();
        Vec2::new(offset.dot(u), offset.dot(v))
    }
}
