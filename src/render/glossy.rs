//! The rough floor's GPU side, for `geometric`: the prefiltered video chain (built once per new
//! video frame, `shaders/prefilter.wgsl`), the material and the screen in a uniform block, and
//! the glossy polygon's two pipelines (`shaders/geometric_glossy.wgsl`, which samples the lobe
//! and looks each sample up in the chain): the coarse pass ([`super::coarse`]) and the polygon
//! in the frame, which reads the coarse estimate where the blur is wide and computes its own
//! where it is narrow. The polygon itself
//! is the reflection of the screen grown by the blur's reach ([`blur_margin`], from the lobe
//! table), drawn by the geometric method as it draws its mirror polygon. See
//! `../shared/GLOSSY.md`.

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

use super::coarse::{coarse_pipeline, coarse_uniform, CoarseEstimate};
use super::mip_chain::{
    chain_sampler, level_pipeline, level_sampler, prefilter_module_and_layout, ChainContent,
    MipChain, NEXT_LEVEL_ENTRY,
};
use super::pipeline::{
    uniform_buffer, uniform_texture_sampler_group, uniform_texture_sampler_layout, PipelineSpec,
};
use super::scene_draw::ScenePipelines;
use super::Frame;
use crate::geometry::{reflection_corners, Plane};
use crate::glossy::ltc::{self, LtcCell, ANGLE_BINS};
use crate::glossy::{GlossyMaterial, LobeTable};
use crate::scene::Floor;

/// The chain's border each side, in screen widths and heights, where the blurred screen fades
/// to nothing. Mirrors `BORDER` in `shaders/prefilter.wgsl`. Half the screen: at roughness 0.5
/// the lobe's core reaches about that far past the edge from the top of a screen its own
/// height above the floor; the tails beyond it are cut.
pub(crate) const BORDER: f32 = 0.5;

/// The screen's part of the bordered square, the same in both axes: the rest of each level
/// is border, nothing.
const SCREEN_IN_CHAIN: ChainContent = ChainContent {
    uv_min: BORDER / (1.0 + 2.0 * BORDER),
    uv_max: (1.0 + BORDER) / (1.0 + 2.0 * BORDER),
};

/// The lobe's directions per fragment, each a lookup in the chain (`glossy_estimate`). Measured
/// against the truth (`tests/glossy.rs`, bare room, 240x144): 16 samples reach mean FLIP 0.04-0.06
/// over the reflection at roughness 0.15-0.5, 32 reach 0.02-0.04; the truth's own noise there
/// is about 0.013.
pub(crate) const LOBE_SAMPLES: u32 = 32;

/// 8-bit sRGB, which renders and filters on WebGPU and WebGL2 alike; premultiplied linear
/// colour, decoded before filtering.
const CHAIN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// Mirrors `Glossy` in `shaders/geometric_glossy.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
struct GlossyUniforms {
    screen_origin: [f32; 4],
    u_from_world: [f32; 4],
    v_from_world: [f32; 4],
    chain: [f32; 4],
    material: [f32; 4],
    coarse: [f32; 4],
    screen_across: [f32; 4],
    screen_down: [f32; 4],
    ltc_matrix: [[f32; 4]; ANGLE_BINS],
    ltc_reflectance: [[f32; 4]; ANGLE_BINS / 4],
}

/// How `geometric` estimates a rough floor's reflection of the screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GlossyEstimate {
    /// The screen as an area light: the lobe's share over it by linearly transformed cosines,
    /// in closed form, and one lookup of the video blurred by the lobe's footprint
    /// (`shaders/geometric_ltc.wgsl`). Under [`ltc::MIN_ROUGHNESS`] the sampled lobe draws.
    #[default]
    AreaLight,
    /// The lobe sampled in 32 directions, each looked up in the chain blurred by its share
    /// (`shaders/geometric_glossy.wgsl`): the reference, several times dearer.
    SampledLobe,
}

