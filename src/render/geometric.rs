//! `geometric`: Lee & Lee's method. Each frame, the reflection polygon of the screen is
//! computed on the CPU (see `geometry::reflection_polygon`) and the current video frame is
//! drawn on it with projective texture coordinates, blended with the floor's reflectivity.
//! No second scene render, no stencil.

use bytemuck::{Pod, Zeroable};

use super::pipeline::{PipelineSpec, ALPHA_BLEND};
use super::registry::MethodBuild;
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
        }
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
        polygon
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
}

impl ReflectionMethod for GeometricReflection {
    fn encode(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        self.prepare(frame.queue, frame);
        self.encode_prepared(frame, encoder);
    }
}
