//! `geometric-occluders`: the geometric method, plus the mirror images of just those objects
//! that can hide part of the screen's reflection, drawn only inside the reflection polygon.
//! Which objects: decided on the CPU each frame from their bounding boxes
//! ([`crate::geometry::OccluderVolume`]); the rest of the scene is never drawn mirrored, so
//! the cost grows with what the reflection shows, not with the scene.
//!
//! When no object is selected the frame is the geometric method's, pass for pass. Otherwise,
//! in the same one pass:
//! 1. the geometric method's drawing, its polygon marking the stencil and the scene drawn
//!    after it clearing the mark wherever it covers the floor: the mark is left on the pixels
//!    that show the reflection;
//! 2. the selected objects, mirrored, where the mark is, cut at the floor and at the screen's
//!    plane. Each fragment's colour is complete, the floor it is seen in blended in
//!    (`shaders/occluders.wgsl`), so nothing has to be drawn after them.
//!
//! Step 2 cannot test depth against what step 1 left (the floor, nearer than any mirror
//! image), yet the occluders must hide one another. So each occluder fragment writes its
//! depth scaled by the depth of the floor point it is seen in: below that floor depth, and in
//! the same order as the fragments' own depths at that pixel. A second pass with its depth
//! cleared would do the same without rescaling, but clearing depth while keeping the stencil
//! cost as much as the occluders themselves on the software rasterisers (measured with
//! `bench --quick --methods geometric-occluders`). Step 2 costs the occluders' own pixels,
//! nothing in proportion to the floor or the polygon.

use super::geometric::{self, CornerSolver, GeometricReflection, TextureMapping};
use super::method_spec::MethodBuild;
use super::pipeline::{stencil_test, PipelineSpec, ALPHA_BLEND};
use super::scene_draw::{SCREEN_LAYOUT, SOLID_LAYOUT};
use super::{Frame, ReflectionMethod};
use crate::geometry::OccluderVolume;

const REFLECTION_MARK: u32 = 1;

pub(crate) struct OccluderReflection {
    geometric: GeometricReflection,
    /// The geometric method's polygon, marking the stencil.
    marked_reflection: wgpu::RenderPipeline,
    /// The scene as it is, clearing the mark where it is drawn.
    solid_unmarking: wgpu::RenderPipeline,
    screen_unmarking: wgpu::RenderPipeline,
    solid_occluder: wgpu::RenderPipeline,
    /// This frame's selected objects (indices into the frame's objects), kept to reuse the
    /// allocation.
    selected: Vec<usize>,
}

impl OccluderReflection {
    pub fn new(build: &MethodBuild) -> Self {
        let (device, shared, target_format) = (build.device, build.pipelines, build.target_format);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("geometric-occluders: occluders.wgsl"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::OCCLUDERS.into()),
        });
        let pipeline = |spec: PipelineSpec| spec.build(device, shared.layout(), target_format);

        // As `geometric.rs` draws it (no depth test), marking where it draws.
        let mut marked_reflection = PipelineSpec::opaque(
            "geometric-occluders: reflection",
            &module,
            "vs_reflection",
            "fs_reflection",
            geometric::LAYOUT,
        );
        marked_reflection.blend = Some(ALPHA_BLEND);
        marked_reflection.depth_write = false;
        marked_reflection.depth_compare = wgpu::CompareFunction::Always;
        marked_reflection.stencil = stencil_test(
            wgpu::CompareFunction::Always,
            wgpu::StencilOperation::Replace,
        );

        let unmarking = |label, vertex_entry, fragment_entry, layout| {
            let mut spec =
                PipelineSpec::opaque(label, &module, vertex_entry, fragment_entry, layout);
            spec.stencil =
                stencil_test(wgpu::CompareFunction::Always, wgpu::StencilOperation::Zero);
            pipeline(spec)
        };

        let mut solid_occluder = PipelineSpec::opaque(
            "geometric-occluders: occluders mirrored",
            &module,
            "vs_solid",
            "fs_solid_occluder",
            SOLID_LAYOUT,
        );
        solid_occluder.front_face = wgpu::FrontFace::Cw;
        solid_occluder.stencil =
            stencil_test(wgpu::CompareFunction::Equal, wgpu::StencilOperation::Keep);

        Self {
            geometric: GeometricReflection::new(
                build,
                CornerSolver::ClosedForm,
                TextureMapping::Projective,
            ),
            marked_reflection: pipeline(marked_reflection),
            solid_unmarking: unmarking(
                "geometric-occluders: solids",
                "vs_solid",
                "fs_solid",
                SOLID_LAYOUT,
            ),
            screen_unmarking: unmarking(
                "geometric-occluders: screen",
                "vs_screen",
                "fs_screen",
                SCREEN_LAYOUT,
            ),
            solid_occluder: pipeline(solid_occluder),
            selected: Vec::new(),
        }
    }

    /// The objects that can hide part of the reflection, into `self.selected`.
    fn select(&mut self, frame: &Frame<'_>, polygon: &crate::geometry::ReflectionPolygon) {
        let (eye, corners) = (frame.scene.camera.eye, &frame.scene.screen.corners);
        let volume = OccluderVolume::new(frame.floor.plane(), eye, corners, polygon);
        let objects = frame.draw.objects.iter().enumerate();
        self.selected.clear();
        self.selected.extend(
            objects
                .filter(|(_, o)| volume.may_hold(&o.bounds))
                .map(|(i, _)| i),
        );
    }
}

impl ReflectionMethod for OccluderReflection {
    fn encode(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        let polygon = self.geometric.prepare(frame.queue, frame);
        match &polygon {
            Some(polygon) => self.select(frame, polygon),
            None => self.selected.clear(),
        }
        if self.selected.is_empty() {
            self.geometric.encode_prepared(frame, encoder);
            return;
        }
        let scene = &frame.draw;
        let mut pass = frame.begin_main_pass(encoder, "geometric-occluders");
        pass.set_stencil_reference(REFLECTION_MARK);
        scene.draw_floor_opaque(&mut pass);
        self.geometric
            .draw_polygon(&mut pass, &self.marked_reflection);
        pass.set_pipeline(&self.solid_unmarking);
        scene.draw_solids(&mut pass);
        pass.set_pipeline(&self.screen_unmarking);
        scene.buffers.draw_screen(&mut pass);

        pass.set_bind_group(0, scene.mirrored_view, &[]);
        pass.set_pipeline(&self.solid_occluder);
        let ranges = self
            .selected
            .iter()
            .map(|&i| scene.objects[i].indices.clone());
        scene.buffers.draw_solid_objects(&mut pass, ranges);
    }
}
