//! Ground truth: a ray tracer on the CPU, independent of the GPU path, that every method is
//! scored against. One ray per pixel centre through the same camera; at the floor the ray is
//! reflected exactly and traced again; the video is sampled with the same bilinear filter (on
//! linear values, as an sRGB texture is); colours blend with the same reflectivity and are lit
//! by the same model as `shaders/common.wgsl`. Pillars are true cylinders (the GPU draws their
//! tessellation, a sub-pixel difference at the scene's budgets). A glTF scene's triangles are
//! traced as they are, through a BVH ([`triangles`]).

use glam::{Vec2, Vec3};

use video_reflection::geometry::Rect3;

use crate::glossy::{hammersley, reflect, GlossyMaterial};
use video_reflection::scene::{Scene, BACKGROUND};

mod triangles;

use triangles::Triangles;

/// One video frame: sRGB RGBA8, top row first.
#[derive(Debug, Clone, Copy)]
pub struct VideoFrame<'a> {
    pub width: u32,
    pub height: u32,
    pub rgba: &'a [u8],
}

impl VideoFrame<'_> {
    /// Bilinear filtering of linear values with clamp-to-edge, at texture coordinate `uv`.
    pub fn sample(&self, uv: Vec2) -> Vec3 {
        let (w, h) = (self.width as i64, self.height as i64);
        let x = uv.x * self.width as f32 - 0.5;
        let y = uv.y * self.height as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let texel = |dx: i64, dy: i64| {
            let tx = (x0 as i64 + dx).clamp(0, w - 1);
            let ty = (y0 as i64 + dy).clamp(0, h - 1);
            let i = 4 * (ty * w + tx) as usize;
            Vec3::new(
                srgb_to_linear(self.rgba[i]),
                srgb_to_linear(self.rgba[i + 1]),
                srgb_to_linear(self.rgba[i + 2]),
            )
        };
        let top = texel(0, 0).lerp(texel(1, 0), fx);
        let bottom = texel(0, 1).lerp(texel(1, 1), fx);
        top.lerp(bottom, fy)
    }
}

/// sRGB's transfer functions, the renderer's own (its base colour images use them).
pub use video_reflection::scene::{linear_to_srgb, srgb_to_linear};

/// What a ray can hit: one-sided (front faces only, as the GPU culls back faces).
#[derive(Debug, Clone, Copy)]
enum Shape {
    /// A parallelogram: corner, two edges; the front is `edge_u x edge_v`.
    Quad {
        corner: Vec3,
        edge_u: Vec3,
        edge_v: Vec3,
    },
    /// The outside of a vertical cylinder's side.
    CylinderSide {
        base: Vec3,
        radius: f32,
        height: f32,
    },
    /// A horizontal disc facing up.
    Disc { centre: Vec3, radius: f32 },
}

#[derive(Debug, Clone, Copy)]
enum Surface {
    Lit(Vec3),
    /// The screen of that index in [`Scene::screens`]' order.
    Screen(usize),
}

struct Hit {
    distance: f32,
    point: Vec3,
    normal: Vec3,
    surface: Surface,
    /// The object hit, numbered as `SceneMeshes::objects`; `None` for the screen.
    object: Option<usize>,
}

/// The scene as ray-traceable shapes, built once.
pub struct ReferenceScene<'a> {
    scene: &'a Scene,
    /// Every mirror's rectangle and material, in [`Scene::mirrors`]' order; none in a scene
    /// without a mirror (whose floor is a placeholder).
    mirrors: Vec<(Rect3, &'a video_reflection::scene::Floor)>,
    /// Each shape with its surface and its object (see [`Hit::object`]).
    shapes: Vec<(Shape, Surface, Option<usize>)>,
    /// A glTF scene's triangles, drawn instead of the room's walls, benches and pillars.
    triangles: Option<Triangles>,
    /// Every screen's shape, in [`Scene::screens`]' order (also among `shapes`).
    screens: Vec<Shape>,
    light: Vec3,
}

