//! The glossy floor's microfacet model: GGX (Trowbridge-Reitz) normals with
//! `alpha = roughness^2`, Smith height-correlated masking, Schlick's Fresnel, and the sampling
//! of the normals the eye sees (Heitz 2018, "Sampling the GGX Distribution of Visible
//! Normals", JCGT 7(4)). The lab's ground truth integrates the lobe with it, the glossy
//! shader samples it the same way (`shaders/geometric_glossy.wgsl`), and the renderer sizes
//! the blur's reach from its summary per viewing angle, a [`LobeTable`]. Plain maths, no GPU
//! types.
//!
//! Directions are in the floor's frame: z along its normal, every vector of unit length.

use glam::{Vec2, Vec3};

pub mod ltc;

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

    #[inline]
    pub fn ggx(&self) -> Ggx {
        Ggx::from_roughness(self.roughness)
    }

    /// The microfacet's reflectance for the angle `cos_d` between the eye and the facet's
    /// normal: the scene's `reflectivity` without Fresnel, Schlick's with it.
    #[inline]
    pub fn reflectance(&self, reflectivity: f32, cos_d: f32) -> f32 {
        match self.fresnel_f0 {
            None => reflectivity,
            Some(f0) => schlick(f0, cos_d),
        }
    }
}

/// Schlick's approximation of the Fresnel reflectance.
#[inline]
pub fn schlick(f0: f32, cos_d: f32) -> f32 {
    f0 + (1.0 - f0) * (1.0 - cos_d.clamp(0.0, 1.0)).powi(5)
}

/// The GGX distribution of microfacet normals, isotropic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ggx {
    pub alpha: f32,
}

impl Ggx {
    #[inline]
    pub fn from_roughness(roughness: f32) -> Self {
        Self {
            alpha: roughness * roughness,
        }
    }

    /// The density of normals `h` (per solid angle, projected: it integrates `D cos` to 1).
    #[inline]
    pub fn distribution(&self, h: Vec3) -> f32 {
        let a2 = self.alpha * self.alpha;
        let d = h.z * h.z * (a2 - 1.0) + 1.0;
        a2 / (std::f32::consts::PI * d * d)
    }

    /// Smith's Lambda for a direction at `cos` from the normal.
    #[inline]
    fn lambda(&self, cos: f32) -> f32 {
        if self.alpha == 0.0 {
            return 0.0; // a mirror masks nothing, even edge-on (where tan is infinite)
        }
        let cos2 = cos * cos;
        let tan2 = (1.0 - cos2).max(0.0) / cos2;
        ((1.0 + self.alpha * self.alpha * tan2).sqrt() - 1.0) * 0.5
    }

    /// The share of facets a direction at `cos` from the normal sees unmasked.
    #[inline]
    pub fn masking(&self, cos: f32) -> f32 {
        1.0 / (1.0 + self.lambda(cos))
    }

    /// Height-correlated masking and shadowing of the pair `v`, `l`.
    #[inline]
    pub fn masking_shadowing(&self, cos_v: f32, cos_l: f32) -> f32 {
        1.0 / (1.0 + self.lambda(cos_v) + self.lambda(cos_l))
    }

