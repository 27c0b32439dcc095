//! `geometric`: Lee & Lee's method. Each frame, the reflection polygon of every screen is
//! computed on the CPU (see `geometry::reflection_polygon`) and the current video frame is
//! drawn on it with projective texture coordinates, blended with the floor's reflectivity.
//! No second scene render.
//!
//! Each floor pixel is shaded once. The polygons are drawn first, before the floor, their
//! shading the floor's own colour mixed with the video's (`fs_reflection_on_floor`); the
//! floor is then drawn where the stencil holds no polygon's mark, so its fragments there are
//! rejected before they are shaded. (The paper's drawing, the floor whole and the polygon
//! blended over it, shades the polygon's pixels twice.)
//!
//! Where two screens' reflections overlap, the eye sees the screen nearer to its own mirror
//! image. The polygons are drawn nearest first (`geometry::front_to_back`), each marking the
//! stencil with a value that falls from one polygon to the next, and each drawn only where
//! the stencil holds less than its own: over the floor and the farther screens' marks, never
//! over a nearer one's. So each pixel blends one screen's video, as the truth shows it.
//!
//! Several mirrors: every screen's polygon in every mirror whose front the eye may see, each
//! clipped to its mirror's rectangle and shaded with its mirror's colour. The mirrors go
//! nearest first too, so their polygons' marks fall from one mirror to the next: a mirror's
//! surface is drawn where the stencil holds less than its own lowest mark (its polygons',
//! and any nearer mirror's, are higher), over the farther mirrors' polygons, never under a
//! nearer mirror's.
//!
//! On a rough floor (`floor.roughness` or `floor.fresnel_f0` set) `geometric` draws the glossy
//! reflection instead ([`super::glossy`]): the screen grown by the blur's reach, reflected, and
//! drawn with the prefiltered video. The paper's variants (`geometric-affine`,
//! `geometric-paper`) stay mirrors: they are there to show the paper's own errors.

use bytemuck::{Pod, Zeroable};