/// The name given is neither estimate's.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown glossy estimate {0:?}: expected \"area-light\" or \"sampled-lobe\"")]
pub struct UnknownGlossyEstimate(pub String);

impl GlossyEstimate {
    /// Both, the default first.
    pub const ALL: [GlossyEstimate; 2] = [GlossyEstimate::AreaLight, GlossyEstimate::SampledLobe];

    /// The name the API, the page's address and the element's attribute use.
    pub fn name(self) -> &'static str {
        match self {
            GlossyEstimate::AreaLight => "area-light",
            GlossyEstimate::SampledLobe => "sampled-lobe",
        }
    }
}

impl std::str::FromStr for GlossyEstimate {
    type Err = UnknownGlossyEstimate;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|e| e.name() == name)
            .ok_or_else(|| UnknownGlossyEstimate(name.to_owned()))
    }
}

/// The video frame blurred at every scale, in a bordered square.
struct VideoChain {
    levels: MipChain,
    /// The video size it was made for.
    video_size: (u32, u32),
}

/// One estimate's pipelines.
struct EstimatePipelines {
    /// The polygon in the frame where the wide draw left it: each fragment computes its own
    /// estimate (mixed with the coarse one where the blur is neither narrow nor wide).
    frame: wgpu::RenderPipeline,
    /// The polygon into the coarse target.
    coarse: wgpu::RenderPipeline,
}

/// The frame's glossy polygon, in the order drawn.
pub(crate) struct GlossyDraws<'a> {
    /// Where the blur is wide: the coarse estimate read back, the stencil marked; elsewhere
    /// discarded (`fs_wide_blur`). `None` when every pixel computes its own.
    pub wide: Option<&'a wgpu::RenderPipeline>,
    /// The pixels the wide draw left unmarked: the estimate computed there.
    pub own: &'a wgpu::RenderPipeline,
}

/// What the glossy `geometric` draws with; built by the first rough frame, so that a mirror
/// floor's start-up pays nothing for it.
pub(crate) struct GlossyPolygon {
    /// The lobe sampled (`fs_glossy`, `fs_glossy_coarse`).
    sampled: EstimatePipelines,
    /// The screen an LTC area light (`fs_area_light`, `fs_area_light_coarse`).
    area_light: EstimatePipelines,
    /// Either estimate's polygon where the blur is wide (`fs_wide_blur`). On its own draw,
    /// before the estimate's, because a software rasteriser runs every lane through both
    /// sides of a branch: only the stencil keeps the estimate's cost off these pixels.
    wide: wgpu::RenderPipeline,
    /// Made for the drawing's size; group 3 of `pipeline` reads it.
    coarse: Option<CoarseEstimate>,
    video_prefilter: VideoPrefilter,
    /// Group 2 of the glossy polygon: the uniforms and the chain.
    layout: wgpu::BindGroupLayout,
    /// The video's own layout (a texture and a sampler), which the chain's passes read.
    source_layout: wgpu::BindGroupLayout,
    level_sampler: wgpu::Sampler,
    chain_sampler: wgpu::Sampler,
    uniforms: wgpu::Buffer,
    chain: Option<(VideoChain, wgpu::BindGroup)>,
    /// The video upload the chain holds.
    chain_upload: Option<u64>,
    /// The lobe table and the material it was computed for: recomputed only when that changes.
    table: Option<(GlossyMaterial, LobeTable)>,
    /// The LTC fit's row at a roughness.
    ltc_row: Option<(f32, [LtcCell; ANGLE_BINS])>,
    prefilters: u64,
}

