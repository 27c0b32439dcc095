//! Fits the linearly transformed cosines of `video_reflection::glossy::ltc` to our own lobe:
//! per roughness and viewing angle, the matrix whose transformed cosine is closest to the GGX
//! lobe the ground truth samples (`E[F G2 / G1]` over the visible normals), by Nelder and
//! Mead's simplex over three entries. `make ltc` runs it for the whole table
//! (`src/bin/fit_ltc.rs`).
//!
//! The distance minimised is the L1 distance between the two densities, `∫ |lobe - ltc|`:
//! twice the most any polygon's share of the lobe can be wrong by, which is what the renderer
//! uses the fit for. It is estimated from a fixed set of directions drawn half from each
//! density, weighted by the mixture's density: deterministic and smooth enough for the simplex.

use glam::{Mat3, Vec2, Vec3};
use video_reflection::glossy::ltc::{Ltc, LtcCell};
use video_reflection::glossy::{hammersley, reflect, Ggx};

/// Directions drawn from each density per evaluation of the distance.
const SAMPLES: u32 = 1024;

/// The lobe for one viewing angle, its densities normalised to integrate to 1.
struct Lobe {
    ggx: Ggx,
    v: Vec3,
    /// `E[G2 / G1]`: the lobe's integral before normalising.
    albedo: f32,
}

impl Lobe {
    fn new(ggx: Ggx, theta: f32) -> Self {
        let v = Vec3::new(theta.sin(), 0.0, theta.cos());
        let mut lobe = Self {
            ggx,
            v,
            albedo: 1.0,
        };
        let (albedo, _, _) = lobe.moments();
        lobe.albedo = albedo;
        lobe
    }

    /// `E[G2 / G1]`, `E[G2 / G1 (1 - v.h)^5]` and the weighted mean direction, over the visible
    /// normals.
    fn moments(&self) -> (f32, f32, Vec3) {
        let n = 1 << 14;
        let (mut albedo, mut fresnel, mut mean) = (0.0f64, 0.0f64, Vec3::ZERO);
        for i in 0..n {
            let h = self
                .ggx
                .sample_visible_normal(self.v, hammersley(i, n, Vec2::ZERO));
            let l = reflect(self.v, h);
            if l.z <= 0.0 {
                continue;
            }
            let weight = self.ggx.masking_shadowing(self.v.z, l.z) / self.ggx.masking(self.v.z);
            albedo += f64::from(weight);
            fresnel += f64::from(weight * (1.0 - self.v.dot(h).clamp(0.0, 1.0)).powi(5));
            mean += weight * l;
        }
        let n = f64::from(n);
        ((albedo / n) as f32, (fresnel / n) as f32, mean.normalize())
    }

    /// The normalised lobe's density at `l`, and the density the visible normals draw `l` with.
    fn density_and_pdf(&self, l: Vec3) -> (f32, f32) {
        let h = (self.v + l).normalize_or_zero();
        if h == Vec3::ZERO || self.v.dot(h) <= 0.0 || h.z <= 0.0 {
            return (0.0, 0.0);
        }
        // pdf = G1(v) D(h) / (4 v.z); the lobe is the same with G2 for G1, over its albedo.
        let d = self.ggx.distribution(h);
        let pdf = self.ggx.masking(self.v.z) * d / (4.0 * self.v.z);
        if l.z <= 0.0 {
            return (0.0, pdf);
        }
        let density = self.ggx.masking_shadowing(self.v.z, l.z) * d / (4.0 * self.v.z);
        (density / self.albedo, pdf)
    }

    /// `∫ |lobe - ltc|` over the sphere.
    fn distance(&self, ltc: &Ltc) -> f32 {
        let mut sum = 0.0f64;
        for i in 0..SAMPLES {
            let u = hammersley(i, SAMPLES, Vec2::ZERO);
            let from_lobe = reflect(self.v, self.ggx.sample_visible_normal(self.v, u));
            for l in [from_lobe, ltc.sample(u)] {
                let (lobe, pdf) = self.density_and_pdf(l);
                let cosine = ltc.density(l);
                let mixture = 0.5 * (pdf + cosine);
                if mixture > 0.0 {
                    sum += f64::from((lobe - cosine).abs() / mixture);
                }
            }
        }
        (sum / f64::from(2 * SAMPLES)) as f32
    }
}

/// The free entries of a matrix of the lobe's symmetry (about the plane of incidence).
pub const PARAMS: usize = 4;

/// The cosine's matrix for `params` (the x and y scales, and the shears of x by z and of z by
/// x) in the frame whose z is the lobe's mean direction `mean` (in the xz plane).
fn matrix(params: [f32; PARAMS], mean: Vec3) -> Mat3 {
    let z = Vec3::new(mean.x, 0.0, mean.z).normalize();
    let x = Vec3::new(z.z, 0.0, -z.x);
    let frame = Mat3::from_cols(x, Vec3::Y, z);
    let shape = Mat3::from_cols(
        Vec3::new(params[0].abs().max(1e-5), 0.0, params[3]),
        Vec3::new(0.0, params[1].abs().max(1e-5), 0.0),
        Vec3::new(params[2], 0.0, 1.0),
    );
    frame * shape
}