    /// A normal drawn from those the eye along `v` sees, `u` uniform in the unit square:
    /// density `masking(v.z) max(0, v.h) D(h) / v.z`. At alpha 0 the floor's own normal.
    #[inline]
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
#[inline]
pub fn reflect(v: Vec3, h: Vec3) -> Vec3 {
    2.0 * v.dot(h) * h - v
}

/// The `i`th of `n` points of a Hammersley set in the unit square, moved by `shift` (wrapped):
/// evenly spread, deterministic, and each pixel's own with its own shift.
#[inline]
pub fn hammersley(i: u32, n: u32, shift: Vec2) -> Vec2 {
    let u = Vec2::new((i as f32 + 0.5) / n as f32, radical_inverse(i)) + shift;
    u - u.floor()
}

/// `i`'s bits mirrored about the binary point (van der Corput, base 2).
#[inline]
fn radical_inverse(i: u32) -> f32 {
    i.reverse_bits() as f32 * (1.0 / 4_294_967_296.0)
}

/// A well-mixed 32-bit hash (PCG's output permutation over one step).
#[inline]
pub fn hash(x: u32) -> u32 {
    let state = x.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
    (word >> 22) ^ word
}

/// A shift in the unit square from `key`, for [`hammersley`].
#[inline]
pub fn shift_for(key: u32) -> Vec2 {
    let a = hash(key);
    let b = hash(a ^ 0x9e37_79b9);
    Vec2::new(a as f32, b as f32) * (1.0 / 4_294_967_296.0)
}

/// Bins of the viewing angle's cosine in a [`LobeTable`].
pub const LOBE_BINS: usize = 32;

/// Samples of the lobe per bin of a [`LobeTable`]: 32 x 256 samples take well under a
/// millisecond, so a dragged roughness slider recomputes the table every frame it moves.
const LOBE_SAMPLES: u32 = 256;

/// The floor's specular lobe for one viewing angle, as a renderer uses it: how much light it
/// reflects, and how far and which way it spreads the reflected rays about the mirror
/// direction. Angles in radians.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Lobe {
    /// The share of the light arriving along the lobe that reaches the eye (directional albedo,
    /// `E[F G2 / G1]`): the floor's reflectivity for a mirror without Fresnel.
    pub albedo: f32,
    /// The reflected directions' spread in the plane of incidence (the normal and the eye) and
    /// across it: their interquartile range over 1.349, a Gaussian's sigma. GGX's tails are too
    /// heavy for a standard deviation (it diverges), so the quartiles describe the core.
    pub spread_in_plane: f32,
    pub spread_across: f32,
    /// The reflected directions' median deviation from the mirror direction in the plane of
    /// incidence, positive towards the normal: GGX's off-specular shift.
    pub shift: f32,
    /// The lobe cut in the plane of incidence into four parts of equal weight, from the one
    /// farthest from the normal: what four lookups along it stand for (the texture method's
    /// footprint, `shaders/texture_glossy.wgsl`). GGX's lobe is skewed and heavy-tailed in that
    /// plane, which one Gaussian about its median misses.
    pub quarters: [LobeQuarter; 4],
}

/// A part of a [`Lobe`] in the plane of incidence: its directions' weighted mean deviation
/// from the mirror direction there (positive towards the normal), their weighted standard
/// deviation about it, and their root mean square deviation across the plane. Radians.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LobeQuarter {
    pub centre: f32,
    pub spread_in_plane: f32,
    pub spread_across: f32,
}

impl LobeQuarter {
    fn mix(self, other: Self, t: f32) -> Self {
        let mix = |a: f32, b: f32| a + (b - a) * t;
        Self {
            centre: mix(self.centre, other.centre),
            spread_in_plane: mix(self.spread_in_plane, other.spread_in_plane),
            spread_across: mix(self.spread_across, other.spread_across),
        }
    }
}

/// `samples` (in-plane angle, across angle, weight) cut into four parts of equal weight by
/// the in-plane angle (sorted in place), each as a [`LobeQuarter`].
fn quarters(samples: &mut [(f32, f32, f32)]) -> [LobeQuarter; 4] {
    samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: f32 = samples.iter().map(|s| s.2).sum();
    // Sums of weight, weight x in-plane, weight x in-plane^2 and weight x across^2 per part.
    let mut sums = [[0.0f64; 4]; 4];
    let mut before = 0.0;
    for &(in_plane, across, weight) in samples.iter() {
        // The part of the sample's middle.
        let part = ((before + 0.5 * weight) / total * 4.0).clamp(0.0, 3.0) as usize;
        before += weight;
        let (a, b, w) = (in_plane as f64, across as f64, weight as f64);
        let sum = &mut sums[part];
        sum[0] += w;
        sum[1] += w * a;
        sum[2] += w * a * a;
        sum[3] += w * b * b;
    }
    sums.map(|[w, a, aa, bb]| {
        if w <= 0.0 {
            return LobeQuarter::default();
        }
        let centre = a / w;
        LobeQuarter {
            centre: centre as f32,
            spread_in_plane: (aa / w - centre * centre).max(0.0).sqrt() as f32,
            spread_across: (bb / w).sqrt() as f32,
        }
    })
}