use super::glossy::GlossyPolygon;
use super::method_spec::MethodBuild;
use super::pipeline::{stencil_test, PipelineSpec};
use super::{Frame, ReflectionMethod};
use crate::geometry::{
    front_to_back, paper_reflection_polygon, reflection_polygon, ReflectionPolygon,
    MAX_REFLECTION_VERTICES,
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

/// One screen's reflection polygon in one mirror, as this frame uploaded it.
pub(super) struct DrawnPolygon {
    /// Which screen it reflects, in [`crate::Scene::screens`]' order.
    pub screen: usize,
    /// In which mirror, in [`crate::Scene::mirrors`]' order.
    pub mirror: usize,
    pub polygon: ReflectionPolygon,
    /// The stencil value it marks, and draws over only what holds less: the nearest
    /// polygon's is the highest.
    pub mark: u32,
    vertices: std::ops::Range<u32>,
}

pub(crate) struct GeometricReflection {
    corners: CornerSolver,
    mapping: TextureMapping,
    /// The polygons, the floor's own colour folded into their shading.
    pipeline: wgpu::RenderPipeline,
    /// Each mirror around its polygons: drawn where the stencil holds less than the mirror's
    /// lowest mark, clearing what marks it covers.
    unmarked_floor: wgpu::RenderPipeline,
    vertices: wgpu::Buffer,
    /// This frame's polygons, nearest first, with their ranges of `vertices`.
    polygons: Vec<DrawnPolygon>,
    /// This frame's visible mirrors, nearest first, each with the lowest mark of its
    /// polygons (one above the next mirror's highest when it has none).
    mirror_marks: Vec<(usize, u32)>,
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
            "fs_reflection_on_floor",
            LAYOUT,
        );
        // The polygon lies on the floor, clipped to its rectangle, and is drawn before
        // everything else but the floor: it needs no depth test at all, and the objects drawn
        // after it cover it where they stand in front. A depth test against the coplanar
        // floor would need a bias, and would still lose to rounding far from the origin (the
        // scene 1e5 units away in `docs/failure-cases.md`). Drawn first, it writes the
        // floor's depth itself.
        spec.depth_compare = wgpu::CompareFunction::Always;
        spec.stencil = polygon_stencil();
        let mut floor = PipelineSpec::opaque(
            "geometric: floor around the polygons",
            shared.module(),
            "vs_floor",
            "fs_floor",
            super::scene_draw::FLOOR_LAYOUT,
        );
        // Drawn where the reference (the mirror's lowest mark) is greater than the stencil,
        // clearing the mark of any farther mirror's polygon it covers: the occluders drawn
        // over each mark after it must not show through a nearer mirror.
        floor.stencil = stencil_test(wgpu::CompareFunction::Greater, wgpu::StencilOperation::Zero);
        Self {
            corners,
            mapping,
            pipeline: spec.build(device, shared.layout(), target_format),
            unmarked_floor: floor.build(device, shared.layout(), target_format),
            vertices: polygon_buffer(device, 1),
            polygons: Vec::new(),
            mirror_marks: Vec::new(),
            target_format,
            glossy: None,
        }
    }

    /// Whether this variant draws rough floors rough: the exact corners, mapped exactly.
    fn draws_gloss(&self) -> bool {
        (self.corners, self.mapping) == (CornerSolver::ClosedForm, TextureMapping::Projective)
    }

    /// Every screen's polygon in every visible mirror on the CPU, uploaded before the pass,
    /// nearest first; a screen that has none in a mirror (wholly behind it, its reflection
    /// outside the mirror's rectangle) is left out there.
    pub(super) fn prepare(&mut self, frame: &Frame<'_>) -> &[DrawnPolygon] {
        let camera = &frame.scene.camera;
        let mut polygons: Vec<(usize, usize, ReflectionPolygon)> = Vec::new();
        // (mirror, how many polygons it has), nearest mirror first.
        let mut counts: Vec<(usize, usize)> = Vec::new();
        for &mirror in frame.draw.visible_mirrors {
            let floor = &frame.draw.mirrors[mirror].rect;
            let mut visible: Vec<(usize, [glam::Vec3; 4], Option<ReflectionPolygon>)> = frame
                .scene
                .screens()
                .enumerate()
                .filter_map(|(screen, s)| {
                    let corners = &s.corners;
                    let polygon = match self.corners {
                        CornerSolver::ClosedForm => reflection_polygon(floor, camera.eye, corners),
                        CornerSolver::PrintedEquations => {
                            paper_reflection_polygon(floor, camera.eye, camera.up(), corners)
                                .ok()
                                .flatten()
                        }
                    };
                    polygon.map(|p| (screen, *corners, Some(p)))
                })
                .collect();
            // Only the screens that have a polygon are ordered.
            let corners: Vec<[glam::Vec3; 4]> = visible.iter().map(|v| v.1).collect();
            let mirrored_eye = floor.plane().mirror_point(camera.eye);
            for i in front_to_back(mirrored_eye, &corners) {
                let (screen, _, polygon) = &mut visible[i];
                let polygon = polygon.take().expect("each is ordered once");
                polygons.push((*screen, mirror, polygon));
            }
            counts.push((mirror, visible.len()));
        }
        let mut next_mark = polygons.len() as u32;
        self.mirror_marks.clear();
        for (mirror, count) in counts {
            next_mark -= count as u32;
            self.mirror_marks.push((mirror, next_mark + 1));
        }
        self.upload(frame, polygons);
        &self.polygons
    }

    /// The polygons the last [`GeometricReflection::prepare`] uploaded, nearest first.
    pub(super) fn polygons(&self) -> &[DrawnPolygon] {
        &self.polygons
    }

    /// `polygons`' triangles into the vertex buffer, mapped as this variant maps, each given
    /// its mark: the first (the nearest) the highest.
    fn upload(&mut self, frame: &Frame<'_>, polygons: Vec<(usize, usize, ReflectionPolygon)>) {
        let mut triangles: Vec<ReflectionVertex> = Vec::new();
        self.polygons.clear();
        let count = polygons.len() as u32;
        for (drawn, (screen, mirror, polygon)) in polygons.into_iter().enumerate() {
            let first = triangles.len() as u32;
            triangles.extend(polygon.triangles().flatten().map(|v| {
                ReflectionVertex {
                    position: v.position.to_array(),
                    projective_uv: match self.mapping {
                        TextureMapping::Projective => v.projective_uv,
                        TextureMapping::Affine => v.uv().extend(1.0),
                    }
                    .to_array(),
                }
            }));
            self.polygons.push(DrawnPolygon {
                screen,
                mirror,
                polygon,
                mark: count - drawn as u32,
                vertices: first..triangles.len() as u32,
            });
        }
        if triangles.is_empty() {
            return;
        }
        let bytes: &[u8] = bytemuck::cast_slice(&triangles);
        if self.vertices.size() < bytes.len() as u64 {
            self.vertices = polygon_buffer(frame.device, self.polygons.len());
        }
        frame.queue.write_buffer(&self.vertices, 0, bytes);
    }

    /// The polygons [`GeometricReflection::prepare`] uploaded, nearest first, drawn by
    /// `pipeline` (one whose vertex stage is `vs_reflection`), each with its mark as the
    /// stencil reference and its mirror's real view bound (the real view of the first
    /// mirror is bound again after).
    pub(super) fn draw_polygon(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        draw: &super::scene_draw::SceneDraw<'_>,
        pipeline: &wgpu::RenderPipeline,
    ) {
        if self.polygons.is_empty() {
            return;
        }
        pass.set_pipeline(pipeline);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        let mut bound = 0;
        for polygon in &self.polygons {
            if polygon.mirror != bound {
                bound = polygon.mirror;
                pass.set_bind_group(0, &draw.mirrors[bound].real.bind_group, &[]);
            }
            pass.set_stencil_reference(polygon.mark);
            pass.draw(polygon.vertices.clone(), 0..1);
        }
        if bound != 0 {
            pass.set_bind_group(0, draw.real_view, &[]);
        }
    }

    /// The frame as this method draws it, [`GeometricReflection::prepare`] done.
    pub(super) fn encode_prepared(&self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        let mut pass = frame.begin_main_pass(encoder, "geometric");
        self.draw_polygon(&mut pass, &frame.draw, &self.pipeline);
        self.draw_floor_around_polygons(&mut pass, &frame.draw);
        frame.draw.draw_objects(&mut pass);
    }

    /// Each visible mirror where none of its polygons (nor a nearer mirror's) marked the
    /// stencil, after [`GeometricReflection::draw_polygon`]. Where one did, the early stencil
    /// test rejects the mirror's fragments before they are shaded: the polygon's shading has
    /// the mirror's colour in it already.
    pub(super) fn draw_floor_around_polygons(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        draw: &super::scene_draw::SceneDraw<'_>,
    ) {
        pass.set_pipeline(&self.unmarked_floor);
        for &(mirror, lowest_mark) in &self.mirror_marks {
            pass.set_bind_group(0, &draw.mirrors[mirror].real.bind_group, &[]);
            pass.set_stencil_reference(lowest_mark);
            draw.buffers.draw_mirror(pass, mirror);
        }
        pass.set_bind_group(0, draw.real_view, &[]);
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
        // The registry keeps rough floors to scenes of one screen (the first) and one mirror.
        self.upload(frame, polygon.into_iter().map(|p| (0, 0, p)).collect());
        let glossy = self.glossy.as_ref().expect("made above");
        if frame.coarse_glossy {
            let (mut pass, coarse) = glossy.begin_coarse_pass(frame, encoder);
            self.draw_polygon(&mut pass, &frame.draw, coarse);
        }
        let mut pass = frame.begin_main_pass(encoder, "geometric, glossy");
        frame.draw.draw_floor_opaque(&mut pass);
        let draws = glossy.bind(frame, &mut pass);
        if let Some(wide) = draws.wide {
            self.draw_polygon(&mut pass, &frame.draw, wide);
        }
        self.draw_polygon(&mut pass, &frame.draw, draws.own);
        frame.draw.draw_objects(&mut pass);
    }

    /// Video frames prefiltered for rough floors so far.
    pub(super) fn prefilters(&self) -> u64 {
        self.glossy.as_ref().map_or(0, GlossyPolygon::prefilters)
    }
}

/// How a reflection polygon meets the stencil: drawn where the stencil holds less than its
/// mark (the floor's 0, a farther screen's mark), and marking it there.
pub(super) fn polygon_stencil() -> wgpu::StencilState {
    // Passes where the reference (the mark) is greater than the stencil's value.
    stencil_test(
        wgpu::CompareFunction::Greater,
        wgpu::StencilOperation::Replace,
    )
}

/// A vertex buffer for the polygons of `screens` screens.
fn polygon_buffer(device: &wgpu::Device, screens: usize) -> wgpu::Buffer {
    let vertices = MAX_TRIANGLE_VERTICES * screens.max(1);
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("geometric: reflection polygons"),
        size: (vertices * std::mem::size_of::<ReflectionVertex>()) as u64,
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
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
            self.prepare(frame);
            self.encode_prepared(frame, encoder);
        }
    }

    fn prefilters(&self) -> u64 {
        GeometricReflection::prefilters(self)
    }
}
