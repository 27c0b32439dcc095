//! `texture@…`: the planar reflection engines use (three.js `Reflector` and `ReflectorNode`,
//! drei's `MeshReflectorMaterial`, Babylon's `MirrorTexture`). The scene is drawn from the
//! mirrored camera into a target of its own, everything below the floor cut away; then the
//! floor is drawn sampling that target, bilinearly, where each floor pixel lands on it,
//! blended with the floor's reflectivity as every method blends. Skipped, leaving the floor
//! alone, when the eye is on or below the floor.
//!
//! The cut is the stencil method's, per fragment against the floor plane, not the engines'
//! oblique near plane (Lengyel 2005: the projection's z row replaced by the floor plane).
//! That was built and checked first: exact on lavapipe, but SwiftShader (Chromium's software
//! WebGPU) then drops large parts of the reflection where a wall crosses behind the mirrored
//! eye, so that oblique frustums are not portable to the rasterisers this project runs on.
//! The per-fragment cut gives the same pixels everywhere at the price of the fragments drawn
//! below the floor and then discarded.
//!
//! The target's size ([`TargetSize`]) is the method's parameter: a scale of the drawing size
//! (`ReflectorNode`'s `resolution`), or a fixed square (`Reflector`'s 512, drei's 256). A
//! square target is drawn with the view's own aspect, as those engines draw it, so on a wide
//! view each of its texels covers more pixels across than down.

use bytemuck::{Pod, Zeroable};

use super::pipeline::{
    uniform_texture_sampler_group, uniform_texture_sampler_layout, PipelineSpec,
};
use super::registry::MethodBuild;
use super::scene_draw::{FLOOR_LAYOUT, SCREEN_LAYOUT, SOLID_LAYOUT};
use super::{begin_cleared_pass, Frame, OwnedTarget, ReflectionMethod, StencilUse, DEPTH_FORMAT};

/// The reflection target's format: 8-bit sRGB, like the drawing it stands in for (the
/// stencil method draws the mirrored scene into the target itself), so the two methods
/// round alike.
const REFLECTION_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// How large the reflection target is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum TargetSize {
    /// This fraction of the drawing size in each direction (at least one pixel).
    Scale(f32),
    /// A square of this many pixels a side, whatever the drawing size.
    Square(u32),
}

impl TargetSize {
    /// The target's size for a drawing of `drawing` pixels.
    pub fn pixels(self, drawing: (u32, u32)) -> (u32, u32) {
        match self {
            TargetSize::Scale(scale) => {
                let side = |pixels: u32| ((pixels as f32 * scale).round() as u32).max(1);
                (side(drawing.0), side(drawing.1))
            }
            TargetSize::Square(side) => (side, side),
        }
    }
}

/// Mirrors `Reflection` in `shaders/texture.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct ReflectionUniforms {
    target_from_pixel: [f32; 2],
    _padding: [f32; 2],
}

/// The reflection target of one size: its colour, its depth, and the floor's bind group
/// that reads it.
struct ReflectionTarget {
    colour: OwnedTarget,
    depth: OwnedTarget,
    bind_group: wgpu::BindGroup,
}

/// What every size of the method draws with, built once for all of them (a browser compiles
/// each pipeline: five copies would slow the start-up for nothing).
#[derive(Clone)]
pub(crate) struct TexturePipelines {
    solid_mirrored: wgpu::RenderPipeline,
    screen_mirrored: wgpu::RenderPipeline,
    floor_reflected: wgpu::RenderPipeline,
    reflection_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
}