/// The lobe at `LOBE_BINS` viewing angles, `cos = (i + 0.5) / LOBE_BINS` between the floor's
/// normal and the eye, from the same visible-normal samples the ground truth draws.
#[derive(Debug, Clone, PartialEq)]
pub struct LobeTable {
    pub bins: [Lobe; LOBE_BINS],
}

impl LobeTable {
    /// The table of `material` on a floor of constant `reflectivity` (used where the material
    /// has no Fresnel term).
    pub fn new(material: &GlossyMaterial, reflectivity: f32) -> Self {
        let ggx = material.ggx();
        let mut bins = [Lobe::default(); LOBE_BINS];
        let mut in_plane = Vec::with_capacity(LOBE_SAMPLES as usize);
        let mut across = Vec::with_capacity(LOBE_SAMPLES as usize);
        let mut weighted = Vec::with_capacity(LOBE_SAMPLES as usize);
        for (i, bin) in bins.iter_mut().enumerate() {
            let cos = (i as f32 + 0.5) / LOBE_BINS as f32;
            let v = Vec3::new((1.0 - cos * cos).sqrt(), 0.0, cos);
            let mirror = Vec3::new(-v.x, -v.y, v.z);
            // Across the plane of incidence, and in it at right angles to the mirror direction,
            // towards the normal: the axes the shaders build from the normal and the eye.
            let e_across = Vec3::Z.cross(v).normalize();
            let e_in_plane = e_across.cross(mirror);
            let mut albedo = 0.0;
            in_plane.clear();
            across.clear();
            weighted.clear();
            for s in 0..LOBE_SAMPLES {
                let h = ggx.sample_visible_normal(v, hammersley(s, LOBE_SAMPLES, Vec2::ZERO));
                let l = reflect(v, h);
                if l.z <= 0.0 {
                    continue;
                }
                let weight = material.reflectance(reflectivity, v.dot(h))
                    * ggx.masking_shadowing(v.z, l.z)
                    / ggx.masking(v.z);
                albedo += weight;
                let along = l.dot(mirror);
                let (a, b) = (l.dot(e_in_plane).atan2(along), l.dot(e_across).atan2(along));
                in_plane.push(a);
                across.push(b);
                weighted.push((a, b, weight));
            }
            *bin = Lobe {
                albedo: albedo / LOBE_SAMPLES as f32,
                spread_in_plane: interquartile_sigma(&mut in_plane),
                spread_across: interquartile_sigma(&mut across),
                shift: quantile(&mut in_plane, 0.5),
                quarters: quarters(&mut weighted),
            };
        }
        Self { bins }
    }

    /// The lobe at the viewing angle of cosine `cos`, interpolated linearly between bins and
    /// held at the outermost ones.
    pub fn at(&self, cos: f32) -> Lobe {
        let x = (cos * LOBE_BINS as f32 - 0.5).clamp(0.0, (LOBE_BINS - 1) as f32);
        let i = (x as usize).min(LOBE_BINS - 2);
        let t = x - i as f32;
        let (a, b) = (self.bins[i], self.bins[i + 1]);
        let mix = |a: f32, b: f32| a + (b - a) * t;
        Lobe {
            albedo: mix(a.albedo, b.albedo),
            spread_in_plane: mix(a.spread_in_plane, b.spread_in_plane),
            spread_across: mix(a.spread_across, b.spread_across),
            shift: mix(a.shift, b.shift),
            quarters: std::array::from_fn(|k| a.quarters[k].mix(b.quarters[k], t)),
        }
    }
}

/// The `q` quantile of `values` (sorted in place), interpolated; 0 for none.
fn quantile(values: &mut [f32], q: f32) -> f32 {
    if values.is_empty() {
        return 0.0;
    }
    values.sort_by(f32::total_cmp);
    let x = q * (values.len() - 1) as f32;
    let i = x as usize;
    let next = values[(i + 1).min(values.len() - 1)];
    values[i] + (next - values[i]) * (x - i as f32)
}

