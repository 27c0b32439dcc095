//! `texture@…`: the planar reflection engines use (three.js `Reflector` and `ReflectorNode`,
//! drei's `MeshReflectorMaterial`, Babylon's `MirrorTexture`). The scene is drawn from the
//! mirrored camera into a target of its own, everything below the floor cut away; then the
//! floor is drawn sampling that target, bilinearly, where each floor pixel lands on it,
//! blended with the floor's reflectivity as every method blends. A mirror the eye is on or
//! behind is not drawn at all (its front cannot be seen).
//!
//! The cut is the stencil method's, per fragment against the floor plane, not the engines'
//! oblique near plane (Lengyel 2005: the projection's z row replaced by the floor plane).
//! That was built and checked first: exact on lavapipe, but SwiftShader (Chromium's software
//! WebGPU) then drops large parts of the reflection where a wall crosses behind the mirrored
//! eye, so that oblique frustums are not portable to the rasterisers this project runs on.
//! The per-fragment cut gives the same pixels everywhere at the price of the fragments drawn
//! below the floor and then discarded.
//!
//! On a rough floor the reflection pass also leaves each point's distance from the floor in the
//! target's alpha, the target gets a mip chain, and the floor samples the GGX lobe in it
//! (`shaders/texture_glossy.wgsl`): the blur from the reflection pass's own distances, as
//! `geometric` takes it from the screen's plane. Where that blur is wide the floor reads the
//! estimate from a coarse pass ([`super::coarse`]), as `geometric` does.
//!
//! Several mirrors: one target per mirror whose front the eye may see, each drawn through that
//! mirror's mirrored view, cut at its plane, the other mirrors in it as their own surfaces
//! (one bounce, as the stencil method draws them); each mirror then samples its own. A rough
//! floor keeps its chain (the other mirrors are perfect).
//!
//! The target's size ([`TargetSize`]) is the method's parameter: a scale of the drawing size
//! (`ReflectorNode`'s `resolution`), or a fixed square (`Reflector`'s 512, drei's 256). A
//! square target is drawn with the view's own aspect, as those engines draw it, so on a wide
//! view each of its texels covers more pixels across than down.

use std::cell::OnceCell;
use std::rc::Rc;

use bytemuck::{Pod, Zeroable};

use super::coarse::{coarse_pipeline, coarse_uniform, CoarseEstimate};
use super::glossy::material_uniform;
use super::kawase::{blur_mix, KawaseBlur, KawasePipelines};
use super::method_spec::MethodBuild;
use super::mip_chain::{
    chain_sampler, level_pipeline, level_sampler, prefilter_module_and_layout, MipChain,
    NEXT_LEVEL_ENTRY,
};
use super::pipeline::{
    stencil_test, uniform_buffer, uniform_texture_sampler_group, uniform_texture_sampler_layout,
    PipelineSpec,
};
use super::scene_draw::ScenePipelines;
use super::scene_draw::{FLOOR_LAYOUT, MIRROR_SURFACE_LAYOUT, SCREEN_LAYOUT, SOLID_LAYOUT};
use super::{
    begin_cleared_pass, cull, Frame, OwnedTarget, ReflectionMethod, StencilUse, ViewBinding,
    ViewUniforms, DEPTH_FORMAT,
};
use crate::geometry::Frustum;
use crate::glossy::{GlossyMaterial, LobeTable, LOBE_BINS};

/// The reflection target's format: 8-bit sRGB, like the drawing it stands in for (the
/// stencil method draws the mirrored scene into the target itself), so the two methods
/// round alike.
const REFLECTION_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// How a rough floor blurs the reflection.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum RoughBlur {
    /// The GGX lobe sampled in the target's mip chain, blurred by each point's distance from
    /// the floor (`shaders/texture_glossy.wgsl`).
    Lobe,
    /// The engines' blur by distance: the lobe as four lookups in the same chain, one per
    /// quarter of its weight in the plane of incidence, each as far as the mirror ray went
    /// (`fs_floor_glossy_footprint`).
    Footprint,
    /// The web's usual blur, drei's: Kawase passes mixed in by roughness ([`super::kawase`]).
    Kawase,
}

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