impl GlossyPolygon {
    pub fn new(
        device: &wgpu::Device,
        shared: &ScenePipelines,
        video_layout: &wgpu::BindGroupLayout,
        target_format: wgpu::TextureFormat,
    ) -> Self {
        let module = |label, source: &str| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            })
        };
        let polygon_module = module(
            "geometric: geometric_glossy.wgsl",
            crate::shaders::GEOMETRIC_GLOSSY,
        );
        let layout = uniform_texture_sampler_layout(device, "geometric: glossy");
        let mut spec = PipelineSpec::opaque(
            "geometric: glossy reflection",
            &polygon_module,
            "vs_glossy",
            "fs_glossy",
            super::geometric::LAYOUT,
        );
        spec.blend = Some(PREMULTIPLIED_BLEND);
        // On the floor, drawn right after it and blended over it, no depth test (the depth
        // is the floor's; see geometric.rs).
        spec.depth_write = false;
        spec.depth_compare = wgpu::CompareFunction::Always;
        // The polygon's mark (geometric.rs): the wide draw marks what it draws, and the
        // estimate's draw, the same test, is left the rest.
        spec.stencil = super::geometric::polygon_stencil();
        // Group 3, the coarse estimate: a texture and a sampler, as the video's group.
        let polygon_layout =
            shared.layout_with(device, "geometric: glossy", &[&layout, video_layout]);
        let coarse_layout = shared.layout_with(device, "geometric: glossy, coarse", &[&layout]);
        let mut pipelines = |label, frame_entry, coarse_entry| {
            spec.label = label;
            spec.fragment_entry = frame_entry;
            let frame = spec.build(device, &polygon_layout, target_format);
            spec.fragment_entry = coarse_entry;
            EstimatePipelines {
                frame,
                coarse: coarse_pipeline(device, spec.clone(), &coarse_layout),
            }
        };
        let sampled = pipelines(
            "geometric: glossy reflection, lobe sampled",
            "fs_glossy",
            "fs_glossy_coarse",
        );
        let area_light = pipelines(
            "geometric: glossy reflection, area light",
            "fs_area_light",
            "fs_area_light_coarse",
        );

        spec.label = "geometric: glossy reflection, wide blur";
        spec.fragment_entry = "fs_wide_blur";
        let wide = spec.build(device, &polygon_layout, target_format);

        Self {
            sampled,
            area_light,
            wide,
            coarse: None,
            video_prefilter: VideoPrefilter::new(device, video_layout),
            layout,
            source_layout: video_layout.clone(),
            level_sampler: level_sampler(device, "geometric: chain level"),
            chain_sampler: chain_sampler(device, "geometric: chain"),
            uniforms: uniform_buffer::<GlossyUniforms>(device, "geometric: glossy"),
            chain: None,
            chain_upload: None,
            table: None,
            ltc_row: None,
            prefilters: 0,
        }
    }

    /// How many times the chain was rebuilt: once per new video frame drawn rough.
    pub fn prefilters(&self) -> u64 {
        self.prefilters
    }

    /// Frees the chain and the coarse target (the method is no longer drawn).
    pub fn release(&mut self) {
        self.coarse = None;
        self.chain = None;
        self.chain_upload = None;
    }

    /// The chain brought up to the current video frame (its passes into `encoder`, before the
    /// frame's), the uniforms written; returns the margin, in uv, by which the screen is grown
    /// for the polygon.
    pub fn prepare(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) -> f32 {
        let video = frame.video.texture();
        let video_size = (video.width(), video.height());
        if self
            .chain
            .as_ref()
            .is_none_or(|(chain, _)| chain.video_size != video_size)
        {
            let chain = self.create_chain(frame.device, video_size);
            let bind_group = uniform_texture_sampler_group(
                frame.device,
                "geometric: glossy",
                &self.layout,
                &self.uniforms,
                chain.levels.all_levels(),
                &self.chain_sampler,
            );
            self.chain = Some((chain, bind_group));
            self.chain_upload = None;
        }
        CoarseEstimate::fit(
            &mut self.coarse,
            frame.device,
            frame.size,
            &self.source_layout,
            &self.level_sampler,
        );
        if self.chain_upload != Some(frame.video.uploads()) {
            self.prefilter(frame, encoder);
            self.chain_upload = Some(frame.video.uploads());
            self.prefilters += 1;
        }
        let floor = &frame.scene.floor;
        let material = floor.material();
        // Only the spreads and the shift are used (the polygon's reach), which the
        // reflectivity does not change: the table follows the material alone.
        if self.table.as_ref().is_none_or(|(m, _)| *m != material) {
            self.table = Some((material, LobeTable::new(&material, 1.0)));
        }
        if self
            .ltc_row
            .as_ref()
            .is_none_or(|(r, _)| *r != material.roughness)
        {
            self.ltc_row = Some((material.roughness, ltc::row_at(material.roughness)));
        }
        let row = &self.ltc_row.as_ref().expect("just made").1;
        let mut ltc_reflectance = [[0.0; 4]; ANGLE_BINS / 4];
        for (i, cell) in row.iter().enumerate() {
            ltc_reflectance[i / 4][i % 4] = cell.reflectance(&material, floor.reflectivity);
        }
        let table = &self.table.as_ref().expect("just made").1;
        let corners = &frame.scene.screen.corners;
        let margin = blur_margin(table, frame.floor.plane(), frame.scene.camera.eye, corners);
        let [top_left, top_right, _, bottom_left] = *corners;
        let (across, down) = (top_right - top_left, bottom_left - top_left);
        let levels = self
            .chain
            .as_ref()
            .map_or(1, |(c, _)| c.levels.level_count());
        let uniforms = GlossyUniforms {
            screen_origin: top_left.extend(0.0).to_array(),
            u_from_world: (across / across.length_squared())
                .extend(video_size.0 as f32)
                .to_array(),
            v_from_world: (down / down.length_squared())
                .extend(video_size.1 as f32)
                .to_array(),
            chain: [BORDER, levels as f32, 0.0, 0.0],
            material: material_uniform(floor),
            coarse: coarse_uniform(frame.size, frame.coarse_glossy),
            screen_across: across.extend(0.0).to_array(),
            screen_down: down.extend(0.0).to_array(),
            ltc_matrix: row.map(|c| [c.m00, c.m02, c.m20, c.m22]),
            ltc_reflectance,
        };
        frame
            .queue
            .write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        margin
    }

    /// The coarse pass, its target cleared to nothing and groups 0 to 2 bound; the pipeline to
    /// draw the grown polygon with in it.
    pub fn begin_coarse_pass<'e>(
        &self,
        frame: &Frame<'_>,
        encoder: &'e mut wgpu::CommandEncoder,
    ) -> (wgpu::RenderPass<'e>, &wgpu::RenderPipeline) {
        let coarse = self.coarse.as_ref().expect("prepare made the target");
        let mut pass = coarse.begin_pass(frame, encoder, "geometric: glossy, coarse");
        let (_, chain) = self.chain.as_ref().expect("prepare made the chain");
        pass.set_bind_group(2, chain, &[]);
        (pass, &self.pipelines(frame).coarse)
    }

    /// The pipelines of the frame's estimate: the area light unless the sampled lobe is asked
    /// for or the floor is under the LTC table's least roughness.
    fn pipelines(&self, frame: &Frame<'_>) -> &EstimatePipelines {
        if frame.glossy_estimate == GlossyEstimate::AreaLight
            && frame.scene.floor.roughness >= ltc::MIN_ROUGHNESS
        {
            &self.area_light
        } else {
            &self.sampled
        }
    }

    /// Binds groups 2 and 3 into `pass`, after the coarse pass; the pipelines to draw the
    /// grown polygon with.
    pub fn bind(&self, frame: &Frame<'_>, pass: &mut wgpu::RenderPass<'_>) -> GlossyDraws<'_> {
        let (_, chain) = self.chain.as_ref().expect("prepare made the chain");
        let coarse = self.coarse.as_ref().expect("prepare made the target");
        pass.set_bind_group(2, chain, &[]);
        pass.set_bind_group(3, coarse.bind_group(), &[]);
        GlossyDraws {
            wide: frame.coarse_glossy.then_some(&self.wide),
            own: &self.pipelines(frame).frame,
        }
    }

    fn create_chain(&self, device: &wgpu::Device, video_size: (u32, u32)) -> VideoChain {
        VideoChain {
            levels: MipChain::new(
                device,
                "geometric: prefiltered video",
                chain_size(video_size),
                CHAIN_FORMAT,
                &self.source_layout,
                &self.level_sampler,
            ),
            video_size,
        }
    }

    fn prefilter(&self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        let (chain, _) = self.chain.as_ref().expect("made before");
        self.video_prefilter.encode(
            encoder,
            &chain.levels,
            frame.video.source_bind_group(),
            Some(&SCREEN_IN_CHAIN),
        );
    }
}

