//! A texture blurred at every scale for a rough floor: one texture, a mip level per halving,
//! each level drawn from the one before by a full-screen pass of `shaders/prefilter.wgsl`.
//! Glossy `geometric` keeps one of the video frame (its level 0 drawn from the video, in a
//! bordered square), glossy `texture` one of its reflection target (level 0 is the reflection
//! pass itself).

use super::pipeline::texture_sampler_group;

/// The fixed-point kernel of `fs_next_level`: level k + 1 from level k.
pub(crate) const NEXT_LEVEL_ENTRY: &str = "fs_next_level";

/// A full-screen pass (`shaders/fullscreen.wgsl`'s vertex stage, then `fragment_entry` of
/// `module`) into `target` (a format, or a format with blending), reading what `layout` binds.
pub(crate) fn level_pipeline(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    fragment_entry: &str,
    target: impl Into<wgpu::ColorTargetState>,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_fullscreen"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(fragment_entry),
            compilation_options: Default::default(),
            targets: &[Some(target.into())],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The prefilter module and a pipeline layout that binds one texture and its sampler (the
/// video's layout), for the passes that make a chain's levels.
pub(crate) fn prefilter_module_and_layout(
    device: &wgpu::Device,
    label: &str,
    source_layout: &wgpu::BindGroupLayout,
) -> (wgpu::ShaderModule, wgpu::PipelineLayout) {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(crate::shaders::PREFILTER.into()),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &[Some(source_layout)],
        immediate_size: 0,
    });
    (module, layout)
}

/// The sampler each level pass reads the level before with: bilinear within the level.
pub(crate) fn level_sampler(device: &wgpu::Device, label: &str) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some(label),
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        mipmap_filter: wgpu::MipmapFilterMode::Nearest,
        ..Default::default()
    })
}

/// The sampler a rough floor reads a chain with: bilinear within a level, linear between.
pub(crate) fn chain_sampler(device: &wgpu::Device, label: &str) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some(label),
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        mipmap_filter: wgpu::MipmapFilterMode::Linear,
        ..Default::default()
    })
}

/// Where a chain can hold anything but nothing: the source's own part of each level (a uv
/// rectangle, the same at every level), grown by the kernels' reach. Each level's pass draws
/// only there and the clear leaves the rest nothing, as drawing it would: in a bordered
/// square three quarters of each level are border, which a software rasteriser would shade
/// texel by texel every video frame.
pub(crate) struct ChainContent {
    pub uv_min: f32,
    pub uv_max: f32,
}

impl ChainContent {
    /// Texels each side past the content whose centres a level can reach. Level 0: half a
    /// texel (`fs_first_level`'s taps, a video texel out, count only on the screen). Each
    /// next level: its taps, 0.75 of a source texel out, read bilinearly up to a source
    /// texel further, so its reach is (the last's + 1.75) / 2 of its own texels, under 1.75
    /// at every level. The pass starts `REACH` texels before the texel holding the edge, so
    /// covers at least `REACH - 0.5` past it: 3 covers 1.75. (At the centres real level
    /// sizes have, the reach found is at most 1.25.)
    const REACH: u32 = 3;

    /// The first texel and the count drawn along an axis of `size` texels.
    fn texels(&self, size: u32) -> (u32, u32) {
        debug_assert!(0.0 <= self.uv_min && self.uv_min <= self.uv_max && self.uv_max <= 1.0);
        let first = ((self.uv_min * size as f32).floor() as u32).saturating_sub(Self::REACH);
        let end = (((self.uv_max * size as f32).ceil() as u32) + Self::REACH).min(size);
        (first, end.saturating_sub(first).max(1))
    }
}

pub(crate) struct MipChain {
    texture: wgpu::Texture,
    /// Every level, for the floor's sampling.
    all_levels: wgpu::TextureView,
    /// One view per level, each the target of one pass.
    levels: Vec<wgpu::TextureView>,
    /// `sources[k]` reads level k for the pass that writes level k + 1.
    sources: Vec<wgpu::BindGroup>,
}

impl MipChain {
    /// Levels down to one texel, each readable by `sampler` through `source_layout` (a
    /// texture and a sampler).
    pub fn new(
        device: &wgpu::Device,
        label: &str,
        size: (u32, u32),
        format: wgpu::TextureFormat,
        source_layout: &wgpu::BindGroupLayout,
        sampler: &wgpu::Sampler,
    ) -> Self {
        let level_count = 32 - size.0.max(size.1).leading_zeros();
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: size.0,
                height: size.1,
                depth_or_array_layers: 1,
            },
            mip_level_count: level_count,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            // Read back by the unit tests alone.
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | if cfg!(test) {
                    wgpu::TextureUsages::COPY_SRC
                } else {
                    wgpu::TextureUsages::empty()
                },
            view_formats: &[],
        });
        let levels: Vec<wgpu::TextureView> = (0..level_count)
            .map(|level| {
                texture.create_view(&wgpu::TextureViewDescriptor {
                    label: Some(label),
                    base_mip_level: level,
                    mip_level_count: Some(1),
                    ..Default::default()
                })
            })
            .collect();
        let sources = levels[..levels.len() - 1]
            .iter()
            .map(|view| texture_sampler_group(device, label, source_layout, view, sampler))
            .collect();
        Self {
            all_levels: texture.create_view(&wgpu::TextureViewDescriptor::default()),
            texture,
            levels,
            sources,
        }
    }

    pub fn all_levels(&self) -> &wgpu::TextureView {
        &self.all_levels
    }

    pub fn level(&self, level: usize) -> &wgpu::TextureView {
        &self.levels[level]
    }

    /// For the unit tests' readback (native only).
    #[cfg(all(test, not(target_arch = "wasm32")))]
    pub fn texture(&self) -> &wgpu::Texture {
        &self.texture
    }

    pub fn level_count(&self) -> usize {
        self.levels.len()
    }

    /// A pass into `level`, cleared to nothing, and drawing only within `content` there.
    pub fn begin_level_pass<'e>(
        &self,
        encoder: &'e mut wgpu::CommandEncoder,
        level: usize,
        content: Option<&ChainContent>,
    ) -> wgpu::RenderPass<'e> {
        let mut pass = super::begin_colour_pass(
            encoder,
            "mip chain level",
            &self.levels[level],
            wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
        );
        if let Some(content) = content {
            let size = self
                .texture
                .size()
                .mip_level_size(level as u32, wgpu::TextureDimension::D2);
            let (x, width) = content.texels(size.width);
            let (y, height) = content.texels(size.height);
            pass.set_scissor_rect(x, y, width, height);
        }
        pass
    }

    /// Every level after the first, each drawn from the one before by `next_level` (a
    /// [`level_pipeline`] of [`NEXT_LEVEL_ENTRY`]), within `content`.
    pub fn encode_next_levels(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        next_level: &wgpu::RenderPipeline,
        content: Option<&ChainContent>,
    ) {
        for level in 1..self.levels.len() {
            let mut pass = self.begin_level_pass(encoder, level, content);
            pass.set_pipeline(next_level);
            pass.set_bind_group(0, &self.sources[level - 1], &[]);
            pass.draw(0..3, 0..1);
        }
    }
}

/// On WebGPU a dropped texture keeps its memory until JavaScript collects it (see
/// `OwnedTarget`): destroyed at once instead.
impl Drop for MipChain {
    fn drop(&mut self) {
        self.texture.destroy();
    }
}
