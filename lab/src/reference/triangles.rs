//! A user's triangles (a glTF scene's, `Scene::imported`) for the ray tracer: the nearest
//! front face along a ray, with the normal and colour the GPU interpolates there, the colour
//! times its base colour image's texel (the layers the GPU samples, filtered bilinearly at
//! their first level: exact where a texel covers a pixel or more).
//!
//! Natively a BVH finds it (obvhs's BVH2, built once per scene: a million triangles trace in
//! about the time a hundred did by a loop). In wasm every triangle is tried in turn: obvhs's
//! builder reads `std::time::Instant`, which panics on wasm32-unknown-unknown, and the
//! in-page benchmark traces only the built-in room, which has no imported triangles. Both
//! paths call the same intersection and keep the nearest hit, so they find the same one.

use glam::{Vec2, Vec3};

use video_reflection::scene::{BaseColourLayers, ImportedSolids};

/// One triangle, its vertices counter-clockwise seen from its front.
#[derive(Debug, Clone, Copy)]
struct Triangle {
    a: Vec3,
    ab: Vec3,
    ac: Vec3,
    normals: [Vec3; 3],
    colours: [Vec3; 3],
    uvs: [Vec2; 3],
    /// Its base colour image: a layer of `Triangles::images`.
    image: u32,
    /// Numbered as `SceneMeshes::objects` numbers the imported objects.
    object: usize,
}

/// The surface found along a ray.
#[derive(Debug, Clone, Copy)]
pub(super) struct TriangleHit {
    pub distance: f32,
    /// The vertex normals interpolated (not normalised: the shader normalises).
    pub normal: Vec3,
    /// The vertex colours interpolated, linear RGB.
    pub albedo: Vec3,
    pub object: usize,
}

pub(super) struct Triangles {
    triangles: Vec<Triangle>,
    images: BaseColourLayers,
    #[cfg(not(target_arch = "wasm32"))]
    bvh: Option<obvhs::bvh2::Bvh2>,
}

impl Triangles {
    /// Every triangle of the objects that have any, numbered in order from 0.
    pub fn new(solids: &ImportedSolids) -> Self {
        let mut triangles = Vec::new();
        let images = solids.base_colour_layers();
        let drawn = solids.objects.iter().filter(|o| !o.indices.is_empty());
        for (object, solid) in drawn.enumerate() {
            for corner in solid.indices.chunks_exact(3) {
                let vertex = |k: usize| solid.vertices[corner[k] as usize];
                let position = |k: usize| Vec3::from(vertex(k).position);
                let a = position(0);
                triangles.push(Triangle {
                    a,
                    ab: position(1) - a,
                    ac: position(2) - a,
                    normals: [0, 1, 2].map(|k| Vec3::from(vertex(k).normal)),
                    colours: [0, 1, 2].map(|k| Vec3::from(vertex(k).color)),
                    uvs: [0, 1, 2].map(|k| Vec2::from(vertex(k).uv)),
                    image: vertex(0).image,
                    object,
                });
            }
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            let bvh = (!triangles.is_empty()).then(|| {
                let bounds: Vec<obvhs::triangle::Triangle> = triangles
                    .iter()
                    .map(|t| obvhs::triangle::Triangle {
                        v0: t.a.into(),
                        v1: (t.a + t.ab).into(),
                        v2: (t.a + t.ac).into(),
                    })
                    .collect();
                obvhs::bvh2::builder::build_bvh2_from_tris(
                    &bounds,
                    obvhs::BvhBuildParams::medium_build(),
                    &mut std::time::Duration::default(),
                )
            });
            Triangles {
                triangles,
                images,
                bvh,
            }
        }
        #[cfg(target_arch = "wasm32")]
        Triangles { triangles, images }
    }

    /// The nearest front face hit at a ray distance strictly within `range`.
    pub fn nearest(&self, origin: Vec3, direction: Vec3, range: (f32, f32)) -> Option<TriangleHit> {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let bvh = self.bvh.as_ref()?;
            let ray = obvhs::ray::Ray::new(origin.into(), direction.into(), range.0, range.1);
            // The traversal keeps a hit only when it is nearer than every one before (`ray.tmax`
            // shrinks to it), so the last one kept here is the nearest.
            let mut nearest: Option<(f32, Vec3, &Triangle)> = None;
            bvh.ray_traverse(ray, &mut obvhs::ray::RayHit::none(), |ray, id| {
                let triangle = &self.triangles[bvh.primitive_indices[id] as usize];
                match intersect(triangle, origin, direction) {
                    Some((t, weights)) if t > ray.tmin && t < ray.tmax => {
                        nearest = Some((t, weights, triangle));
                        t
                    }
                    _ => f32::INFINITY,
                }
            });
            nearest.map(|(t, weights, triangle)| self.surface(triangle, t, weights))
        }
        #[cfg(target_arch = "wasm32")]
        {
            let mut best: Option<(f32, Vec3, &Triangle)> = None;
            for triangle in &self.triangles {
                if let Some((t, weights)) = intersect(triangle, origin, direction) {
                    if t > range.0 && t < range.1 && best.is_none_or(|(b, ..)| t < b) {
                        best = Some((t, weights, triangle));
                    }
                }
            }
            best.map(|(t, weights, triangle)| self.surface(triangle, t, weights))
        }
    }
    fn surface(&self, triangle: &Triangle, distance: f32, weights: Vec3) -> TriangleHit {
        let mix = |v: [Vec3; 3]| v[0] * weights.x + v[1] * weights.y + v[2] * weights.z;
        let [a, b, c] = triangle.uvs;
        let uv = a * weights.x + b * weights.y + c * weights.z;
        let image = if triangle.image == 0 {
            Vec3::ONE
        } else {
            self.images.sample(triangle.image, uv)
        };
        TriangleHit {
            distance,
            normal: mix(triangle.normals),
            albedo: mix(triangle.colours) * image,
            object: triangle.object,
        }
    }
}

/// Möller and Trumbore's test, front faces only (as the GPU culls back faces): the ray
/// distance and the barycentric weights of the three vertices.
fn intersect(triangle: &Triangle, origin: Vec3, direction: Vec3) -> Option<(f32, Vec3)> {
    let p = direction.cross(triangle.ac);
    let determinant = triangle.ab.dot(p);
    // Positive for a front face: the ray runs against ab x ac.
    if determinant <= 0.0 {
        return None;
    }
    let to_origin = origin - triangle.a;
    let u = to_origin.dot(p) / determinant;
    let q = to_origin.cross(triangle.ab);
    let v = direction.dot(q) / determinant;
    if u < 0.0 || v < 0.0 || u + v > 1.0 {
        return None;
    }
    let distance = triangle.ac.dot(q) / determinant;
    Some((distance, Vec3::new(1.0 - u - v, u, v)))
}