/// One cell's fit.
#[derive(Debug, Clone, Copy)]
pub struct Fit {
    pub roughness: f32,
    /// Radians from the normal.
    pub angle: f32,
    pub cell: LtcCell,
    /// `∫ |lobe - ltc|` of the fit, in [0, 2].
    pub distance: f32,
    /// The simplex's parameters, the next angle's start.
    pub params: [f32; PARAMS],
}

/// The parameters a cell at `roughness` starts from, looking straight down: an isotropic
/// cosine as narrow as the lobe.
pub fn straight_down_start(roughness: f32) -> [f32; PARAMS] {
    let alpha = Ggx::from_roughness(roughness).alpha;
    [alpha.max(1e-3), alpha.max(1e-3), 0.0, 0.0]
}

/// Fits the cell at `roughness` and `angle`, the simplex starting at `start` (the previous
/// angle's fit).
pub fn fit(roughness: f32, angle: f32, start: [f32; PARAMS]) -> Fit {
    let lobe = Lobe::new(Ggx::from_roughness(roughness), angle);
    let (albedo, fresnel, mean) = lobe.moments();
    let distance_of = |p: [f32; PARAMS]| {
        lobe.distance(&Ltc {
            inverse: matrix(p, mean).inverse(),
        })
    };
    // Restarted once from its result: a simplex that has collapsed along a valley stalls.
    let (first, _) = nelder_mead(distance_of, start, 600);
    let (params, distance) = nelder_mead(distance_of, first, 600);
    let inverse = matrix(params, mean).inverse();
    let scale = 1.0 / inverse.y_axis.y;
    Fit {
        roughness,
        angle,
        cell: LtcCell {
            m00: inverse.x_axis.x * scale,
            m02: inverse.z_axis.x * scale,
            m20: inverse.x_axis.z * scale,
            m22: inverse.z_axis.z * scale,
            albedo,
            fresnel,
        },
        distance,
        params,
    }
}

/// Nelder and Mead's downhill simplex in `N` dimensions, with the usual coefficients
/// (reflection 1, expansion 2, contraction and shrink 1/2), from a simplex a tenth of the start
/// wide (each parameter at least 0.01): the best point and its value. Four parameters and a
/// smooth, cheap function do not need an optimisation crate's machinery (or its build time).
pub fn nelder_mead<const N: usize>(
    f: impl Fn([f32; N]) -> f32,
    start: [f32; N],
    iterations: usize,
) -> ([f32; N], f32) {
    let mut simplex: Vec<([f32; N], f32)> = (0..=N)
        .map(|k| {
            let mut p = start;
            if k > 0 {
                p[k - 1] += (0.1 * p[k - 1].abs()).max(0.01);
            }
            (p, f(p))
        })
        .collect();
    let along =
        |a: [f32; N], b: [f32; N], t: f32| std::array::from_fn(|i| a[i] + (b[i] - a[i]) * t);
    for _ in 0..iterations {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let worst = simplex[N];
        let centroid: [f32; N] =
            std::array::from_fn(|i| simplex[..N].iter().map(|p| p.0[i]).sum::<f32>() / N as f32);
        let reflected = along(centroid, worst.0, -1.0);
        let fr = f(reflected);
        if fr < simplex[0].1 {
            let expanded = along(centroid, worst.0, -2.0);
            let fe = f(expanded);
            simplex[N] = if fe < fr {
                (expanded, fe)
            } else {
                (reflected, fr)
            };
        } else if fr < simplex[N - 1].1 {
            simplex[N] = (reflected, fr);
        } else {
            let contracted = along(centroid, worst.0, 0.5);
            let fc = f(contracted);
            if fc < worst.1 {
                simplex[N] = (contracted, fc);
            } else {
                let best = simplex[0].0;
                for vertex in simplex.iter_mut().skip(1) {
                    let p = along(best, vertex.0, 0.5);
                    *vertex = (p, f(p));
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    simplex[0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_simplex_finds_a_bowls_bottom() {
        let (p, value) = nelder_mead(
            |p| (p[0] - 1.0).powi(2) + 2.0 * (p[1] + 0.5).powi(2) + (p[2] - 0.25).powi(2),
            [0.0, 0.0, 0.0],
            300,
        );
        assert!(value < 1e-8, "{p:?} {value}");
    }

    /// At high roughness and looking straight down the lobe is close to a cosine: the fit comes
    /// close, the distance well under what an untouched start leaves.
    #[test]
    fn a_fit_improves_on_its_start() {
        let start = straight_down_start(0.5);
        let lobe = Lobe::new(Ggx::from_roughness(0.5), 0.6);
        let (_, _, mean) = lobe.moments();
        let before = lobe.distance(&Ltc {
            inverse: matrix(start, mean).inverse(),
        });
        let after = fit(0.5, 0.6, start).distance;
        assert!(after < 0.5 * before && after < 0.2, "{before} to {after}");
    }
}