impl<'a> ReferenceScene<'a> {
    pub fn new(scene: &'a Scene) -> Result<Self, video_reflection::SceneError> {
        scene.validate()?;
        let mirrors = if scene.mirror_absent {
            Vec::new()
        } else {
            scene
                .mirror_rects()?
                .into_iter()
                .zip(scene.mirrors())
                .collect()
        };
        let quad = |c: [Vec3; 4]| Shape::Quad {
            corner: c[0],
            edge_u: c[1] - c[0],
            edge_v: c[3] - c[0],
        };
        // Objects numbered in the meshes' order: walls, benches, pillars; or a glTF scene's
        // objects, which the renderer draws in their place.
        let mut shapes = Vec::new();
        let mut objects = 0..;
        let triangles = scene.imported.as_deref().map(Triangles::new);
        if triangles.is_none() {
            for wall in scene.room.walls() {
                let object = objects.next();
                shapes.push((quad(wall), Surface::Lit(scene.room.wall_color), object));
            }
            for bench in &scene.benches {
                let object = objects.next();
                for face in bench.faces() {
                    shapes.push((quad(face), Surface::Lit(bench.color), object));
                }
            }
            for p in &scene.pillars {
                let object = objects.next();
                let side = Shape::CylinderSide {
                    base: p.base,
                    radius: p.radius,
                    height: p.height,
                };
                let cap = Shape::Disc {
                    centre: p.base + Vec3::Y * p.height,
                    radius: p.radius,
                };
                shapes.push((side, Surface::Lit(p.color), object));
                shapes.push((cap, Surface::Lit(p.color), object));
            }
        }
        // Top-left, bottom-left, top-right: the front (u x v) faces the viewer.
        let screens: Vec<Shape> = scene
            .screens()
            .map(|screen| {
                let [tl, tr, _, bl] = screen.corners;
                Shape::Quad {
                    corner: tl,
                    edge_u: bl - tl,
                    edge_v: tr - tl,
                }
            })
            .collect();
        for (i, &screen) in screens.iter().enumerate() {
            shapes.push((screen, Surface::Screen(i), None));
        }
        Ok(Self {
            scene,
            mirrors,
            shapes,
            triangles,
            screens,
            light: scene.light.direction.normalize_or(Vec3::Y),
        })
    }

    /// The nearest screen a ray meets, as (distance, its index), whatever else is in the way.
    fn screen_hit(&self, origin: Vec3, direction: Vec3) -> Option<(f32, usize)> {
        self.screens
            .iter()
            .enumerate()
            .filter_map(|(i, &screen)| intersect(screen, origin, direction).map(|(d, _)| (d, i)))
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    fn lit(&self, albedo: Vec3, normal: Vec3) -> Vec3 {
        let ambient = self.scene.light.ambient;
        albedo * (ambient + (1.0 - ambient) * normal.dot(self.light).max(0.0))
    }

    /// A mirror's own lit colour at `point`: one-metre tiles of two shades, by the two world
    /// axes nearest its plane (as `tile_albedo` in `shaders/common.wgsl`).
    fn mirror_colour(&self, mirror: usize, point: Vec3) -> Vec3 {
        let (rect, material) = &self.mirrors[mirror];
        let normal = rect.plane().normal();
        let n = normal.abs();
        let along = if n.x >= n.y && n.x >= n.z {
            Vec2::new(point.y, point.z)
        } else if n.z > n.y {
            Vec2::new(point.x, point.y)
        } else {
            Vec2::new(point.x, point.z)
        };
        let tile = along.x.floor() + along.y.floor();
        let checker = tile - 2.0 * (tile * 0.5).floor();
        self.lit(material.color * (0.8 + 0.2 * checker), normal)
    }

    /// Where `point` is on screen `screen`'s video.
    fn screen_uv(&self, screen: usize, point: Vec3) -> Vec2 {
        let corners = self.scene.screens().nth(screen).map(|s| s.corners);
        let [tl, tr, _, bl] = corners.expect("a screen of the scene");
        let (across, down) = (tr - tl, bl - tl);
        Vec2::new(
            (point - tl).dot(across) / across.length_squared(),
            (point - tl).dot(down) / down.length_squared(),
        )
    }

    fn nearest(&self, origin: Vec3, direction: Vec3, range: (f32, f32)) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        for &(shape, surface, object) in &self.shapes {
            if let Some((distance, normal)) = intersect(shape, origin, direction) {
                let within = distance > range.0 && distance < range.1;
                if within && best.as_ref().is_none_or(|b| distance < b.distance) {
                    best = Some(Hit {
                        distance,
                        point: origin + direction * distance,
                        normal,
                        surface,
                        object,
                    });
                }
            }
        }
        // Only a triangle nearer than the nearest shape can be seen.
        let limit = best.as_ref().map_or(range.1, |b| b.distance);
        let triangle = self
            .triangles
            .as_ref()
            .and_then(|t| t.nearest(origin, direction, (range.0, limit)));
        if let Some(t) = triangle {
            best = Some(Hit {
                distance: t.distance,
                point: origin + direction * t.distance,
                normal: t.normal.normalize_or_zero(),
                surface: Surface::Lit(t.albedo),
                object: Some(t.object),
            });
        }
        best
    }

