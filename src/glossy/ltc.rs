//! Linearly transformed cosines (Heitz, Dupuy, Hill and Neubelt 2016, "Real-Time
//! Polygonal-Light Shading with Linearly Transformed Cosines"): the floor's GGX lobe for one
//! viewing angle, approximated by a clamped cosine seen through a 3x3 matrix. A cosine's
//! integral over a polygon has a closed form (Lambert's), and a linear map keeps a polygon a
//! polygon: the lobe's share over the video screen is the cosine's share over the screen's
//! corners moved by the inverse matrix. `shaders/ltc.wgsl` evaluates the same on the GPU.
//!
//! The matrices are our own fit of our own lobe (GGX, Smith height-correlated masking,
//! Schlick's Fresnel, as [`super`] defines them and the ground truth samples them), made by
//! `make ltc` (`lab/src/ltc_fit.rs`) and committed as `src/glossy/ltc/table.rs`. Plain
//! maths, no GPU types. Directions in the frame of the plane of incidence: z along the floor's
//! normal, the eye in the xz half-plane with x >= 0.

use glam::{Mat3, Vec3};

use super::GlossyMaterial;

#[rustfmt::skip]
mod table;

/// The table's roughnesses: `(j + 1) / ROUGHNESS_BINS`, from 0.05 to 1.
pub const ROUGHNESS_BINS: usize = 20;
/// The table's viewing angles (from the normal): `MAX_ANGLE * i / (ANGLE_BINS - 1)`.
pub const ANGLE_BINS: usize = 32;
/// The last viewing angle fitted, 88.8 degrees: past it the lobe lies on the horizon.
pub const MAX_ANGLE: f32 = 1.55;
/// Under this roughness the lobe is too narrow for the table (its matrices approach a
/// degenerate one): the floor is drawn by the sampled estimate there.
pub const MIN_ROUGHNESS: f32 = 1.0 / ROUGHNESS_BINS as f32;

/// The roughness of the table's row `j`.
pub fn roughness_of_row(j: usize) -> f32 {
    (j + 1) as f32 / ROUGHNESS_BINS as f32
}

/// The viewing angle of the table's column `i`, radians from the normal.
pub fn angle_of_column(i: usize) -> f32 {
    MAX_ANGLE * i as f32 / (ANGLE_BINS - 1) as f32
}

/// The fit for one roughness and viewing angle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LtcCell {
    /// The inverse matrix's free entries (row, column), the middle one scaled to 1: the
    /// cosine's integral over a polygon does not change when the polygon is scaled.
    pub m00: f32,
    pub m02: f32,
    pub m20: f32,
    pub m22: f32,
    /// The lobe's directional albedo with a reflectance of 1, `E[G2 / G1]`.
    pub albedo: f32,
    /// Its part that Schlick's term adds, `E[G2 / G1 (1 - v.h)^5]`.
    pub fresnel: f32,
}

impl LtcCell {
    /// The matrix that takes the lobe's directions to the cosine's.
    pub fn inverse_matrix(&self) -> Mat3 {
        Mat3::from_cols(
            Vec3::new(self.m00, 0.0, self.m20),
            Vec3::Y,
            Vec3::new(self.m02, 0.0, self.m22),
        )
    }

    /// The light the lobe reflects of all it receives: `E[F G2 / G1]`, with the scene's constant
    /// `reflectivity` as F, or Schlick's.
    pub fn reflectance(&self, material: &GlossyMaterial, reflectivity: f32) -> f32 {
        match material.fresnel_f0 {
            None => reflectivity * self.albedo,
            Some(f0) => f0 * self.albedo + (1.0 - f0) * self.fresnel,
        }
    }

    fn lerp(&self, other: &Self, t: f32) -> Self {
        let mix = |a: f32, b: f32| a + (b - a) * t;
        Self {
            m00: mix(self.m00, other.m00),
            m02: mix(self.m02, other.m02),
            m20: mix(self.m20, other.m20),
            m22: mix(self.m22, other.m22),
            albedo: mix(self.albedo, other.albedo),
            fresnel: mix(self.fresnel, other.fresnel),
        }
    }

    /// As the table stores it: `[m00, m02, m20, m22, albedo, fresnel]`.
    pub fn to_array(&self) -> [f32; 6] {
        [
            self.m00,
            self.m02,
            self.m20,
            self.m22,
            self.albedo,
            self.fresnel,
        ]
    }

    /// From the table's half floats, as [`LtcCell::to_bits`] wrote them.
    pub fn from_bits(bits: [u16; 6]) -> Self {
        Self::from_array(bits.map(|b| half::f16::from_bits(b).to_f32()))
    }

    /// As the table stores it: half floats, whose 11 significant bits are well under the fit's
    /// own error and keep the component's download small (7.7 KB for the table).
    pub fn to_bits(&self) -> [u16; 6] {
        self.to_array().map(|v| half::f16::from_f32(v).to_bits())
    }

    pub fn from_array(a: [f32; 6]) -> Self {
        Self {
            m00: a[0],
            m02: a[1],
            m20: a[2],
            m22: a[3],
            albedo: a[4],
            fresnel: a[5],
        }
    }
}

