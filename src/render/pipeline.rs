//! One description for every render pipeline the methods build, so each method states only
//! how its pipelines differ (blending, stencil, winding, depth).

/// How one pipeline differs from an opaque, depth-tested, back-face-culled draw.
#[derive(Clone)]
pub(crate) struct PipelineSpec<'a> {
    pub label: &'a str,
    pub module: &'a wgpu::ShaderModule,
    pub vertex_entry: &'a str,
    pub fragment_entry: &'a str,
    /// Empty for a draw that only marks the stencil (alpha is never written: the target
    /// stays opaque whatever a fragment's alpha says).
    pub color_writes: wgpu::ColorWrites,
    pub vertex_layout: wgpu::VertexBufferLayout<'a>,
    /// `None`: colour replaces what is there.
    pub blend: Option<wgpu::BlendState>,
    /// The mirrored pass flips winding: the mirror has determinant -1.
    pub front_face: wgpu::FrontFace,
    /// False for a pass with no depth-stencil target, which the depth and stencil fields
    /// then do not apply to.
    pub depth_attachment: bool,
    pub depth_write: bool,
    pub depth_compare: wgpu::CompareFunction,
    pub stencil: wgpu::StencilState,
    pub depth_bias: wgpu::DepthBiasState,
}

impl<'a> PipelineSpec<'a> {
    pub fn opaque(
        label: &'a str,
        module: &'a wgpu::ShaderModule,
        vertex_entry: &'a str,
        fragment_entry: &'a str,
        vertex_layout: wgpu::VertexBufferLayout<'a>,
    ) -> Self {
        Self {
            label,
            module,
            vertex_entry,
            fragment_entry,
            color_writes: wgpu::ColorWrites::COLOR,
            vertex_layout,
            blend: None,
            front_face: wgpu::FrontFace::Ccw,
            depth_attachment: true,
            depth_write: true,
            depth_compare: wgpu::CompareFunction::Less,
            stencil: wgpu::StencilState::default(),
            depth_bias: wgpu::DepthBiasState::default(),
        }
    }

    pub fn build(
        &self,
        device: &wgpu::Device,
        layout: &wgpu::PipelineLayout,
        target_format: wgpu::TextureFormat,
    ) -> wgpu::RenderPipeline {
        let targets = [Some(wgpu::ColorTargetState {
            format: target_format,
            blend: self.blend,
            write_mask: self.color_writes,
        })];
        let buffers = [Some(self.vertex_layout.clone())];
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(self.label),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module: self.module,
                entry_point: Some(self.vertex_entry),
                compilation_options: Default::default(),
                buffers: &buffers,
            },
            primitive: wgpu::PrimitiveState {
                front_face: self.front_face,
                cull_mode: Some(wgpu::Face::Back),
                ..Default::default()
            },
            depth_stencil: self.depth_attachment.then(|| wgpu::DepthStencilState {
                format: super::DEPTH_FORMAT,
                depth_write_enabled: Some(self.depth_write),
                depth_compare: Some(self.depth_compare),
                stencil: self.stencil.clone(),
                bias: self.depth_bias,
            }),
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: self.module,
                entry_point: Some(self.fragment_entry),
                compilation_options: Default::default(),
                targets: &targets,
            }),
            multiview_mask: None,
            cache: None,
        })
    }
}

/// A fragment stage's group of a uniform block (binding 0), a filterable 2D texture (1) and a
/// filtering sampler (2): the texture method's reflection target, the glossy polygon's chain.
pub(crate) fn uniform_texture_sampler_layout(
    device: &wgpu::Device,
    label: &str,
) -> wgpu::BindGroupLayout {
    let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty,
        count: None,
    };
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &[
            entry(0, UNIFORM_BLOCK),
            entry(
                1,
                wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
            ),
            entry(
                2,
                wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
            ),
        ],
    })
}

/// A group of [`uniform_texture_sampler_layout`]: `uniforms` whole, `view` and `sampler`.
pub(crate) fn uniform_texture_sampler_group(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    uniforms: &wgpu::Buffer,
    view: &wgpu::TextureView,
    sampler: &wgpu::Sampler,
) -> wgpu::BindGroup {
    group_in_binding_order(
        device,
        label,
        layout,
        [
            uniforms.as_entire_binding(),
            wgpu::BindingResource::TextureView(view),
            wgpu::BindingResource::Sampler(sampler),
        ],
    )
}

/// A group of a texture (binding 0) and its sampler (1), the video's layout: the video frame,
/// a chain level read by the next, the coarse estimate.
pub(crate) fn texture_sampler_group(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    view: &wgpu::TextureView,
    sampler: &wgpu::Sampler,
) -> wgpu::BindGroup {
    group_in_binding_order(
        device,
        label,
        layout,
        [
            wgpu::BindingResource::TextureView(view),
            wgpu::BindingResource::Sampler(sampler),
        ],
    )
}

/// A bind group of `resources` at bindings 0, 1, 2, … in the order given.
pub(crate) fn group_in_binding_order<'a>(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    resources: impl IntoIterator<Item = wgpu::BindingResource<'a>>,
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = (0..)
        .zip(resources)
        .map(|(binding, resource)| wgpu::BindGroupEntry { binding, resource })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &entries,
    })
}

/// A uniform block, bound whole: what every method's uniform binding is.
pub(crate) const UNIFORM_BLOCK: wgpu::BindingType = wgpu::BindingType::Buffer {
    ty: wgpu::BufferBindingType::Uniform,
    has_dynamic_offset: false,
    min_binding_size: None,
};

/// Blends `src * src.a + dst * (1 - src.a)` on colour.
pub(crate) const ALPHA_BLEND: wgpu::BlendState = wgpu::BlendState {
    color: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::SrcAlpha,
        dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
        operation: wgpu::BlendOperation::Add,
    },
    alpha: wgpu::BlendComponent::REPLACE,
};

/// The same stencil test on both faces, all bits: `compare` against the reference, then
/// `pass_op` where the fragment passes both tests (the stencil kept where it fails either).
pub(crate) fn stencil_test(
    compare: wgpu::CompareFunction,
    pass_op: wgpu::StencilOperation,
) -> wgpu::StencilState {
    let face = wgpu::StencilFaceState {
        compare,
        fail_op: wgpu::StencilOperation::Keep,
        depth_fail_op: wgpu::StencilOperation::Keep,
        pass_op,
    };
    wgpu::StencilState {
        front: face,
        back: face,
        read_mask: 0xff,
        write_mask: 0xff,
    }
}

/// A uniform buffer the size of `T`, written by `queue.write_buffer` each frame it changes.
pub(crate) fn uniform_buffer<T: bytemuck::Pod>(device: &wgpu::Device, label: &str) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: std::mem::size_of::<T>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}
