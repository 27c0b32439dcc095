//! The glossy floor's microfacet model, for the ground truth: GGX (Trowbridge-Reitz) normals
//! with `alpha = roughness^2`, Smith height-correlated masking, Schlick's Fresnel, and the
//! sampling of the normals the eye sees (Heitz 2018, "Sampling the GGX Distribution of Visible
//! Normals", JCGT 7(4)). See `../shared/GLOSSY.md`.
//!
//! Directions are in the floor's frame: z along its normal, every vector of unit length.

use glam::{Vec2, Vec3};

/// The floor's material: how rough, and how its reflectance depends on the angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlossyMaterial {
    /// 0 is a perfect mirror.
    pub roughness: f32,
    /// Schlick's reflectance at normal incidence (0.04 for polished stone); `None` keeps the
    /// scene's constant reflectivity at every angle, as the mirror methods do.
    pub fresnel_f0: Option<f32>,
}

impl GlossyMaterial {
    /// Today's floor: a mirror blended with the scene's constant reflectivity.
    pub const MIRROR: Self = Self {
        roughness: 0.0,
        fresnel_f0: None,
    };

    /// Refuses what is not a material, naming the field: roughness and F0 must be finite and
    /// in [0, 1].
    pub fn validate(&self) -> Result<(), String> {
        let check = |name: &str, value: f32| {
            if value.is_finite() && (0.0..=1.0).contains(&value) {
                Ok(())
            } else {
                Err(format!("{name} is {value}, outside [0, 1]"))
            }
        };
        check("roughness", self.roughness)?;
        self.fresnel_f0.map_or(Ok(()), |f0| check("fresnel_f0", f0))
    }

    pub fn ggx(&self) -> Ggx {
        Ggx::from_roughness(self.roughness)
    }

    /// The microfacet's reflectance for the angle `cos_d` between the eye and the facet's
    /// normal: the scene's `reflectivity` without Fresnel, Schlick's with it.
    pub fn reflectance(&self, reflectivity: f32, cos_d: f32) -> f32 {
        match self.fresnel_f0 {
            None => reflectivity,
            Some(f0) => schlick(f0, cos_d),
        }
    }
}

/// Schlick's approximation of the Fresnel reflectance.
pub fn schlick(f0: f32, cos_d: f32) -> f32 {
    f0 + (1.0 - f0) * (1.0 - cos_d.clamp(0.0, 1.0)).powi(5)
}

/// The GGX distribution of microfacet normals, isotropic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ggx {
    pub alpha: f32,
}

impl Ggx {
    pub fn from_roughness(roughness: f32) -> Self {
        Self {
            alpha: roughness * roughness,
        }
    }

    /// The density of normals `h` (per solid angle, projected: it integrates `D cos` to 1).
    pub fn distribution(&self, h: Vec3) -> f32 {
        let a2 = self.alpha * self.alpha;
        let d = h.z * h.z * (a2 - 1.0) + 1.0;
        a2 / (std::f32::consts::PI * d * d)
    }

    /// Smith's Lambda for a direction at `cos` from the normal.
    fn lambda(&self, cos: f32) -> f32 {
        if self.alpha == 0.0 {
            return 0.0; // a mirror masks nothing, even edge-on (where tan is infinite)
        }
        let cos2 = cos * cos;
        let tan2 = (1.0 - cos2).max(0.0) / cos2;
        ((1.0 + self.alpha * self.alpha * tan2).sqrt() - 1.0) * 0.5
    }

    /// The share of facets a direction at `cos` from the normal sees unmasked.
    pub fn masking(&self, cos: f32) -> f32 {
        1.0 / (1.0 + self.lambda(cos))
    }

    /// Height-correlated masking and shadowing of the pair `v`, `l`.
    pub fn masking_shadowing(&self, cos_v: f32, cos_l: f32) -> f32 {
        1.0 / (1.0 + self.lambda(cos_v) + self.lambda(cos_l))
    }