/// Mirrors `GlossyReflection` in `shaders/texture_glossy.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct GlossyReflectionUniforms {
    placement: [f32; 4],
    material: [f32; 4],
    chain: [f32; 4],
    coarse: [f32; 4],
    lobe: [LobeBinUniform; LOBE_BINS],
}

/// Mirrors `LobeBin` in `shaders/ggx.wgsl`: a [`crate::glossy::Lobe`]'s quarters and albedo.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct LobeBinUniform {
    centre: [f32; 4],
    spread_in_plane: [f32; 4],
    spread_across: [f32; 4],
    albedo: [f32; 4],
}

/// The reflection target of one size: its colour, its depth, and the floor's bind group
/// that reads it.
struct ReflectionTarget {
    colour: OwnedTarget,
    depth: OwnedTarget,
    bind_group: wgpu::BindGroup,
}

/// Where a reflection pass draws, and through which view.
struct Reflection<'a> {
    colour: &'a wgpu::TextureView,
    depth: &'a wgpu::TextureView,
    view: &'a wgpu::BindGroup,
    solids: &'a [std::ops::Range<u32>],
    /// The mirror reflecting, in [`crate::Scene::mirrors`]' order: the others are drawn in it.
    mirror: usize,
}

/// The reflection pass's three pipelines, the solids', the screens' and the other mirrors',
/// from `module`'s `fragment_entries` (mirrored.wgsl's stages), writing `writes` into the
/// reflection target.
fn mirrored_pipelines(
    device: &wgpu::Device,
    shared: &ScenePipelines,
    module: &wgpu::ShaderModule,
    [solid_entry, screen_entry, surface_entry]: [&str; 3],
    writes: wgpu::ColorWrites,
) -> MirroredPipelines {
    let build = |label: String, vertex_entry, fragment_entry, vertex_layout| {
        let mut spec =
            PipelineSpec::opaque(&label, module, vertex_entry, fragment_entry, vertex_layout);
        // The mirror has determinant -1: front faces turn clockwise.
        spec.front_face = wgpu::FrontFace::Cw;
        spec.color_writes = writes;
        spec.build(device, shared.layout(), REFLECTION_FORMAT)
    };
    MirroredPipelines {
        solid: build(
            format!("texture: solids mirrored, {solid_entry}"),
            "vs_solid",
            solid_entry,
            SOLID_LAYOUT,
        ),
        screen: build(
            format!("texture: screen mirrored, {screen_entry}"),
            "vs_screen",
            screen_entry,
            SCREEN_LAYOUT,
        ),
        other_mirrors: build(
            format!("texture: other mirrors mirrored, {surface_entry}"),
            "vs_mirror_surface",
            surface_entry,
            MIRROR_SURFACE_LAYOUT,
        ),
    }
}

/// What a reflection pass draws the mirrored scene with.
#[derive(Clone)]
struct MirroredPipelines {
    solid: wgpu::RenderPipeline,
    screen: wgpu::RenderPipeline,
    /// The other mirrors, seen in the one reflecting (one bounce: their own surfaces).
    other_mirrors: wgpu::RenderPipeline,
}

/// What every size of the method draws with, built once for all of them (a browser compiles
/// each pipeline: five copies would slow the start-up for nothing).
#[derive(Clone)]
pub(crate) struct TexturePipelines {
    mirrored: MirroredPipelines,
    floor_reflected: wgpu::RenderPipeline,
    reflection_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    /// Built by the first rough frame of any size, shared by all.
    glossy: Rc<OnceCell<GlossyPipelines>>,
    kawase: Rc<OnceCell<KawasePipelines>>,
}