/// The committed fit at `roughness` (clamped to the table's), every viewing angle:
/// interpolated linearly between the two nearest rows. What the renderer uploads once per
/// roughness.
pub fn row_at(roughness: f32) -> [LtcCell; ANGLE_BINS] {
    let x = (roughness * ROUGHNESS_BINS as f32 - 1.0).clamp(0.0, (ROUGHNESS_BINS - 1) as f32);
    let j = (x as usize).min(ROUGHNESS_BINS - 2);
    let t = x - j as f32;
    std::array::from_fn(|i| {
        let cell = |row: usize| LtcCell::from_bits(table::TABLE[row * ANGLE_BINS + i]);
        cell(j).lerp(&cell(j + 1), t)
    })
}

/// The fit at `roughness` and the viewing angle of cosine `cos`, interpolated as the shader
/// interpolates [`row_at`]'s cells.
pub fn cell_at(roughness: f32, cos: f32) -> LtcCell {
    let row = row_at(roughness);
    let x = (cos.clamp(-1.0, 1.0).acos() / MAX_ANGLE * (ANGLE_BINS - 1) as f32)
        .clamp(0.0, (ANGLE_BINS - 1) as f32);
    let i = (x as usize).min(ANGLE_BINS - 2);
    row[i].lerp(&row[i + 1], x - i as f32)
}

/// A clamped cosine, `max(0, z) / pi`, seen through the matrix whose inverse is `inverse`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ltc {
    pub inverse: Mat3,
}

impl Ltc {
    /// The density per solid angle of direction `l` (unit length).
    pub fn density(&self, l: Vec3) -> f32 {
        let back = self.inverse * l;
        let length = back.length();
        let cos = back.z / length;
        if cos <= 0.0 {
            return 0.0;
        }
        // The cosine's density at the moved direction times the map's Jacobian,
        // |det M^-1| / |M^-1 l|^3.
        cos / std::f32::consts::PI * self.inverse.determinant().abs() / (length * length * length)
    }

    /// A direction drawn from the density, `u` uniform in the unit square.
    pub fn sample(&self, u: glam::Vec2) -> Vec3 {
        let r = u.x.sqrt();
        let phi = 2.0 * std::f32::consts::PI * u.y;
        let cosine = Vec3::new(r * phi.cos(), r * phi.sin(), (1.0 - u.x).max(0.0).sqrt());
        (self.inverse.inverse() * cosine).normalize()
    }

    /// The density's integral over the polygon with `corners` (directions from the shading
    /// point, any length, in order) and the polygon's vector form factor in the cosine's
    /// space: its z is the integral, its direction where the polygon's light comes from.
    /// Signed: positive when the corners turn anticlockwise seen from the point.
    pub fn polygon(&self, corners: &[Vec3]) -> Vec3 {
        let moved: Vec<Vec3> = corners.iter().map(|&c| self.inverse * c).collect();
        let clipped = clip_to_horizon(&moved);
        let mut sum = Vec3::ZERO;
        for (i, &a) in clipped.iter().enumerate() {
            let b = clipped[(i + 1) % clipped.len()];
            sum += edge_integral(a.normalize(), b.normalize());
        }
        sum / (2.0 * std::f32::consts::PI)
    }
}

/// One edge's term of Lambert's formula, from unit `a` to unit `b`: the normal of the great
/// circle through them, scaled by the angle between them. By `atan2`, which stays accurate for
/// short edges where `acos` of the dot product loses its digits in f32.
pub fn edge_integral(a: Vec3, b: Vec3) -> Vec3 {
    let normal = a.cross(b);
    let sin = normal.length();
    if sin < 1e-7 {
        return normal;
    }
    normal * (sin.atan2(a.dot(b)) / sin)
}

/// The polygon's part above the horizon (z >= 0), Sutherland and Hodgman's way: a quad becomes
/// at most a pentagon.
pub fn clip_to_horizon(polygon: &[Vec3]) -> Vec<Vec3> {
    let mut clipped = Vec::with_capacity(polygon.len() + 1);
    for (i, &a) in polygon.iter().enumerate() {
        let b = polygon[(i + 1) % polygon.len()];
        if a.z >= 0.0 {
            clipped.push(a);
        }
        if (a.z >= 0.0) != (b.z >= 0.0) {
            clipped.push(a + (b - a) * (a.z / (a.z - b.z)));
        }
    }
    clipped
}

#[cfg(test)]
mod tests {
    use super::super::{hammersley, reflect, Ggx};
    use super::*;
    use glam::Vec2;

    /// A square patch of the sky, `half` wide each way at height `height`, over `centre`.
    fn patch(centre: Vec3, half: f32) -> [Vec3; 4] {
        [
            centre + Vec3::new(-half, -half, 0.0),
            centre + Vec3::new(half, -half, 0.0),
            centre + Vec3::new(half, half, 0.0),
            centre + Vec3::new(-half, half, 0.0),
        ]
    }