    fn shade(&self, hit: &Hit, video: &VideoFrame) -> Vec3 {
        match hit.surface {
            Surface::Lit(albedo) => self.lit(albedo, hit.normal),
            Surface::Screen(screen) => video.sample(self.screen_uv(screen, hit.point)),
        }
    }

    /// The nearest mirror whose front a ray meets within its rectangle, but `except`, as
    /// (distance, point, mirror); a scene without a mirror has none.
    fn mirror_hit(
        &self,
        origin: Vec3,
        direction: Vec3,
        except: Option<usize>,
    ) -> Option<(f32, Vec3, usize)> {
        let hits = self
            .mirrors
            .iter()
            .enumerate()
            .filter_map(|(i, (rect, _))| {
                let plane = rect.plane();
                let facing = direction.dot(plane.normal());
                if Some(i) == except || facing >= 0.0 {
                    return None;
                }
                let distance = -plane.signed_distance(origin) / facing;
                let point = origin + direction * distance;
                let local = rect.local(point);
                let half = rect.half_size();
                (distance > 0.0 && local.x.abs() <= half.x && local.y.abs() <= half.y)
                    .then_some((distance, point, i))
            });
        hits.min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// What a primary ray sees first within the ray distances `range`: a mirror (`Ok`, the
    /// point and which mirror) or something else (`Err`, if anything).
    fn first_seen(
        &self,
        origin: Vec3,
        direction: Vec3,
        range: (f32, f32),
    ) -> Result<(Vec3, usize), Option<Hit>> {
        let object = self.nearest(origin, direction, range);
        match self.mirror_hit(origin, direction, None) {
            Some((distance, point, mirror))
                if distance > range.0
                    && distance < range.1
                    && object.as_ref().is_none_or(|o| distance < o.distance) =>
            {
                Ok((point, mirror))
            }
            _ => Err(object),
        }
    }

    /// The unit normal of mirror `mirror`.
    fn mirror_normal(&self, mirror: usize) -> Vec3 {
        self.mirrors[mirror].0.plane().normal()
    }

    /// The linear colour mirror `mirror` reflects from `point` along `direction`: the nearest
    /// object or screen, or another mirror's own colour (one bounce), or the background.
    fn reflected(
        &self,
        mirror: usize,
        point: Vec3,
        direction: Vec3,
        far: f32,
        video: &VideoFrame,
    ) -> Vec3 {
        let object = self.nearest(point, direction, (1e-4, far));
        let other = self
            .mirror_hit(point, direction, Some(mirror))
            .filter(|&(distance, _, _)| distance > 1e-4 && distance < far);
        match (object, other) {
            (object, Some((distance, at, other)))
                if object.as_ref().is_none_or(|o| distance < o.distance) =>
            {
                self.mirror_colour(other, at)
            }
            (object, _) => object.map_or(BACKGROUND, |hit| self.shade(&hit, video)),
        }
    }

    /// The linear colour seen along a primary ray, hits limited to the ray distances
    /// (near, far) that match the GPU's clip planes.
    fn trace(
        &self,
        origin: Vec3,
        direction: Vec3,
        near: f32,
        far: f32,
        video: &VideoFrame,
    ) -> Vec3 {
        match self.first_seen(origin, direction, (near, far)) {
            Ok((point, mirror)) => {
                let own = self.mirror_colour(mirror, point);
                let reflected_direction = mirrored(direction, self.mirror_normal(mirror));
                let mirrored = self.reflected(mirror, point, reflected_direction, far, video);
                let r = self.mirrors[mirror].1.reflectivity;
                own * (1.0 - r) + mirrored * r
            }
            Err(object) => object.map_or(BACKGROUND, |hit| self.shade(&hit, video)),
        }
    }

    /// Per pixel: whether a mirror is what the eye sees there (which one), whether its
    /// mirror direction there meets a screen (the screens' reflection, occluders ignored),
    /// and whether it first meets another mirror.
    pub fn regions(&self, size: (u32, u32)) -> Regions {
        let mut regions = Regions::default();
        self.for_each_ray(size, |origin, direction, near, far| {
            let seen = self.first_seen(origin, direction, (near, far)).ok();
            let (mut reflects_screen, mut reflects_mirror) = (false, false);
            if let Some((point, mirror)) = seen {
                let reflected = mirrored(direction, self.mirror_normal(mirror));
                reflects_screen = self.screen_hit(point, reflected).is_some();
                let object = self.nearest(point, reflected, (1e-4, far));
                reflects_mirror =
                    self.mirror_hit(point, reflected, Some(mirror))
                        .is_some_and(|(d, _, _)| {
                            d > 1e-4 && d < far && object.is_none_or(|o| d < o.distance)
                        });
            }
            regions.floor.push(seen.is_some());
            regions.mirror.push(seen.map(|(_, mirror)| mirror));
            regions.reflection.push(reflects_screen);
            regions.mirror_in_mirror.push(reflects_mirror);
        });
        regions
    }

    /// The pixels of [`Regions::reflection`] at least `edge` pixels from its edge (a square
    /// of side `2 edge + 1` around each lies inside it): where a ray through a pixel centre and
    /// a rasterised edge cannot disagree.
    pub fn inner_reflection(&self, size: (u32, u32), edge: usize) -> Vec<bool> {
        crate::metrics::eroded(&self.regions(size).reflection, size, edge)
    }

    /// The objects (numbered as `SceneMeshes::objects`) whose mirror images hide part of the
    /// screens' reflection in a `size` pixel image: at some pixel of the reflection region
    /// (see [`ReferenceScene::regions`]), the mirrored line of sight meets them before the
    /// screen.
    pub fn objects_hiding_the_reflection(
        &self,
        size: (u32, u32),
    ) -> std::collections::BTreeSet<usize> {
        let mut hiding = std::collections::BTreeSet::new();
        self.for_each_ray(size, |origin, direction, near, far| {
            let floor = self.first_seen(origin, direction, (near, far)).ok();
            if let Some((point, mirror)) = floor {
                let reflected = mirrored(direction, self.mirror_normal(mirror));
                if self.screen_hit(point, reflected).is_some() {
                    let first = self.nearest(point, reflected, (1e-4, far));
                    hiding.extend(first.and_then(|hit| hit.object));
                }
            }
        });
        hiding
    }

    /// Per pixel, the object (numbered as `SceneMeshes::objects`) the eye sees there: the one
    /// hit directly, or where the floor is seen, the one its mirror direction meets; `None`
    /// for the screen, the floor's own colour, or nothing.
    pub fn objects_seen(&self, size: (u32, u32)) -> Vec<Option<usize>> {
        let mut seen = Vec::new();
        self.for_each_ray(size, |origin, direction, near, far| {
            let hit = match self.first_seen(origin, direction, (near, far)) {
                Ok((point, mirror)) => {
                    let n = self.mirror_normal(mirror);
                    self.nearest(point, mirrored(direction, n), (1e-4, far))
                }
                Err(object) => object,
            };
            seen.push(hit.and_then(|h| h.object));
        });
        seen
    }

    /// Calls `f(origin, direction, near, far)` for each pixel centre's ray, rows top first.
    fn for_each_ray(&self, size: (u32, u32), mut f: impl FnMut(Vec3, Vec3, f32, f32)) {
        let rays = PixelRays::new(&self.scene.camera, size);
        for pixel in 0..size.0 * size.1 {
            let (origin, direction, near, far) = rays.at(pixel);
            f(origin, direction, near, far);
        }
    }

    /// `f(pixel, origin, direction, near, far)` for each pixel centre's ray, in rows top
    /// first: natively on every core (rayon), each pixel computed alone, so the image is the
    /// same bits on any number of threads; in wasm on the one thread.
    fn map_rays<T: Send>(
        &self,
        size: (u32, u32),
        f: impl Fn(u32, Vec3, Vec3, f32, f32) -> T + Sync + Send,
    ) -> Vec<T> {
        let rays = PixelRays::new(&self.scene.camera, size);
        let one = |pixel: u32| {
            let (origin, direction, near, far) = rays.at(pixel);
            f(pixel, origin, direction, near, far)
        };
        #[cfg(not(target_arch = "wasm32"))]
        {
            use rayon::prelude::*;
            (0..size.0 * size.1).into_par_iter().map(one).collect()
        }
        #[cfg(target_arch = "wasm32")]
        {
            (0..size.0 * size.1).map(one).collect()
        }
    }

    /// The whole image as sRGB RGBA8, top row first.
    pub fn render(&self, size: (u32, u32), video: &VideoFrame) -> Vec<u8> {
        self.map_rays(size, |_, origin, direction, near, far| {
            opaque_srgb(self.trace(origin, direction, near, far, video))
        })
        .concat()
    }
}

/// How the glossy ground truth integrates each floor pixel's lobe.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GlossySampling {
    /// Visible normals drawn per floor pixel (one for a mirror, whose lobe is one direction).
    pub samples: u32,
    /// Seeds each pixel's shift of the sample set: another seed, another estimate.
    pub seed: u32,
}

