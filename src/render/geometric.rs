//! `geometric`: Lee & Lee's method. Each frame, the reflection polygon of the screen is
//! computed on the CPU (see `geometry::reflection_polygon`) and the current video frame is
//! drawn on it with projective texture coordinates, blended with the floor's reflectivity.
//! No second scene render, no stencil.
//!
//! On a rough floor (`floor.roughness` or `floor.fresnel_f0` set) `geometric` draws the glossy
//! reflection instead ([`super::glossy`]): the screen grown by the blur's reach, reflected, and
//! drawn with the prefiltered video. The paper's variants (`geometric-affine`,
//! `geometric-paper`) stay mirrors: they are there to show the paper's own errors.

use bytemuck::{Pod, Zeroable};

use super::glossy::GlossyPolygon;
use super::method_spec::MethodBuild;
use super::pipeline::{PipelineSpec, ALPHA_BLEND};
use super::{Frame, ReflectionMethod};
use crate::geometry::{
    paper_reflection_polygon, reflection_polygon, ReflectionPolygon, MAX_REFLECTION_VERTICES,
};

/// Mirrors `ReflectionIn` in `shaders/geometric.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct ReflectionVertex {
    position: [f32; 3],
    projective_uv: [f32; 3],
}

pub(super) const LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: std::mem::size_of::<ReflectionVertex>() as u64,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
};

/// A fan over the polygon's vertices.
const MAX_TRIANGLE_VERTICES: usize = 3 * (MAX_REFLECTION_VERTICES - 2);

/// How the polygon's texture coordinates are interpolated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum TextureMapping {
    /// (t u, t v, t) per vertex, divided per fragment: exact.
    Projective,
    /// (u, v, 1) per vertex: the paper's plain texture mapping, warped.
    Affine,
}

/// How the polygon's corners are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum CornerSolver {
    /// The exact closed form, clipped to the part of the screen above the floor.
    ClosedForm,
    /// The paper's equations (1)-(3) as printed, solved numerically: nothing is drawn when
    /// any corner has no solution.
    PrintedEquations,
}

pub(crate) struct GeometricReflection {
    corners: CornerSolver,
    mapping: TextureMapping,
    pipeline: wgpu::RenderPipeline,
    vertices: wgpu::Buffer,
    vertex_count: u32,
    target_format: wgpu::TextureFormat,
    /// Built by the first frame on a rough floor; only the exact method has one.
    glossy: Option<GlossyPolygon>,
}