/// What the texture method draws a rough floor with.
struct GlossyPipelines {
    mirrored: MirroredPipelines,
    /// The floor where the blur is wide: the coarse estimate, the stencil marked
    /// (`fs_floor_glossy_wide`); elsewhere discarded.
    wide_floor: wgpu::RenderPipeline,
    /// The floor the wide draw left unmarked, each pixel computing its own estimate.
    floor: wgpu::RenderPipeline,
    /// The floor into the coarse estimate.
    coarse_floor: wgpu::RenderPipeline,
    /// The floor of [`RoughBlur::Footprint`], every pixel its own footprint.
    footprint_floor: wgpu::RenderPipeline,
    next_level: wgpu::RenderPipeline,
    /// The video's layout (a texture and a sampler), which the level passes read through.
    source_layout: wgpu::BindGroupLayout,
    level_sampler: wgpu::Sampler,
    chain_sampler: wgpu::Sampler,
}

impl GlossyPipelines {
    fn new(
        frame: &Frame<'_>,
        reflection_layout: &wgpu::BindGroupLayout,
        target_format: wgpu::TextureFormat,
    ) -> Self {
        let (device, shared) = (frame.device, frame.draw.pipelines);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("texture: texture_glossy.wgsl"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::TEXTURE_GLOSSY.into()),
        });
        // As the mirror's reflection pass, alpha written too: it holds the distance.
        let mirrored = mirrored_pipelines(
            device,
            shared,
            &module,
            [
                "fs_solid_mirrored_distance",
                "fs_screen_mirrored_distance",
                "fs_mirror_surface_mirrored_distance",
            ],
            wgpu::ColorWrites::ALL,
        );
        let source_layout = frame.video.source_layout().clone();
        // Group 3, the coarse estimate: a texture and a sampler, as the video's group.
        let floor_layout = shared.layout_with(
            device,
            "texture: glossy floor",
            &[reflection_layout, &source_layout],
        );
        let coarse_layout = shared.layout_with(
            device,
            "texture: glossy floor, coarse",
            &[reflection_layout],
        );
        let (prefilter_module, prefilter_layout) =
            prefilter_module_and_layout(device, "texture: reflection levels", &source_layout);
        // Both floor draws pass where the stencil holds less than the reference, 1, and mark
        // it: the wide draw marks what it draws and the floor's own is left the rest.
        let floor = |label, entry, layout| {
            let mut spec = PipelineSpec::opaque(label, &module, "vs_floor", entry, FLOOR_LAYOUT);
            spec.stencil = stencil_test(
                wgpu::CompareFunction::Greater,
                wgpu::StencilOperation::Replace,
            );
            spec.build(device, layout, target_format)
        };
        Self {
            mirrored,
            wide_floor: floor(
                "texture: glossy floor, wide blur",
                "fs_floor_glossy_wide",
                &floor_layout,
            ),
            floor: floor("texture: glossy floor", "fs_floor_glossy", &floor_layout),
            // The reflection's group alone: no coarse estimate.
            footprint_floor: floor(
                "texture: glossy floor, footprint",
                "fs_floor_glossy_footprint",
                &coarse_layout,
            ),
            coarse_floor: coarse_pipeline(
                device,
                PipelineSpec::opaque(
                    "texture: glossy floor, coarse",
                    &module,
                    "vs_floor",
                    "fs_floor_glossy_coarse",
                    FLOOR_LAYOUT,
                ),
                &coarse_layout,
            ),
            // The kernel's taps stay inside each level (a level's outer texel centre lies a
            // whole texel of the level before inside it), so nothing past the picture's
            // edge is ever read.
            next_level: level_pipeline(
                device,
                "texture: reflection, next level",
                &prefilter_layout,
                &prefilter_module,
                NEXT_LEVEL_ENTRY,
                REFLECTION_FORMAT,
            ),
            source_layout,
            level_sampler: level_sampler(device, "texture: reflection level"),
            chain_sampler: chain_sampler(device, "texture: reflection levels"),
        }
    }
}

/// The rough floor's reflection target: the reflection at every scale, drawn through a view
/// wider than the camera's by a guard band, and the floor's bind group that reads it.
struct GlossyTarget {
    chain: MipChain,
    depth: OwnedTarget,
    /// The mirrored view widened by the guard band.
    view: ViewBinding,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    size: (u32, u32),
    /// The mirrored solids the widened view may see.
    solids: Vec<std::ops::Range<u32>>,
}