impl ReferenceScene<'_> {
    /// The images with the floor of `material`: at each floor pixel the specular lobe is
    /// integrated by sampling the normals the eye sees ([`crate::glossy`]), each sample's
    /// reflected ray traced into the scene and weighted `F G2 / G1`; the floor's own lit colour
    /// keeps what the lobe does not reflect. Deterministic for a `sampling`. For a mirror
    /// material `full` is [`ReferenceScene::render`], to the bit.
    pub fn render_glossy(
        &self,
        size: (u32, u32),
        video: &VideoFrame,
        material: &GlossyMaterial,
        sampling: GlossySampling,
    ) -> GlossyImages {
        let seed = crate::glossy::hash(sampling.seed);
        let pixels = self.map_rays(size, |pixel, origin, direction, near, far| {
            let (full, screen_only) = match self.first_seen(origin, direction, (near, far)) {
                Ok((point, mirror)) => {
                    let shift = crate::glossy::shift_for(pixel ^ seed);
                    // Only the floor may be rough.
                    let material = if mirror == 0 {
                        material
                    } else {
                        &GlossyMaterial::MIRROR
                    };
                    let at = (mirror, point);
                    self.glossy_floor(at, direction, far, video, material, sampling, shift)
                }
                Err(object) => {
                    let seen = object.map_or(BACKGROUND, |hit| self.shade(&hit, video));
                    (seen, seen)
                }
            };
            (opaque_srgb(full), opaque_srgb(screen_only))
        });
        GlossyImages {
            full: pixels.iter().flat_map(|(full, _)| *full).collect(),
            screen_only: pixels.iter().flat_map(|(_, screen)| *screen).collect(),
        }
    }

    /// The linear colour of mirror `at.0` at point `at.1`, seen along `direction`: in the
    /// scene, and with the screen alone reflected (see [`GlossyImages::screen_only`]).
    #[allow(
        clippy::too_many_arguments,
        reason = "one pixel's whole context; a struct would be built per pixel for nothing"
    )]
    fn glossy_floor(
        &self,
        (mirror, point): (usize, Vec3),
        direction: Vec3,
        far: f32,
        video: &VideoFrame,
        material: &GlossyMaterial,
        sampling: GlossySampling,
        shift: Vec2,
    ) -> (Vec3, Vec3) {
        let plane = self.mirrors[mirror].0.plane();
        let n = plane.normal();
        let own = self.mirror_colour(mirror, point);
        let (x, y) = plane.axes();
        let to_eye = -direction;
        let v = Vec3::new(to_eye.dot(x), to_eye.dot(y), to_eye.dot(n));
        let ggx = material.ggx();
        let perfect = ggx.alpha == 0.0;
        let count = if perfect { 1 } else { sampling.samples.max(1) };
        let reflectivity = self.mirrors[mirror].1.reflectivity;
        let (mut weight, mut light) = (0.0, Vec3::ZERO);
        let (mut screen_weight, mut screen_light) = (0.0, Vec3::ZERO);
        for i in 0..count {
            let h = ggx.sample_visible_normal(v, hammersley(i, count, shift));
            let l = reflect(v, h);
            if l.z <= 0.0 {
                continue;
            }
            let w = material.reflectance(reflectivity, v.dot(h)) * ggx.masking_shadowing(v.z, l.z)
                / ggx.masking(v.z);
            // A mirror's one ray through `mirrored`, as `trace` casts it: the two agree to the bit.
            let world = if perfect {
                mirrored(direction, n)
            } else {
                l.x * x + l.y * y + l.z * n
            };
            let seen = self.reflected(mirror, point, world, far, video);
            weight += w;
            light += seen * w;
            if let Some((distance, screen)) = self.screen_hit(point, world) {
                let on_screen = video.sample(self.screen_uv(screen, point + world * distance));
                screen_weight += w;
                screen_light += on_screen * w;
            }
        }
        let count = count as f32;
        (
            own * (1.0 - weight / count) + light / count,
            own * (1.0 - screen_weight / count) + screen_light / count,
        )
    }
}