impl GeometricReflection {
    pub fn new(build: &MethodBuild, corners: CornerSolver, mapping: TextureMapping) -> Self {
        let (device, shared, target_format) = (build.device, build.pipelines, build.target_format);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("geometric.wgsl"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::GEOMETRIC.into()),
        });
        let mut spec = PipelineSpec::opaque(
            "geometric: reflection",
            &module,
            "vs_reflection",
            "fs_reflection",
            LAYOUT,
        );
        spec.blend = Some(ALPHA_BLEND);
        // The polygon lies on the floor, clipped to its rectangle, and is drawn right after
        // the floor and before everything else: it needs no depth test at all, and the
        // objects drawn after it cover it where they stand in front. A depth test against the
        // coplanar floor would need a bias, and would still lose to rounding far from the
        // origin (the scene 1e5 units away in `docs/failure-cases.md`).
        spec.depth_write = false;
        spec.depth_compare = wgpu::CompareFunction::Always;
        Self {
            corners,
            mapping,
            pipeline: spec.build(device, shared.layout(), target_format),
            vertices: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("geometric: reflection polygon"),
                size: (MAX_TRIANGLE_VERTICES * std::mem::size_of::<ReflectionVertex>()) as u64,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            vertex_count: 0,
            target_format,
            glossy: None,
        }
    }

    /// Whether this variant draws rough floors rough: the exact corners, mapped exactly.
    fn draws_gloss(&self) -> bool {
        (self.corners, self.mapping) == (CornerSolver::ClosedForm, TextureMapping::Projective)
    }

    /// The polygon on the CPU, uploaded before the pass; `None` when there is none.
    pub(super) fn prepare(
        &mut self,
        queue: &wgpu::Queue,
        frame: &Frame<'_>,
    ) -> Option<ReflectionPolygon> {
        let (camera, corners) = (&frame.scene.camera, &frame.scene.screen.corners);
        let polygon = match self.corners {
            CornerSolver::ClosedForm => reflection_polygon(frame.floor, camera.eye, corners),
            CornerSolver::PrintedEquations => {
                paper_reflection_polygon(frame.floor, camera.eye, camera.up(), corners)
                    .ok()
                    .flatten()
            }
        };
        self.upload(queue, polygon.as_ref());
        polygon
    }

    /// `polygon`'s triangles into the vertex buffer, mapped as this variant maps.
    fn upload(&mut self, queue: &wgpu::Queue, polygon: Option<&ReflectionPolygon>) {
        let triangles: Vec<ReflectionVertex> = polygon
            .iter()
            .flat_map(|p| p.triangles())
            .flatten()
            .map(|v| ReflectionVertex {
                position: v.position.to_array(),
                projective_uv: match self.mapping {
                    TextureMapping::Projective => v.projective_uv,
                    TextureMapping::Affine => v.uv().extend(1.0),
                }
                .to_array(),
            })
            .collect();
        self.vertex_count = triangles.len() as u32;
        if !triangles.is_empty() {
            queue.write_buffer(&self.vertices, 0, bytemuck::cast_slice(&triangles));
        }
    }

    /// The polygon [`GeometricReflection::prepare`] uploaded, drawn by `pipeline` (one whose
    /// vertex stage is `vs_reflection`).
    pub(super) fn draw_polygon(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        pipeline: &wgpu::RenderPipeline,
    ) {
        if self.vertex_count > 0 {
            pass.set_pipeline(pipeline);
            pass.set_vertex_buffer(0, self.vertices.slice(..));
            pass.draw(0..self.vertex_count, 0..1);
        }
    }

    /// The frame as this method draws it, [`GeometricReflection::prepare`] done.
    pub(super) fn encode_prepared(&self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        let mut pass = frame.begin_main_pass(encoder, "geometric");
        frame.draw.draw_floor_opaque(&mut pass);
        self.draw_polygon(&mut pass, &self.pipeline);
        frame.draw.draw_objects(&mut pass);
    }

    /// The frame on a rough floor: the chain and uniforms brought up to date, the screen grown
    /// by the blur's reach reflected into the polygon, drawn by the coarse pass, then in the
    /// frame with the glossy pipeline.
    fn encode_glossy(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        let glossy = self.glossy.get_or_insert_with(|| {
            GlossyPolygon::new(
                frame.device,
                frame.draw.pipelines,
                frame.video.source_layout(),
                self.target_format,
            )
        });
        let margin = glossy.prepare(frame, encoder);
        let grown = grown_screen(&frame.scene.screen.corners, margin);
        let polygon = reflection_polygon(frame.floor, frame.scene.camera.eye, &grown);
        self.upload(frame.queue, polygon.as_ref());
        let glossy = self.glossy.as_ref().expect("made above");
        if frame.coarse_glossy {
            let (mut pass, coarse) = glossy.begin_coarse_pass(frame, encoder);
            self.draw_polygon(&mut pass, coarse);
        }
        let mut pass = frame.begin_main_pass(encoder, "geometric, glossy");
        frame.draw.draw_floor_opaque(&mut pass);
        let pipeline = glossy.bind(frame, &mut pass);
        self.draw_polygon(&mut pass, pipeline);
        frame.draw.draw_objects(&mut pass);
    }

    /// Video frames prefiltered for rough floors so far.
    pub(super) fn prefilters(&self) -> u64 {
        self.glossy.as_ref().map_or(0, GlossyPolygon::prefilters)
    }
}

/// The screen's corners moved out by `margin` of its width and height each side, in its own
/// plane: the texture coordinates of the grown screen's corners are (0, 0) to (1, 1), so
/// `uv = grown_uv (1 + 2 margin) - margin`.
fn grown_screen(corners: &[glam::Vec3; 4], margin: f32) -> [glam::Vec3; 4] {
    let [top_left, top_right, bottom_right, bottom_left] = *corners;
    let (across, down) = (
        (top_right - top_left) * margin,
        (bottom_left - top_left) * margin,
    );
    [
        top_left - across - down,
        top_right + across - down,
        bottom_right + across + down,
        bottom_left - across + down,
    ]
}

impl ReflectionMethod for GeometricReflection {
    fn release(&mut self) {
        if let Some(glossy) = &mut self.glossy {
            glossy.release();
        }
    }

    fn encode(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        if self.draws_gloss() && !frame.scene.floor.is_mirror() {
            self.encode_glossy(frame, encoder);
        } else {
            self.prepare(frame.queue, frame);
            self.encode_prepared(frame, encoder);
        }
    }

    fn prefilters(&self) -> u64 {
        GeometricReflection::prefilters(self)
    }
}
