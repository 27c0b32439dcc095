//! `geometric-floor`: Lee & Lee's reflection, evaluated in the floor's own fragment stage
//! instead of on a polygon drawn over it. The CPU work is the geometric method's (the exact
//! corners, the screen clipped above the floor, the polygon clipped to the floor), reduced
//! to the affine map from a floor point to its projective texture coordinate; each floor
//! pixel applies it, tests that it lands on the screen's part above the floor, and blends in
//! the video there (`shaders/floor_mapped.wgsl`). The floor is drawn once and nothing is
//! drawn over it; `geometric` shades each floor pixel once too, but only the polygon's pay
//! for the video. It maps one screen, so it declines a scene of several.

use bytemuck::{Pod, Zeroable};
use glam::Vec4;

use super::method_spec::MethodBuild;
use super::pipeline::{uniform_buffer, PipelineSpec, UNIFORM_BLOCK};
use super::scene_draw::FLOOR_LAYOUT;
use super::{Frame, ReflectionMethod};
use crate::geometry::reflection_polygon;

/// Mirrors `FloorMapping` in `shaders/floor_mapped.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
struct FloorMapping {
    /// The rows `tu`, `tv` and `t`.
    to_projective_uv: [[f32; 4]; 3],
    screen_height: [f32; 4],
}

pub(crate) struct FloorMappedReflection {
    floor: wgpu::RenderPipeline,
    mapping: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    /// What the buffer holds: written again only when it changes.
    written: Option<FloorMapping>,
}

impl FloorMappedReflection {
    pub fn new(build: &MethodBuild) -> Self {
        let (device, shared) = (build.device, build.pipelines);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("geometric-floor: floor_mapped.wgsl"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::FLOOR_MAPPED.into()),
        });
        let mapping_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("geometric-floor: mapping"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: UNIFORM_BLOCK,
                count: None,
            }],
        });
        let layout = shared.layout_with(device, "geometric-floor", &[&mapping_layout]);
        let floor = PipelineSpec::opaque(
            "geometric-floor: floor",
            &module,
            "vs_floor",
            "fs_floor_mapped",
            FLOOR_LAYOUT,
        )
        .build(device, &layout, build.target_format);
        let mapping = uniform_buffer::<FloorMapping>(device, "geometric-floor: mapping");
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("geometric-floor: mapping"),
            layout: &mapping_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: mapping.as_entire_binding(),
            }],
        });
        Self {
            floor,
            mapping,
            bind_group,
            written: None,
        }
    }

    /// This frame's mapping: zero (nothing maps) when there is no reflection polygon, or
    /// when the mirror shows the screen's back (which the polygon methods cull, as the
    /// screen itself is culled from behind).
    fn mapping(frame: &Frame<'_>) -> FloorMapping {
        let (eye, corners) = (frame.scene.camera.eye, &frame.scene.screen.corners);
        let plane = frame.floor.plane();
        let mirrored_eye = plane.mirror_point(eye).extend(1.0);
        let front_seen = super::screen_plane(corners).dot(mirrored_eye) > 0.0;
        let rows = reflection_polygon(frame.floor, eye, corners)
            .filter(|_| front_seen)
            .map_or([Vec4::ZERO; 3], |p| p.projective_uv_map(plane));
        let height = corners.map(|c| plane.signed_distance(c));
        FloorMapping {
            to_projective_uv: rows.map(|r| r.to_array()),
            screen_height: [height[0], height[1] - height[0], height[3] - height[0], 0.0],
        }
    }
}

impl ReflectionMethod for FloorMappedReflection {
    fn encode(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        let mapping = Self::mapping(frame);
        if self.written != Some(mapping) {
            frame
                .queue
                .write_buffer(&self.mapping, 0, bytemuck::bytes_of(&mapping));
            self.written = Some(mapping);
        }
        let mut pass = frame.begin_main_pass(encoder, "geometric-floor");
        pass.set_bind_group(2, &self.bind_group, &[]);
        pass.set_pipeline(&self.floor);
        frame.draw.buffers.draw_floor(&mut pass);
        frame.draw.draw_objects(&mut pass);
    }
}