/// The sigma of the Gaussian with the interquartile range of `values`.
fn interquartile_sigma(values: &mut [f32]) -> f32 {
    (quantile(values, 0.75) - quantile(values, 0.25)) / 1.349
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

    /// For a small alpha the lobe is GGX's slope distribution doubled by the reflection: its
    /// normals' slope marginal has quartiles at +-alpha / sqrt(3), so their sigma is
    /// 2 alpha / (sqrt(3) 1.349), and the reflection turns twice as far as the normal: in the
    /// plane of incidence, and that times the viewing cosine across it. A mirror spreads nothing
    /// and reflects its reflectivity; more roughness spreads more.
    #[test]
    fn the_lobe_table_spreads_as_the_slope_distribution_predicts() {
        let expected_per_alpha = 2.0 * 2.0 / (3f32.sqrt() * 1.349);
        let material = |roughness| GlossyMaterial {
            roughness,
            fresnel_f0: None,
        };
        let mirror = LobeTable::new(&GlossyMaterial::MIRROR, 0.35);
        for bin in mirror.bins {
            assert_eq!(bin.spread_in_plane, 0.0);
            assert_eq!(bin.spread_across, 0.0);
            assert!((bin.albedo - 0.35).abs() < 1e-6, "{bin:?}");
        }
        let alpha: f32 = 0.02;
        let smooth = LobeTable::new(&material(alpha.sqrt()), 1.0);
        for cos in [0.3, 0.6, 0.9] {
            let lobe = smooth.at(cos);
            let in_plane = lobe.spread_in_plane / alpha;
            let across = lobe.spread_across / (alpha * cos);
            for (name, ratio) in [("in plane", in_plane), ("across", across)] {
                assert!(
                    (ratio / expected_per_alpha - 1.0).abs() < 0.15,
                    "cos {cos}, {name}: sigma / alpha {ratio:.3}, predicted {expected_per_alpha:.3}"
                );
            }
            assert!(lobe.albedo > 0.95 && lobe.albedo <= 1.0, "{lobe:?}");
        }
        let rough = LobeTable::new(&material(0.5), 1.0);
        for cos in [0.3, 0.6, 0.9] {
            assert!(rough.at(cos).spread_in_plane > 5.0 * smooth.at(cos).spread_in_plane);
        }
        // Interpolation lands on a bin's own value at its centre.
        assert_eq!(rough.at(0.5 / LOBE_BINS as f32), rough.bins[0]);
    }

    /// The lobe's quarters in the plane of incidence, which `texture@1-footprint` looks up:
    /// in order, the inner two a third of the lobe's sigma either side of the mirror direction
    /// for a small alpha (the inner quarters of a Gaussian stand at 0.32 sigma, of GGX's
    /// slopes, a Student t of two degrees, at 0.31), the outer two wider (the tails). A mirror's
    /// are all zero.
    #[test]
    fn the_lobe_quarters_stand_in_order_about_the_mirror_direction() {
        for bin in LobeTable::new(&GlossyMaterial::MIRROR, 1.0).bins {
            assert_eq!(bin.quarters, [LobeQuarter::default(); 4]);
        }
        let alpha: f32 = 0.02;
        let material = GlossyMaterial {
            roughness: alpha.sqrt(),
            fresnel_f0: None,
        };
        let table = LobeTable::new(&material, 1.0);
        for cos in [0.3, 0.6, 0.9] {
            let lobe = table.at(cos);
            let q = lobe.quarters;
            assert!(
                q.windows(2).all(|p| p[0].centre < p[1].centre),
                "cos {cos}: {q:?}"
            );
            for inner in [q[1], q[2]] {
                let ratio = inner.centre.abs() / lobe.spread_in_plane;
                assert!(
                    (0.24..=0.40).contains(&ratio),
                    "cos {cos}: an inner quarter {ratio:.3} sigma from the mirror direction"
                );
                assert!(q[0].spread_in_plane > inner.spread_in_plane);
                assert!(q[3].spread_in_plane > inner.spread_in_plane);
            }
        }
    }
}