/// How far past each edge of the view the rough floor's reflection is drawn, as a share of
/// the view's width and height: the lobe's rays leave the camera's frustum, and a lookup past
/// the target's edge would repeat it. Measured in the bare room (`tests/glossy.rs`, 480x288):
/// without it, most of the lobe's weight lands outside the frame at roughness 0.5. In steps of
/// an eighth, so that a dragged slider reallocates the target only now and then.
fn guard_band(roughness: f32) -> f32 {
    ((roughness * GUARD_PER_ROUGHNESS).min(MAX_GUARD) * 8.0).ceil() / 8.0
}

const GUARD_PER_ROUGHNESS: f32 = 1.0;
const MAX_GUARD: f32 = 0.5;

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
        let mirrored = mirrored_pipelines(
            device,
            shared,
            &mirrored_module,
            [
                "fs_solid_mirrored",
                "fs_screen_mirrored",
                "fs_mirror_surface_mirrored",
            ],
            wgpu::ColorWrites::COLOR,
        );
        let reflection_layout = uniform_texture_sampler_layout(device, "texture: reflection");
        let floor_layout = shared.layout_with(device, "texture: floor", &[&reflection_layout]);
        let floor_reflected = PipelineSpec::opaque(
            "texture: floor reflected",
            &floor_module,
            "vs_floor",
            "fs_floor_reflected",
            FLOOR_LAYOUT,
        )
        .build(device, &floor_layout, build.target_format);
        Self {
            mirrored,
            floor_reflected,
            reflection_layout,
            sampler: device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("texture: reflection"),
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                ..Default::default()
            }),
            glossy: Rc::new(OnceCell::new()),
            kawase: Rc::new(OnceCell::new()),
        }
    }
}

pub(crate) struct TextureReflection {
    size: TargetSize,
    rough_blur: RoughBlur,
    pipelines: TexturePipelines,
    uniforms: wgpu::Buffer,
    /// One per mirror of the scene, in [`crate::Scene::mirrors`]' order, made as a frame
    /// needs them at the size of the last [`ReflectionMethod::resize`]; the floor's first.
    targets: Vec<ReflectionTarget>,
    /// The targets' size.
    pixels: (u32, u32),
    /// Made by the first rough frame at the target's size.
    glossy: Option<GlossyTarget>,
    /// Made by the first rough frame at the drawing's size.
    coarse: Option<CoarseEstimate>,
    kawase: Option<KawaseBlur>,
    /// The lobe table as the glossy uniforms hold it, and the material and reflectivity it was
    /// computed for: recomputed only when they change.
    lobe: Option<(GlossyMaterial, f32, [LobeBinUniform; LOBE_BINS])>,
    target_format: wgpu::TextureFormat,
}

impl TextureReflection {
    pub fn new(build: &MethodBuild, size: TargetSize, rough_blur: RoughBlur) -> Self {
        let pipelines = build
            .texture_pipelines
            .get_or_init(|| TexturePipelines::new(build))
            .clone();
        Self {
            size,
            rough_blur,
            pipelines,
            uniforms: uniform_buffer::<ReflectionUniforms>(
                build.device,
                "texture: reflection uniforms",
            ),
            targets: Vec::new(),
            pixels: (1, 1),
            glossy: None,
            coarse: None,
            kawase: None,
            lobe: None,
            target_format: build.target_format,
        }
    }