impl TexturePipelines {
    fn new(build: &MethodBuild) -> Self {
        let (device, shared) = (build.device, build.pipelines);
        let module = |label, source: &str| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            })
        };
        let mirrored_module = module("texture: mirrored.wgsl", crate::shaders::MIRRORED);
        let floor_module = module("texture: texture.wgsl", crate::shaders::TEXTURE);
        // The mirror has determinant -1: front faces turn clockwise.
        let mirrored = |label, vertex_entry, fragment_entry, vertex_layout| {
            let mut spec = PipelineSpec::opaque(
                label,
                &mirrored_module,
                vertex_entry,
                fragment_entry,
                vertex_layout,
            );
            spec.front_face = wgpu::FrontFace::Cw;
            spec.build(device, shared.layout(), REFLECTION_FORMAT)
        };
        let reflection_layout = uniform_texture_sampler_layout(device, "texture: reflection");
        let floor_layout = shared.layout_with(device, "texture: floor", &reflection_layout);
        let floor_reflected = PipelineSpec::opaque(
            "texture: floor reflected",
            &floor_module,
            "vs_floor",
            "fs_floor_reflected",
            FLOOR_LAYOUT,
        )
        .build(device, &floor_layout, build.target_format);
        Self {
            solid_mirrored: mirrored(
                "texture: solids mirrored",
                "vs_solid",
                "fs_solid_mirrored",
                SOLID_LAYOUT,
            ),
            screen_mirrored: mirrored(
                "texture: screen mirrored",
                "vs_screen",
                "fs_screen_mirrored",
                SCREEN_LAYOUT,
            ),
            floor_reflected,
            reflection_layout,
            sampler: device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("texture: reflection"),
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                ..Default::default()
            }),
        }
    }
}

pub(crate) struct TextureReflection {
    size: TargetSize,
    pipelines: TexturePipelines,
    uniforms: wgpu::Buffer,
    target: Option<ReflectionTarget>,
}

impl TextureReflection {
    pub fn new(build: &MethodBuild, size: TargetSize) -> Self {
        let pipelines = build
            .texture_pipelines
            .get_or_init(|| TexturePipelines::new(build))
            .clone();
        Self {
            size,
            pipelines,
            uniforms: build.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("texture: reflection uniforms"),
                size: std::mem::size_of::<ReflectionUniforms>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            target: None,
        }
    }

    /// The reflection pass: the mirrored scene, above the floor only, into the target.
    fn draw_reflection(&self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        let target = self.target.as_ref().expect("resize comes before encode");
        let mut pass = begin_cleared_pass(
            encoder,
            "texture: reflection",
            target.colour.view(),
            target.depth.view(),
            StencilUse::Untouched,
        );
        pass.set_bind_group(0, frame.draw.mirrored_view, &[]);
        pass.set_bind_group(1, frame.video.bind_group(), &[]);
        pass.set_pipeline(&self.pipelines.solid_mirrored);
        frame.draw.draw_solids_mirrored(&mut pass);
        pass.set_pipeline(&self.pipelines.screen_mirrored);
        frame.draw.buffers.draw_screen(&mut pass);
    }
}

impl ReflectionMethod for TextureReflection {
    fn resize(&mut self, device: &wgpu::Device, size: (u32, u32)) {
        let pixels = self.size.pixels(size);
        if self
            .target
            .as_ref()
            .is_some_and(|t| t.colour.size() == pixels)
        {
            return;
        }
        // The old target, if any, is destroyed as it is replaced (see `OwnedTarget`).
        let colour = OwnedTarget::new(
            device,
            "texture: reflection colour",
            pixels,
            REFLECTION_FORMAT,
            wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let depth = OwnedTarget::new(
            device,
            "texture: reflection depth",
            pixels,
            DEPTH_FORMAT,
            wgpu::TextureUsages::empty(),
        );
        let bind_group = uniform_texture_sampler_group(
            device,
            "texture: reflection",
            &self.pipelines.reflection_layout,
            &self.uniforms,
            colour.view(),
            &self.pipelines.sampler,
        );
        self.target = Some(ReflectionTarget {
            colour,
            depth,
            bind_group,
        });
    }

    fn release(&mut self) {
        self.target = None;
    }

    fn encode(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        // From on or below the floor there is no reflection to see.
        let reflects = frame.floor.plane().signed_distance(frame.scene.camera.eye) > 0.0;
        if reflects {
            let uniforms = ReflectionUniforms {
                target_from_pixel: [1.0 / frame.size.0 as f32, 1.0 / frame.size.1 as f32],
                _padding: [0.0; 2],
            };
            frame
                .queue
                .write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
            self.draw_reflection(frame, encoder);
        }
        let mut pass = frame.begin_main_pass(encoder, "texture");
        match (reflects, &self.target) {
            (true, Some(target)) => {
                pass.set_pipeline(&self.pipelines.floor_reflected);
                pass.set_bind_group(2, &target.bind_group, &[]);
                frame.draw.buffers.draw_floor(&mut pass);
            }
            _ => frame.draw.draw_floor_opaque(&mut pass),
        }
        frame.draw.draw_objects(&mut pass);
    }
}