    /// A normal drawn from those the eye along `v` sees, `u` uniform in the unit square:
    /// density `masking(v.z) max(0, v.h) D(h) / v.z`. At alpha 0 the floor's own normal.
    pub fn sample_visible_normal(&self, v: Vec3, u: Vec2) -> Vec3 {
        if self.alpha == 0.0 {
            return Vec3::Z;
        }
        let a = self.alpha;
        // The view stretched into the frame where the facets form a unit hemisphere.
        let vh = Vec3::new(a * v.x, a * v.y, v.z).normalize();
        let len2 = vh.x * vh.x + vh.y * vh.y;
        let t1 = if len2 > 0.0 {
            Vec3::new(-vh.y, vh.x, 0.0) / len2.sqrt()
        } else {
            Vec3::X
        };
        let t2 = vh.cross(t1);
        // A point on the disc, the half of it the view hides squeezed away.
        let r = u.x.sqrt();
        let phi = 2.0 * std::f32::consts::PI * u.y;
        let p1 = r * phi.cos();
        let s = 0.5 * (1.0 + vh.z);
        let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * r * phi.sin();
        let nh = p1 * t1 + p2 * t2 + (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt() * vh;
        Vec3::new(a * nh.x, a * nh.y, nh.z.max(0.0)).normalize()
    }
}

/// The direction `v` reflected about the normal `h`.
pub fn reflect(v: Vec3, h: Vec3) -> Vec3 {
    2.0 * v.dot(h) * h - v
}

/// The `i`th of `n` points of a Hammersley set in the unit square, moved by `shift` (wrapped):
/// evenly spread, deterministic, and each pixel's own with its own shift.
pub fn hammersley(i: u32, n: u32, shift: Vec2) -> Vec2 {
    let u = Vec2::new((i as f32 + 0.5) / n as f32, radical_inverse(i)) + shift;
    u - u.floor()
}

/// `i`'s bits mirrored about the binary point (van der Corput, base 2).
fn radical_inverse(i: u32) -> f32 {
    i.reverse_bits() as f32 * (1.0 / 4_294_967_296.0)
}

/// A well-mixed 32-bit hash (PCG's output permutation over one step).
pub fn hash(x: u32) -> u32 {
    let state = x.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
    (word >> 22) ^ word
}

/// A shift in the unit square from `key`, for [`hammersley`].
pub fn shift_for(key: u32) -> Vec2 {
    let a = hash(key);
    let b = hash(a ^ 0x9e37_79b9);
    Vec2::new(a as f32, b as f32) * (1.0 / 4_294_967_296.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view_at(cos: f32) -> Vec3 {
        Vec3::new((1.0 - cos * cos).sqrt(), 0.0, cos)
    }

    /// The floor's directional albedo with a constant reflectance of 1, `E[G2 / G1]` over the
    /// visible normals, against the same integral sampled another way: normals from
    /// `D(h) cos(h)` (Walter et al. 2007's inversion) on a regular grid, weighted
    /// `G2 (v.h) / (v.z h.z)`. Two estimators that share only the formulas of D and G.
    #[test]
    fn visible_normals_integrate_the_lobe_as_the_distribution_does() {
        for alpha in [0.02, 0.09, 0.25, 0.5] {
            let ggx = Ggx { alpha };
            for cos in [0.2, 0.5, 0.9] {
                let v = view_at(cos);
                let n = 65_536;
                let visible: f64 = (0..n)
                    .map(|i| {
                        let h = ggx.sample_visible_normal(v, hammersley(i, n, Vec2::ZERO));
                        let l = reflect(v, h);
                        if l.z <= 0.0 {
                            return 0.0;
                        }
                        f64::from(ggx.masking_shadowing(v.z, l.z) / ggx.masking(v.z))
                    })
                    .sum::<f64>()
                    / f64::from(n);
                let side = 512;
                let mut by_distribution = 0.0f64;
                for a in 0..side {
                    for b in 0..side {
                        let u1 = (a as f32 + 0.5) / side as f32;
                        let u2 = (b as f32 + 0.5) / side as f32;
                        let tan2 = alpha * alpha * u1 / (1.0 - u1);
                        let cos_h = 1.0 / (1.0 + tan2).sqrt();
                        let sin_h = (1.0 - cos_h * cos_h).sqrt();
                        let phi = 2.0 * std::f32::consts::PI * u2;
                        let h = Vec3::new(sin_h * phi.cos(), sin_h * phi.sin(), cos_h);
                        let l = reflect(v, h);
                        if l.z > 0.0 && v.dot(h) > 0.0 {
                            by_distribution +=
                                f64::from(ggx.masking_shadowing(v.z, l.z) * v.dot(h) / (v.z * h.z));
                        }
                    }
                }
                by_distribution /= f64::from(side * side);
                assert!(
                    (visible - by_distribution).abs() < 0.005,
                    "alpha {alpha}, cos {cos}: {visible:.5} by visible normals, \
                     {by_distribution:.5} by the distribution"
                );
                assert!(visible <= 1.0 + 1e-6 && visible > 0.5, "{visible}");
            }
        }
    }

    #[test]
    fn a_mirror_reflects_along_the_normal_with_the_stated_reflectance() {
        let v = view_at(0.3);
        let mirror = GlossyMaterial::MIRROR;
        let h = mirror.ggx().sample_visible_normal(v, Vec2::new(0.7, 0.2));
        assert_eq!(h, Vec3::Z);
        assert_eq!(reflect(v, h), Vec3::new(-v.x, -v.y, v.z));
        assert_eq!(mirror.reflectance(0.35, 0.3), 0.35);
        let fresnel = GlossyMaterial {
            fresnel_f0: Some(0.04),
            ..mirror
        };
        assert!((fresnel.reflectance(0.35, 1.0) - 0.04).abs() < 1e-6);
        assert!((fresnel.reflectance(0.35, 0.0) - 1.0).abs() < 1e-6);
    }

    /// Unshifted, every 4x4 cell holds exactly its share (a Hammersley set is a net); shifted,
    /// within a few points of it.
    #[test]
    fn the_sample_points_fill_the_square_evenly() {
        let n = 1024;
        for (shift, slack) in [(Vec2::ZERO, 0), (shift_for(7), 4)] {
            let mut cells = [0u32; 16];
            for i in 0..n {
                let u = hammersley(i, n, shift);
                assert!((0.0..1.0).contains(&u.x) && (0.0..1.0).contains(&u.y));
                cells[(u.x * 4.0) as usize * 4 + (u.y * 4.0) as usize] += 1;
            }
            assert!(
                cells.iter().all(|&c| c.abs_diff(n / 16) <= slack),
                "shift {shift}: {cells:?}"
            );
        }
    }
}