/// The glossy ground truth's two images of one set of samples (sRGB RGBA8, top row first).
#[derive(Debug, Clone, PartialEq)]
pub struct GlossyImages {
    /// The scene as it is.
    pub full: Vec<u8>,
    /// The floor reflecting the screens alone, as if the room held nothing else (so nothing
    /// but a nearer screen hides one): a sample whose ray misses the screen leaves the floor its own colour.
    /// This is the geometric method's model, which reflects the video and nothing else.
    pub screen_only: Vec<u8>,
}

/// `direction` mirrored in a plane of unit normal `n`.
fn mirrored(direction: Vec3, n: Vec3) -> Vec3 {
    direction - 2.0 * direction.dot(n) * n
}

/// A linear colour as an opaque sRGB RGBA8 pixel.
pub fn opaque_srgb(colour: Vec3) -> [u8; 4] {
    [
        linear_to_srgb(colour.x),
        linear_to_srgb(colour.y),
        linear_to_srgb(colour.z),
        255,
    ]
}

/// The ray through each pixel centre of a `size` image from `camera`.
struct PixelRays {
    eye: Vec3,
    forward: Vec3,
    world_from_clip: glam::Mat4,
    size: (u32, u32),
    near: f32,
    far: f32,
}

impl PixelRays {
    fn new(camera: &video_reflection::geometry::Camera, size: (u32, u32)) -> Self {
        PixelRays {
            eye: camera.eye,
            forward: (camera.look_at - camera.eye).normalize(),
            world_from_clip: camera
                .clip_from_world(size.0 as f32 / size.1 as f32)
                .inverse(),
            size,
            near: camera.near,
            far: camera.far,
        }
    }

