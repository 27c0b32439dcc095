//! `stencil`: Kilgard's planar reflection. Mark the floor's pixels in the stencil buffer, draw
//! the whole scene mirrored about the floor plane only there (winding flipped, everything
//! below the plane cut away), blend the floor over it, then draw the scene as it is.
//!
//! Several mirrors: one such pass per mirror whose front the eye may see, nearest first, each
//! marking its own value. A nearer mirror's blended surface has written its depth before a
//! farther one is marked, so the farther one's mark (depth-tested, not written) leaves out the
//! pixels the nearer hides. One bounce: in a mirror's pass the other mirrors are drawn as
//! their own surfaces, as `none` draws them.

use super::method_spec::MethodBuild;
use super::pipeline::{stencil_test, PipelineSpec, ALPHA_BLEND};
use super::scene_draw::{FLOOR_LAYOUT, MIRROR_SURFACE_LAYOUT, SCREEN_LAYOUT, SOLID_LAYOUT};
use super::{Frame, ReflectionMethod};

pub(crate) struct StencilReflection {
    mark_floor: wgpu::RenderPipeline,
    solid_mirrored: wgpu::RenderPipeline,
    screen_mirrored: wgpu::RenderPipeline,
    /// The other mirrors, seen in the one marked.
    surface_mirrored: wgpu::RenderPipeline,
    blend_floor: wgpu::RenderPipeline,
}

impl StencilReflection {
    pub fn new(build: &MethodBuild) -> Self {
        let (device, shared, target_format) = (build.device, build.pipelines, build.target_format);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("stencil: mirrored.wgsl"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::MIRRORED.into()),
        });
        let stencil = stencil_test;
        let build = |spec: PipelineSpec| spec.build(device, shared.layout(), target_format);

        let mut mark_floor = PipelineSpec::opaque(
            "stencil: mark floor",
            &module,
            "vs_floor",
            "fs_floor",
            FLOOR_LAYOUT,
        );
        mark_floor.color_writes = wgpu::ColorWrites::empty();
        // Tested against the nearer mirrors drawn before it, not written.
        mark_floor.depth_write = false;
        mark_floor.stencil = stencil(
            wgpu::CompareFunction::Always,
            wgpu::StencilOperation::Replace,
        );

        let mirrored = |label, vertex_entry, fragment_entry, vertex_layout| {
            let mut spec =
                PipelineSpec::opaque(label, &module, vertex_entry, fragment_entry, vertex_layout);
            spec.front_face = wgpu::FrontFace::Cw;
            spec.stencil = stencil(wgpu::CompareFunction::Equal, wgpu::StencilOperation::Keep);
            spec
        };

        // The floor lies in front of everything mirrored, so LessEqual passes wherever the
        // floor is visible and writes the floor's depth for the real scene drawn after it.
        let mut blend_floor = PipelineSpec::opaque(
            "stencil: blend floor",
            &module,
            "vs_floor",
            "fs_floor",
            FLOOR_LAYOUT,
        );
        blend_floor.blend = Some(ALPHA_BLEND);
        blend_floor.depth_compare = wgpu::CompareFunction::LessEqual;

        Self {
            mark_floor: build(mark_floor),
            solid_mirrored: build(mirrored(
                "stencil: solids mirrored",
                "vs_solid",
                "fs_solid_mirrored",
                SOLID_LAYOUT,
            )),
            screen_mirrored: build(mirrored(
                "stencil: screen mirrored",
                "vs_screen",
                "fs_screen_mirrored",
                SCREEN_LAYOUT,
            )),
            surface_mirrored: build(mirrored(
                "stencil: other mirrors mirrored",
                "vs_mirror_surface",
                "fs_mirror_surface_mirrored",
                MIRROR_SURFACE_LAYOUT,
            )),
            blend_floor: build(blend_floor),
        }
    }
}

impl ReflectionMethod for StencilReflection {
    fn encode(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        let (mut pass, scene) = (frame.begin_main_pass(encoder, "stencil"), &frame.draw);
        let pass = &mut pass;
        for (order, &index) in scene.visible_mirrors.iter().enumerate() {
            let views = &scene.mirrors[index];
            // Marks 1, 2, ...: each mirror's own, whatever the ones before it left.
            pass.set_stencil_reference(order as u32 + 1);
            pass.set_bind_group(0, &views.real.bind_group, &[]);
            pass.set_pipeline(&self.mark_floor);
            scene.buffers.draw_mirror(pass, index);

            pass.set_bind_group(0, &views.mirrored.bind_group, &[]);
            pass.set_pipeline(&self.solid_mirrored);
            scene
                .buffers
                .draw_solid_objects(pass, views.mirrored_solids.iter().cloned());
            pass.set_pipeline(&self.screen_mirrored);
            scene.buffers.draw_screens(pass);
            scene.draw_other_mirrors(pass, &self.surface_mirrored, index);

            pass.set_bind_group(0, &views.real.bind_group, &[]);
            pass.set_pipeline(&self.blend_floor);
            scene.buffers.draw_mirror(pass, index);
        }
        pass.set_bind_group(0, scene.real_view, &[]);
        scene.draw_objects(pass);
    }
}
