//! The rough floor as the web's planar reflectors draw it today, for `texture@256-kawase`:
//! drei's `MeshReflectorMaterial` as its documentation describes it (written from that, not from
//! its code). The reflection target is blurred by five Kawase passes, each averaging four
//! bilinear taps at diagonal offsets that grow from pass to pass (0.5, 1.5, 2.5, 2.5 and 3.5
//! texels, the classic sequence), and the last pass is blended over the sharp target by
//! `mixBlur * roughness`. Then the floor samples the target as the mirror does. The blur is one
//! size everywhere: nothing in it knows how far a reflected thing stands from the floor, so
//! there is no contact hardening. It is on the chart to show what users get, against the truth.

use wgpu::util::DeviceExt;

use super::mip_chain::level_pipeline;
use super::pipeline::{uniform_texture_sampler_group, uniform_texture_sampler_layout};
use super::{begin_colour_pass, OwnedTarget};

/// Each pass's tap offset, in texels of the pass's source.
const PASS_OFFSETS: [f32; 5] = [0.5, 1.5, 2.5, 2.5, 3.5];

/// drei's `mixBlur`: how much of the blurred target roughness mixes in. 1, the default its
/// documentation states for the property and the value its examples use.
const MIX_BLUR: f32 = 1.0;

/// How much of the blurred target a floor of `roughness` shows.
pub(crate) fn blur_mix(roughness: f32) -> f32 {
    (MIX_BLUR * roughness).clamp(0.0, 1.0)
}

/// Mirrors `KawasePass` in `shaders/kawase.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct KawasePass {
    offset: [f32; 4],
}

/// What every size of the variant blurs with; built by its first rough frame.
pub(crate) struct KawasePipelines {
    pass: wgpu::RenderPipeline,
    /// The last pass, blended over the sharp target by the blend constant.
    last_pass: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    /// One uniform buffer per pass, holding its offset.
    offsets: Vec<wgpu::Buffer>,
}

impl KawasePipelines {
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("texture: kawase.wgsl"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::KAWASE.into()),
        });
        let layout = uniform_texture_sampler_layout(device, "texture: kawase pass");
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("texture: kawase"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pass = level_pipeline(
            device,
            "texture: kawase pass",
            &pipeline_layout,
            &module,
            "fs_kawase",
            format,
        );
        let last_pass = level_pipeline(
            device,
            "texture: kawase, last pass",
            &pipeline_layout,
            &module,
            "fs_kawase",
            wgpu::ColorTargetState {
                format,
                // blurred * mix + sharp * (1 - mix)
                blend: Some(wgpu::BlendState {
                    color: wgpu::BlendComponent {
                        src_factor: wgpu::BlendFactor::Constant,
                        dst_factor: wgpu::BlendFactor::OneMinusConstant,
                        operation: wgpu::BlendOperation::Add,
                    },
                    alpha: wgpu::BlendComponent::REPLACE,
                }),
                write_mask: wgpu::ColorWrites::COLOR,
            },
        );
        let offsets = PASS_OFFSETS
            .iter()
            .map(|&offset| {
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("texture: kawase pass offset"),
                    contents: bytemuck::bytes_of(&KawasePass {
                        offset: [offset, 0.0, 0.0, 0.0],
                    }),
                    usage: wgpu::BufferUsages::UNIFORM,
                })
            })
            .collect();
        Self {
            pass,
            last_pass,
            layout,
            sampler: device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("texture: kawase"),
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                ..Default::default()
            }),
            offsets,
        }
    }
}

/// The ping-pong targets of one target size, and each pass's bind group.
pub(crate) struct KawaseBlur {
    ping: OwnedTarget,
    pong: OwnedTarget,
    /// Pass k reads the sharp target (k = 0), then ping and pong in turn.
    sources: Vec<wgpu::BindGroup>,
}

impl KawaseBlur {
    /// Targets for blurring `sharp`, a reflection target of `size`.
    pub fn new(
        device: &wgpu::Device,
        pipelines: &KawasePipelines,
        sharp: &wgpu::TextureView,
        size: (u32, u32),
        format: wgpu::TextureFormat,
    ) -> Self {
        let target = |label| {
            OwnedTarget::new(
                device,
                label,
                size,
                format,
                wgpu::TextureUsages::TEXTURE_BINDING,
            )
        };
        let (ping, pong) = (
            target("texture: kawase ping"),
            target("texture: kawase pong"),
        );
        let sources = pipelines
            .offsets
            .iter()
            .enumerate()
            .map(|(k, offset)| {
                let source = match k {
                    0 => sharp,
                    k if k % 2 == 1 => ping.view(),
                    _ => pong.view(),
                };
                uniform_texture_sampler_group(
                    device,
                    "texture: kawase pass",
                    &pipelines.layout,
                    offset,
                    source,
                    &pipelines.sampler,
                )
            })
            .collect();
        Self {
            ping,
            pong,
            sources,
        }
    }

    /// The passes, the last one blended into `sharp` (the view [`KawaseBlur::new`] was given)
    /// by `mix`.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        pipelines: &KawasePipelines,
        sharp: &wgpu::TextureView,
        mix: f32,
    ) {
        let last = self.sources.len() - 1;
        for (k, source) in self.sources.iter().enumerate() {
            let (target, load) = match k {
                k if k == last => (sharp, wgpu::LoadOp::Load),
                k if k % 2 == 0 => (self.ping.view(), wgpu::LoadOp::Clear(wgpu::Color::BLACK)),
                _ => (self.pong.view(), wgpu::LoadOp::Clear(wgpu::Color::BLACK)),
            };
            let mut pass = begin_colour_pass(encoder, "texture: kawase pass", target, load);
            if k == last {
                pass.set_pipeline(&pipelines.last_pass);
                let mix = f64::from(mix);
                pass.set_blend_constant(wgpu::Color {
                    r: mix,
                    g: mix,
                    b: mix,
                    a: mix,
                });
            } else {
                pass.set_pipeline(&pipelines.pass);
            }
            pass.set_bind_group(0, source, &[]);
            pass.draw(0..3, 0..1);
        }
    }
}