    /// Pixel `pixel` (rows top first): origin, direction, and the ray distances of the near
    /// and far planes.
    fn at(&self, pixel: u32) -> (Vec3, Vec3, f32, f32) {
        let (x, y) = (pixel % self.size.0, pixel / self.size.0);
        let ndc = Vec2::new(
            (x as f32 + 0.5) / self.size.0 as f32 * 2.0 - 1.0,
            1.0 - (y as f32 + 0.5) / self.size.1 as f32 * 2.0,
        );
        let direction =
            (self.world_from_clip.project_point3(ndc.extend(0.5)) - self.eye).normalize();
        // The clip planes bound view depth, not ray distance.
        let cos = direction.dot(self.forward);
        (self.eye, direction, self.near / cos, self.far / cos)
    }
}

/// Pixel masks, rows top first.
#[derive(Debug, Clone, Default)]
pub struct Regions {
    /// A mirror (the floor or another) is the visible surface.
    pub floor: Vec<bool>,
    /// Which mirror, in [`Scene::mirrors`]' order.
    pub mirror: Vec<Option<usize>>,
    /// The visible mirror shows a screen's reflection.
    pub reflection: Vec<bool>,
    /// The visible mirror shows another mirror (one bounce: its own surface).
    pub mirror_in_mirror: Vec<bool>,
}

