//! The triangle meshes a scene generates: the lit solids (a user's objects as they are, else
//! the room's walls, benches and pillars, tessellated to the vertex budget), the floor and
//! the screen.

use std::f32::consts::TAU;

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

use super::{Bench, ImportedObject, Pillar, Scene};
use crate::geometry::Aabb;

/// A vertex of the lit meshes; mirrors `SolidIn` in `shaders/scene.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct MeshVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    /// Linear RGB: the base colour factor, which the image multiplies.
    pub color: [f32; 3],
    /// Into the base colour image, glTF's (0, 0) its top-left.
    pub uv: [f32; 2],
    /// The base colour image: a layer of [`super::BaseColourLayers`], 0 (white) for none.
    pub image: u32,
}

/// An indexed triangle list, counter-clockwise front faces.
#[derive(Debug, Default, Clone)]
pub struct Mesh {
    pub vertices: Vec<MeshVertex>,
    pub indices: Vec<u32>,
}

impl Mesh {
    fn push_vertex(&mut self, position: Vec3, normal: Vec3, color: Vec3) -> u32 {
        let index = self.vertices.len() as u32;
        self.vertices.push(MeshVertex {
            position: position.to_array(),
            normal: normal.to_array(),
            color: color.to_array(),
            uv: [0.0; 2],
            image: 0,
        });
        index
    }

    /// What `push` adds, as one object.
    fn push_object(&mut self, push: impl FnOnce(&mut Self)) -> SceneObject {
        let (first_vertex, first_index) = (self.vertices.len(), self.indices.len() as u32);
        push(self);
        let own = &self.vertices[first_vertex..];
        SceneObject {
            indices: first_index..self.indices.len() as u32,
            vertex_count: own.len() as u32,
            bounds: Aabb::enclosing(own.iter().map(|v| Vec3::from(v.position)))
                .expect("every object has vertices"),
        }
    }

    /// A quad from corners counter-clockwise seen from the front.
    fn push_quad(&mut self, corners: [Vec3; 4], color: Vec3) {
        // A face too small for single precision has no normal: it is then lit by the ambient
        // term alone, never NaN.
        let normal = (corners[1] - corners[0])
            .cross(corners[3] - corners[0])
            .normalize_or_zero();
        let first = corners.map(|c| self.push_vertex(c, normal, color))[0];
        self.indices
            .extend([0, 1, 2, 0, 2, 3].map(|offset| first + offset));
    }

    /// A user's object, as it is.
    fn push_imported(&mut self, object: &ImportedObject) {
        let first = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&object.vertices);
        self.indices
            .extend(object.indices.iter().map(|&i| first + i));
    }

    fn push_box(&mut self, bench: &Bench) {
        for face in bench.faces() {
            self.push_quad(face, bench.color);
        }
    }

    /// A cylinder's side (`segments` around, `rings` up) and its top cap.
    fn push_cylinder(&mut self, pillar: &Pillar, segments: u32, rings: u32) {
        let first = self.vertices.len() as u32;
        for ring in 0..=rings {
            let y = pillar.height * ring as f32 / rings as f32;
            for segment in 0..=segments {
                let angle = TAU * segment as f32 / segments as f32;
                let normal = Vec3::new(angle.cos(), 0.0, -angle.sin());
                let position = pillar.base + normal * pillar.radius + Vec3::Y * y;
                self.push_vertex(position, normal, pillar.color);
            }
        }
        let row = segments + 1;
        for ring in 0..rings {
            for segment in 0..segments {
                let a = first + ring * row + segment;
                let b = a + row;
                self.indices.extend([a, a + 1, b + 1, a, b + 1, b]);
            }
        }
        let top = pillar.base + Vec3::Y * pillar.height;
        let center = self.push_vertex(top, Vec3::Y, pillar.color);
        let rim_first = self.vertices.len() as u32;
        for segment in 0..=segments {
            let angle = TAU * segment as f32 / segments as f32;
            let offset = Vec3::new(angle.cos(), 0.0, -angle.sin()) * pillar.radius;
            self.push_vertex(top + offset, Vec3::Y, pillar.color);
        }
        for segment in 0..segments {
            self.indices
                .extend([center, rim_first + segment, rim_first + segment + 1]);
        }
    }
}

/// One object of the solids' mesh: a wall, a bench or a pillar.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneObject {
    /// Its triangles: a range of the solids' index list.
    pub indices: std::ops::Range<u32>,
    /// How many vertices of the solids' mesh are its own.
    pub vertex_count: u32,
    pub bounds: Aabb,
}