/// The passes that prefilter a video frame into its chain (`shaders/prefilter.wgsl`).
struct VideoPrefilter {
    first_level: wgpu::RenderPipeline,
    next_level: wgpu::RenderPipeline,
}

impl VideoPrefilter {
    fn new(device: &wgpu::Device, video_layout: &wgpu::BindGroupLayout) -> Self {
        let (module, layout) =
            prefilter_module_and_layout(device, "geometric: prefilter", video_layout);
        let pass = |label, fragment_entry| {
            level_pipeline(
                device,
                label,
                &layout,
                &module,
                fragment_entry,
                CHAIN_FORMAT,
            )
        };
        Self {
            first_level: pass("geometric: prefilter, level 0", "fs_first_level"),
            next_level: pass("geometric: prefilter, next level", NEXT_LEVEL_ENTRY),
        }
    }

    /// Level 0 of `chain` from the video (`video`, its source bind group), each next level
    /// from the last, drawn within `content` (the screen's part; `None`, whole).
    fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        chain: &MipChain,
        video: &wgpu::BindGroup,
        content: Option<&ChainContent>,
    ) {
        {
            let mut pass = chain.begin_level_pass(encoder, 0, content);
            pass.set_pipeline(&self.first_level);
            pass.set_bind_group(0, video, &[]);
            pass.draw(0..3, 0..1);
        }
        chain.encode_next_levels(encoder, &self.next_level, content);
    }
}