/// Distance along the ray and the front-facing normal, or `None`.
fn intersect(shape: Shape, origin: Vec3, direction: Vec3) -> Option<(f32, Vec3)> {
    match shape {
        Shape::Quad {
            corner,
            edge_u,
            edge_v,
        } => {
            let normal = edge_u.cross(edge_v).normalize();
            let facing = direction.dot(normal);
            if facing >= 0.0 {
                return None;
            }
            let distance = (corner - origin).dot(normal) / facing;
            let local = origin + direction * distance - corner;
            let a = local.dot(edge_u) / edge_u.length_squared();
            let b = local.dot(edge_v) / edge_v.length_squared();
            ((0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b)).then_some((distance, normal))
        }
        Shape::CylinderSide {
            base,
            radius,
            height,
        } => {
            let (o, d) = (
                Vec2::new(origin.x - base.x, origin.z - base.z),
                Vec2::new(direction.x, direction.z),
            );
            let (a, b, c) = (
                d.length_squared(),
                o.dot(d),
                o.length_squared() - radius * radius,
            );
            let discriminant = b * b - a * c;
            if a <= 0.0 || discriminant < 0.0 {
                return None;
            }
            // The nearer root: the outside surface, seen from outside.
            let distance = (-b - discriminant.sqrt()) / a;
            let point = origin + direction * distance;
            let up = point.y - base.y;
            let normal = Vec3::new(point.x - base.x, 0.0, point.z - base.z) / radius;
            (c > 0.0 && (0.0..=height).contains(&up)).then_some((distance, normal))
        }
        Shape::Disc { centre, radius } => {
            if direction.y >= 0.0 {
                return None;
            }
            let distance = (centre.y - origin.y) / direction.y;
            let point = origin + direction * distance;
            let inside = Vec2::new(point.x - centre.x, point.z - centre.z).length() <= radius;
            inside.then_some((distance, Vec3::Y))
        }
    }
}