    /// Whether the ray along `l` crosses the square `patch` (horizontal, at its height).
    fn hits(l: Vec3, patch: &[Vec3; 4]) -> bool {
        let t = patch[0].z / l.z;
        if l.z == 0.0 || t <= 0.0 {
            return false;
        }
        let p = l * t;
        p.x >= patch[0].x && p.x <= patch[2].x && p.y >= patch[0].y && p.y <= patch[2].y
    }

    /// Lambert's closed form against counting: the plain cosine and a sheared, stretched one
    /// over patches of sky, one of them partly under the horizon (clipped), by drawing from the
    /// density and counting the draws that land on the patch.
    #[test]
    fn the_closed_form_is_the_density_over_the_polygon() {
        let sheared = Ltc {
            inverse: Mat3::from_cols(Vec3::new(2.5, 0.0, -0.4), Vec3::Y, Vec3::new(0.8, 0.0, 0.7)),
        };
        let plain = Ltc {
            inverse: Mat3::IDENTITY,
        };
        let n = 1 << 16;
        for ltc in [plain, sheared] {
            for (centre, half) in [
                (Vec3::new(0.0, 0.0, 1.0), 0.5),
                (Vec3::new(-0.7, 0.3, 0.6), 0.4),
                // Straddles the sheared cosine's horizon (z' = 0.7 z - 0.4 x): clipped.
                (Vec3::new(1.6, 0.2, 1.0), 0.5),
            ] {
                let square = patch(centre, half);
                let closed = ltc.polygon(&square).z.abs();
                let counted = (0..n)
                    .filter(|&i| hits(ltc.sample(hammersley(i, n, Vec2::ZERO)), &square))
                    .count() as f32
                    / n as f32;
                assert!(
                    (closed - counted).abs() < 0.004,
                    "{ltc:?} over {square:?}: {closed:.4} closed, {counted:.4} counted"
                );
            }
        }
    }

    /// A quad half under the horizon loses what lies there, and the clipped polygon keeps the
    /// crossing points.
    #[test]
    fn clipping_keeps_the_part_above_the_horizon() {
        let quad = [
            Vec3::new(-1.0, 1.0, -1.0),
            Vec3::new(1.0, 1.0, -1.0),
            Vec3::new(1.0, 1.0, 3.0),
            Vec3::new(-1.0, 1.0, 3.0),
        ];
        let clipped = clip_to_horizon(&quad);
        assert_eq!(clipped.len(), 4);
        assert!(clipped.iter().all(|p| p.z >= 0.0));
        assert!(clipped.contains(&Vec3::new(1.0, 1.0, 0.0)));
        assert!(clipped.contains(&Vec3::new(-1.0, 1.0, 0.0)));
        // A corner cut off: a pentagon.
        let corner_below = quad.map(|p| p + Vec3::Z * (p.x + 1.5));
        assert_eq!(clip_to_horizon(&corner_below).len(), 5);
        assert!(clip_to_horizon(&quad.map(|p| p - Vec3::Z * 3.5)).is_empty());
    }

    /// The committed table against the lobe itself: for roughnesses and viewing angles between
    /// the table's own (interpolated), the share of the lobe `E[G2 / G1]` landing on patches of
    /// the sky around the mirror direction, sampled from the visible normals as the ground truth
    /// samples it, against the table's albedo times the cosine's closed form. The fit's error
    /// plus the interpolation's: within 0.03 of the albedo (an absolute share).
    #[test]
    fn the_table_integrates_the_lobe_over_polygons() {
        let n = 1 << 15;
        for roughness in [0.12, 0.3, 0.47, 0.8] {
            let ggx = Ggx::from_roughness(roughness);
            for cos in [0.95f32, 0.6, 0.25] {
                let v = Vec3::new((1.0 - cos * cos).sqrt(), 0.0, cos);
                let mirror = Vec3::new(-v.x, 0.0, v.z);
                let cell = cell_at(roughness, cos);
                let ltc = Ltc {
                    inverse: cell.inverse_matrix(),
                };
                let spread = (2.0 * ggx.alpha).max(0.05);
                for (offset, half) in [(0.0, spread), (spread, spread), (-2.0 * spread, spread)] {
                    let centre = (mirror + Vec3::new(offset, 0.3 * offset, 0.0)) / mirror.z;
                    let square = patch(centre, half);
                    let sampled = (0..n)
                        .map(|i| {
                            let h = ggx.sample_visible_normal(v, hammersley(i, n, Vec2::ZERO));
                            let l = reflect(v, h);
                            if l.z <= 0.0 || !hits(l, &square) {
                                return 0.0;
                            }
                            ggx.masking_shadowing(v.z, l.z) / ggx.masking(v.z)
                        })
                        .sum::<f32>()
                        / n as f32;
                    let closed = cell.albedo * ltc.polygon(&square).z.abs();
                    assert!(
                        (closed - sampled).abs() < 0.03,
                        "roughness {roughness}, cos {cos}, patch at {centre}: {closed:.4} by \
                         the table, {sampled:.4} sampled"
                    );
                }
            }
        }
    }
}