    /// A reflection target of the targets' size, with the bind group the floor reads it by.
    fn new_target(&self, device: &wgpu::Device) -> ReflectionTarget {
        let colour = OwnedTarget::new(
            device,
            "texture: reflection colour",
            self.pixels,
            REFLECTION_FORMAT,
            wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let depth = OwnedTarget::new(
            device,
            "texture: reflection depth",
            self.pixels,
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
        ReflectionTarget {
            colour,
            depth,
            bind_group,
        }
    }

    /// The reflection pass: the mirrored scene, in front of the mirror only.
    fn draw_reflection(
        frame: &Frame<'_>,
        encoder: &mut wgpu::CommandEncoder,
        reflection: Reflection<'_>,
        pipelines: &MirroredPipelines,
    ) {
        let mut pass = begin_cleared_pass(
            encoder,
            "texture: reflection",
            reflection.colour,
            reflection.depth,
            StencilUse::Untouched,
        );
        pass.set_bind_group(0, reflection.view, &[]);
        pass.set_bind_group(1, frame.video.bind_group(), &[]);
        pass.set_pipeline(&pipelines.solid);
        frame
            .draw
            .buffers
            .draw_solid_objects(&mut pass, reflection.solids.iter().cloned());
        pass.set_pipeline(&pipelines.screen);
        frame.draw.buffers.draw_screens(&mut pass);
        frame
            .draw
            .draw_other_mirrors(&mut pass, &pipelines.other_mirrors, reflection.mirror);
    }
}

impl TextureReflection {
    /// Before the frame's main pass on a rough floor: the floor's reflection pass with
    /// distances into the chain's first level, the other levels from it, and the coarse
    /// estimate; [`TextureReflection::draw_glossy_floor`] then draws the floor sampling the
    /// lobe in them.
    fn prepare_glossy(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        let glossy = Rc::clone(&self.pipelines.glossy);
        let pipelines = glossy.get_or_init(|| {
            GlossyPipelines::new(frame, &self.pipelines.reflection_layout, self.target_format)
        });
        // The target keeps the mirror's texel density over the widened view, within what the
        // device can hold.
        let guard = guard_band(frame.scene.floor.roughness);
        let widening = 1.0 + 2.0 * guard;
        let mirror_pixels = self.size.pixels(frame.size);
        let largest = frame.device.limits().max_texture_dimension_2d as f32;
        let fit = (largest / (mirror_pixels.0.max(mirror_pixels.1) as f32 * widening)).min(1.0);
        let side = |pixels: u32| ((pixels as f32 * widening * fit).round() as u32).max(1);
        let pixels = (side(mirror_pixels.0), side(mirror_pixels.1));
        if self.glossy.as_ref().is_some_and(|g| g.size != pixels) {
            self.glossy = None;
        }
        let layout = &self.pipelines.reflection_layout;
        let glossy_target = self
            .glossy
            .get_or_insert_with(|| GlossyTarget::new(frame, pipelines, layout, pixels));
        let (width, height) = (frame.size.0 as f32, frame.size.1 as f32);
        let half_fov = (frame.scene.camera.fov_y_deg * 0.5).to_radians();
        let clip_from_world = frame.scene.camera.clip_from_world(width / height);
        let shrink = glam::Mat4::from_scale(glam::Vec3::new(1.0 / widening, 1.0 / widening, 1.0));
        let mirrored = shrink * clip_from_world * frame.floor.plane().mirror_from_world();
        glossy_target.view.write(
            frame.queue,
            &ViewUniforms::new(frame.scene, frame.floor, mirrored),
        );
        cull(
            frame.draw.objects,
            frame.draw.culling,
            &Frustum::from_clip(mirrored).in_front_of(frame.floor.plane()),
            &mut glossy_target.solids,
        );
        let texels_per_pixel = ((pixels.0 * pixels.1) as f32 / (width * height)).sqrt() / widening;
        // The lobe sampled reads the coarse estimate (group 3 of its floor); the footprint
        // neither draws nor reads one.
        let coarse = (self.rough_blur == RoughBlur::Lobe).then(|| {
            CoarseEstimate::fit(
                &mut self.coarse,
                frame.device,
                frame.size,
                &pipelines.source_layout,
                &pipelines.level_sampler,
            )
        });
        let uniforms = GlossyReflectionUniforms {
            placement: [
                1.0 / width,
                1.0 / height,
                texels_per_pixel,
                0.5 * height / half_fov.tan(),
            ],
            material: material_uniform(&frame.scene.floor),
            chain: [
                glossy_target.chain.level_count() as f32,
                1.0 / widening,
                0.0,
                0.0,
            ],
            coarse: coarse_uniform(frame.size, frame.coarse_glossy),
            // Only the footprint reads the table: the lobe sampled is spared its computing
            // while the roughness slider moves.
            lobe: if self.rough_blur == RoughBlur::Footprint {
                lobe_uniform(&mut self.lobe, &frame.scene.floor)
            } else {
                Zeroable::zeroed()
            },
        };
        frame
            .queue
            .write_buffer(&glossy_target.uniforms, 0, bytemuck::bytes_of(&uniforms));
        Self::draw_reflection(
            frame,
            encoder,
            Reflection {
                colour: glossy_target.chain.level(0),
                depth: glossy_target.depth.view(),
                view: &glossy_target.view.bind_group,
                solids: &glossy_target.solids,
                mirror: 0,
            },
            &pipelines.mirrored,
        );
        glossy_target
            .chain
            .encode_next_levels(encoder, &pipelines.next_level, None);
        if let Some(coarse) = coarse.filter(|_| frame.coarse_glossy) {
            let mut pass = coarse.begin_pass(frame, encoder, "texture: glossy floor, coarse");
            pass.set_pipeline(&pipelines.coarse_floor);
            pass.set_bind_group(2, &glossy_target.bind_group, &[]);
            frame.draw.buffers.draw_floor(&mut pass);
        }
    }

    /// The rough floor in the main pass, [`TextureReflection::prepare_glossy`] done.
    fn draw_glossy_floor(&self, frame: &Frame<'_>, pass: &mut wgpu::RenderPass<'_>) {
        let pipelines = self
            .pipelines
            .glossy
            .get()
            .expect("built by prepare_glossy");
        let target = self.glossy.as_ref().expect("made by prepare_glossy");
        pass.set_bind_group(0, frame.draw.real_view, &[]);
        pass.set_bind_group(2, &target.bind_group, &[]);
        pass.set_stencil_reference(1);
        if self.rough_blur == RoughBlur::Footprint {
            pass.set_pipeline(&pipelines.footprint_floor);
        } else {
            let coarse = self.coarse.as_ref().expect("made by prepare_glossy");
            pass.set_bind_group(3, coarse.bind_group(), &[]);
            if frame.coarse_glossy {
                pass.set_pipeline(&pipelines.wide_floor);
                frame.draw.buffers.draw_floor(pass);
            }
            pass.set_pipeline(&pipelines.floor);
        }
        frame.draw.buffers.draw_floor(pass);
        pass.set_stencil_reference(0);
    }
}

impl TextureReflection {
    /// drei's rough floor: the reflection target blurred in place, by roughness.
    fn blur_by_kawase(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        let kawase = Rc::clone(&self.pipelines.kawase);
        let pipelines =
            kawase.get_or_init(|| KawasePipelines::new(frame.device, REFLECTION_FORMAT));
        let target = self.targets.first().expect("made before the blur");
        let blur = self.kawase.get_or_insert_with(|| {
            KawaseBlur::new(
                frame.device,
                pipelines,
                target.colour.view(),
                target.colour.size(),
                REFLECTION_FORMAT,
            )
        });
        let mix = blur_mix(frame.scene.floor.roughness);
        blur.encode(encoder, pipelines, target.colour.view(), mix);
    }
}

/// The lobe table of `floor`'s material as `GlossyReflection.lobe` holds it, from `cache`
/// where that was made for the same material and reflectivity.
fn lobe_uniform(
    cache: &mut Option<(GlossyMaterial, f32, [LobeBinUniform; LOBE_BINS])>,
    floor: &crate::scene::Floor,
) -> [LobeBinUniform; LOBE_BINS] {
    let material = floor.material();
    let fresh = |(m, r, _): &(GlossyMaterial, f32, _)| *m == material && *r == floor.reflectivity;
    if !cache.as_ref().is_some_and(fresh) {
        let table = LobeTable::new(&material, floor.reflectivity);
        let bins = table.bins.map(|lobe| {
            let q = lobe.quarters;
            LobeBinUniform {
                centre: q.map(|q| q.centre),
                spread_in_plane: q.map(|q| q.spread_in_plane),
                spread_across: q.map(|q| q.spread_across),
                albedo: [lobe.albedo, 0.0, 0.0, 0.0],
            }
        });
        *cache = Some((material, floor.reflectivity, bins));
    }
    cache.as_ref().expect("just made").2
}

impl GlossyTarget {
    fn new(
        frame: &Frame<'_>,
        pipelines: &GlossyPipelines,
        layout: &wgpu::BindGroupLayout,
        pixels: (u32, u32),
    ) -> Self {
        let device = frame.device;
        let chain = MipChain::new(
            device,
            "texture: reflection levels",
            pixels,
            REFLECTION_FORMAT,
            &pipelines.source_layout,
            &pipelines.level_sampler,
        );
        let uniforms =
            uniform_buffer::<GlossyReflectionUniforms>(device, "texture: glossy uniforms");
        let bind_group = uniform_texture_sampler_group(
            device,
            "texture: glossy floor",
            layout,
            &uniforms,
            chain.all_levels(),
            &pipelines.chain_sampler,
        );
        Self {
            chain,
            depth: OwnedTarget::new(
                device,
                "texture: glossy reflection depth",
                pixels,
                DEPTH_FORMAT,
                wgpu::TextureUsages::empty(),
            ),
            view: ViewBinding::new(
                device,
                frame.draw.pipelines.view_layout(),
                "view: mirrored, widened",
            ),
            uniforms,
            bind_group,
            size: pixels,
            solids: Vec::new(),
        }
    }
}

impl ReflectionMethod for TextureReflection {
    fn resize(&mut self, _device: &wgpu::Device, size: (u32, u32)) {
        let pixels = self.size.pixels(size);
        if pixels == self.pixels && !self.targets.is_empty() {
            return;
        }
        // The old targets are destroyed as they are dropped (see `OwnedTarget`); the frame
        // makes those it needs.
        self.pixels = pixels;
        self.targets.clear();
        self.glossy = None;
        self.kawase = None;
    }

    fn release(&mut self) {
        self.targets.clear();
        self.glossy = None;
        self.coarse = None;
        self.kawase = None;
    }

    fn encode(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        let rough = !frame.scene.floor.is_mirror();
        let floor_seen = frame.draw.visible_mirrors.contains(&0);
        // The floor's lobe in its own chain; the other mirrors, perfect, as on a mirror floor.
        let glossy_floor = floor_seen
            && rough
            && matches!(self.rough_blur, RoughBlur::Lobe | RoughBlur::Footprint);
        if glossy_floor {
            self.prepare_glossy(frame, encoder);
        }
        let mirrors = frame.draw.mirrors.len();
        while self.targets.len() < mirrors {
            let target = self.new_target(frame.device);
            self.targets.push(target);
        }
        let uniforms = ReflectionUniforms {
            target_from_pixel: [1.0 / frame.size.0 as f32, 1.0 / frame.size.1 as f32],
            _padding: [0.0; 2],
        };
        frame
            .queue
            .write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        let sharp = |mirror: &usize| !(glossy_floor && *mirror == 0);
        for &mirror in frame.draw.visible_mirrors.iter().filter(|m| sharp(m)) {
            let (target, views) = (&self.targets[mirror], &frame.draw.mirrors[mirror]);
            Self::draw_reflection(
                frame,
                encoder,
                Reflection {
                    colour: target.colour.view(),
                    depth: target.depth.view(),
                    view: &views.mirrored.bind_group,
                    solids: &views.mirrored_solids,
                    mirror,
                },
                &self.pipelines.mirrored,
            );
        }
        if floor_seen && rough && self.rough_blur == RoughBlur::Kawase {
            self.blur_by_kawase(frame, encoder);
        }
        // From on or below a mirror there is no reflection to see, nor its front.
        let mut pass = frame.begin_main_pass(encoder, "texture");
        if glossy_floor {
            self.draw_glossy_floor(frame, &mut pass);
        }
        pass.set_pipeline(&self.pipelines.floor_reflected);
        for &mirror in frame.draw.visible_mirrors.iter().filter(|m| sharp(m)) {
            pass.set_bind_group(0, &frame.draw.mirrors[mirror].real.bind_group, &[]);
            pass.set_bind_group(2, &self.targets[mirror].bind_group, &[]);
            frame.draw.buffers.draw_mirror(&mut pass, mirror);
        }
        pass.set_bind_group(0, frame.draw.real_view, &[]);
        frame.draw.draw_objects(&mut pass);
    }
}