/// The meshes a scene generates, each drawn by its own pipeline.
#[derive(Debug, Clone)]
pub struct SceneMeshes {
    /// Walls, pillars and benches: lit, opaque.
    pub solids: Mesh,
    /// The solids one by one, in the order the scene lists them: the walls (as
    /// [`Room::walls`]), then [`Scene::benches`], then [`Scene::pillars`].
    pub objects: Vec<SceneObject>,
    /// Every mirror's corners, counter-clockwise seen from its front, in
    /// [`Scene::mirrors`]' order (the floor first).
    pub mirrors: Vec<[Vec3; 4]>,
    /// Each mirror's unit normal, its plane's ([`crate::geometry::Plane::normal`]): the same
    /// bits the views and the ground truth take its tiles' axes from.
    pub mirror_normals: Vec<Vec3>,
    /// Every screen's corners, as in [`super::Screen::corners`], in [`Scene::screens`]'s
    /// order.
    pub screens: Vec<[Vec3; 4]>,
}

impl SceneMeshes {
    /// The same meshes with `origin` moved to (0, 0, 0). Far from the world's origin, single
    /// precision on the GPU cannot tell nearby points apart (differences of large numbers):
    /// positions relative to a point near the scene keep their precision.
    pub fn relative_to(mut self, origin: Vec3) -> Self {
        if origin != Vec3::ZERO {
            for v in &mut self.solids.vertices {
                v.position = (Vec3::from(v.position) - origin).to_array();
            }
            for object in &mut self.objects {
                object.bounds = object.bounds.translated(-origin);
            }
            for corners in self.mirrors.iter_mut().chain(&mut self.screens) {
                *corners = corners.map(|c| c - origin);
            }
        }
        self
    }

    /// Every vertex drawn once per view: the scene's complexity.
    pub fn vertex_count(&self) -> usize {
        self.solids.vertices.len() + 4 * (self.mirrors.len() + self.screens.len())
    }
}

impl Scene {
    /// Generates the meshes: a user's objects as they are, else the room's. The pillars share
    /// what `vertex_budget` leaves after the fixed parts, split into segments around and rings
    /// up.
    pub fn meshes(&self) -> SceneMeshes {
        let mut solids = Mesh::default();
        let mut objects = Vec::new();
        // Without a mirror the placeholder floor is four corners at one point: no pixel.
        let (mirrors, mirror_normals) = match self.mirror_rects() {
            Ok(_) if self.mirror_absent => (vec![[self.floor.point; 4]], vec![Vec3::Y]),
            Ok(rects) => rects
                .iter()
                .map(|r| (r.corners(), r.plane().normal()))
                .unzip(),
            Err(_) => (vec![[Vec3::ZERO; 4]], vec![Vec3::Y]),
        };
        if let Some(imported) = &self.imported {
            for object in imported.objects.iter().filter(|o| !o.indices.is_empty()) {
                objects.push(solids.push_object(|m| m.push_imported(object)));
            }
            return SceneMeshes {
                solids,
                objects,
                mirrors,
                mirror_normals,
                screens: self.screen_corners(),
            };
        }
        for wall in self.room.walls() {
            objects.push(solids.push_object(|m| m.push_quad(wall, self.room.wall_color)));
        }
        for bench in &self.benches {
            objects.push(solids.push_object(|m| m.push_box(bench)));
        }
        let fixed = solids.vertices.len() as u32 + 8;
        if !self.pillars.is_empty() {
            let per_pillar = self.vertex_budget.saturating_sub(fixed) / self.pillars.len() as u32;
            let (segments, rings) = cylinder_tessellation(per_pillar);
            for pillar in &self.pillars {
                objects.push(solids.push_object(|m| m.push_cylinder(pillar, segments, rings)));
            }
        }
        SceneMeshes {
            solids,
            objects,
            mirrors,
            mirror_normals,
            screens: self.screen_corners(),
        }
    }
}

impl Scene {
    fn screen_corners(&self) -> Vec<[Vec3; 4]> {
        self.screens().map(|s| s.corners).collect()
    }
}

/// Segments around and rings up for a cylinder of about `vertices` vertices:
/// (segments + 1)(rings + 1) on the side plus segments + 2 on the cap.
fn cylinder_tessellation(vertices: u32) -> (u32, u32) {
    let segments = ((vertices as f32).sqrt() as u32).clamp(8, 4096);
    let side = vertices.saturating_sub(segments + 2);
    let rings = (side / (segments + 1)).saturating_sub(1).max(1);
    (segments, rings)
}