/// The chain's level 0 for a video of `video_size`: each texel spans two video texels, and the
/// border widens the square.
fn chain_size(video_size: (u32, u32)) -> (u32, u32) {
    let side = |video: u32| ((video as f32 * (1.0 + 2.0 * BORDER) / 2.0).ceil() as u32).max(1);
    (side(video_size.0), side(video_size.1))
}

/// The material as `lobe_sample` in `shaders/ggx.wgsl` takes it: GGX alpha, Schlick's F0 or
/// -1 for the constant reflectivity, the reflectivity, and the samples per fragment.
pub(crate) fn material_uniform(floor: &Floor) -> [f32; 4] {
    let material = floor.material();
    [
        material.ggx().alpha,
        material.fresnel_f0.unwrap_or(-1.0),
        floor.reflectivity,
        LOBE_SAMPLES as f32,
    ]
}

/// Blends a premultiplied colour: `src + dst (1 - src.a)`.
const PREMULTIPLIED_BLEND: wgpu::BlendState = wgpu::BlendState {
    color: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
        operation: wgpu::BlendOperation::Add,
    },
    alpha: wgpu::BlendComponent::REPLACE,
};

/// How far past its edges, in uv, the blurred screen still shows in the floor: three sigmas
/// of the lobe's wide Gaussian (the shader's halo, 2.7 times its quartile sigma) plus its shift, where the rays from the screen's corners travel farthest
/// relative to how squarely they meet it; at most the chain's border, past which the chain
/// holds nothing.
pub(crate) fn blur_margin(table: &LobeTable, floor: &Plane, eye: Vec3, corners: &[Vec3; 4]) -> f32 {
    let Some(reflections) = reflection_corners(floor, eye, corners) else {
        return BORDER;
    };
    let [top_left, top_right, _, bottom_left] = *corners;
    let screen_normal = (bottom_left - top_left).cross(top_right - top_left);
    let (width, height) = (
        (top_right - top_left).length(),
        (bottom_left - top_left).length(),
    );
    let n = floor.normal();
    let mut margin: f32 = 0.0;
    for (corner, reflection) in corners.iter().zip(reflections) {
        let lobe = table.at((eye - reflection)
            .normalize_or_zero()
            .dot(n)
            .clamp(0.0, 1.0));
        let ray = *corner - reflection;
        let facing = ray
            .normalize_or_zero()
            .dot(screen_normal.normalize_or_zero())
            .abs();
        let reach = ray.length() * (3.0 * 2.7 * lobe.spread_in_plane + lobe.shift.abs());
        margin = margin.max(reach / facing.max(1e-3) / width.min(height));
    }
    margin.min(BORDER)
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::{chain_size, VideoPrefilter, CHAIN_FORMAT, SCREEN_IN_CHAIN};
    use crate::headless::{ensure_runtime_dir, Gpu, Native};
    use crate::render::mip_chain::{level_sampler, ChainContent, MipChain};
    use crate::render::readback::read_level_rgba;
    use crate::render::video::VideoTexture;

    /// The chain's passes drawn over the screen's part of the bordered square alone leave
    /// every level as drawing each whole does, texel for texel: the clear holds what the
    /// border would, nothing, and what the kernels carry past the screen's edges is kept. A
    /// white frame, whose spill past the edges is the widest; an odd size, whose levels do not
    /// halve evenly.
    #[test]
    fn the_chain_drawn_over_the_screen_alone_is_the_chain_drawn_whole() {
        ensure_runtime_dir();
        let gpu = Gpu::new().expect("a Vulkan adapter");
        let (device, queue) = (&gpu.device, &gpu.queue);
        let video_size = (90, 50);
        let mut video = VideoTexture::new(device, queue);
        let white = vec![255; (4 * video_size.0 * video_size.1) as usize];
        video
            .upload_rgba(device, queue, video_size.0, video_size.1, &white)
            .expect("a small frame");
        let prefilter = VideoPrefilter::new(device, video.source_layout());
        let sampler = level_sampler(device, "test");
        let levels = |content: Option<&ChainContent>| {
            let chain = MipChain::new(
                device,
                "test",
                chain_size(video_size),
                CHAIN_FORMAT,
                video.source_layout(),
                &sampler,
            );
            let mut encoder = device.create_command_encoder(&Default::default());
            prefilter.encode(&mut encoder, &chain, video.source_bind_group(), content);
            queue.submit([encoder.finish()]);
            (0..chain.level_count() as u32)
                .map(|level| {
                    pollster::block_on(read_level_rgba(
                        device,
                        queue,
                        chain.texture(),
                        level,
                        &Native,
                    ))
                    .expect("read back")
                })
                .collect::<Vec<_>>()
        };
        let whole = levels(None);
        let cut = levels(Some(&SCREEN_IN_CHAIN));
        // Not vacuous: the next levels hold some of the screen in texels left of its edge,
        // which passes cut at the edge would lose.
        let spilled = whole.iter().enumerate().skip(1).any(|(level, texels)| {
            let width = (chain_size(video_size).0 as usize >> level).max(1);
            let edge = (SCREEN_IN_CHAIN.uv_min * width as f32).floor() as usize;
            edge > 0
                && texels
                    .chunks_exact(4 * width)
                    .any(|row| row[4 * (edge - 1) + 3] > 0)
        });
        assert!(spilled, "no level holds anything past the screen's edge");
        for (level, (whole, cut)) in whole.iter().zip(&cut).enumerate() {
            assert!(
                whole == cut,
                "level {level} differs where the passes are cut to the screen"
            );
        }
    }
}
