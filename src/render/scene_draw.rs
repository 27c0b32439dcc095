//! What every method shares: the scene's pipelines (solids, screen, floor), its GPU buffers,
//! and the draws a method composes in its own order.

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use super::pipeline::{PipelineSpec, UNIFORM_BLOCK};
use crate::scene::{MeshVertex, SceneMeshes};

/// A screen vertex: position and texture coordinate.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct ScreenVertex {
    position: [f32; 3],
    uv: [f32; 2],
}

pub(crate) const SOLID_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: std::mem::size_of::<MeshVertex>() as u64,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3, 3 => Float32x2, 4 => Uint32],
};

pub(crate) const SCREEN_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: std::mem::size_of::<ScreenVertex>() as u64,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x2],
};

/// A mirror's vertex: where it is, and what `vs_mirror_surface` reads to draw it as another
/// mirror's reflection shows it (the views hold one mirror's normal and colour, not every one's).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
struct MirrorVertex {
    position: [f32; 3],
    normal: [f32; 3],
    color: [f32; 3],
}

/// A mirror's positions alone: the floor's stages take its normal and colour from the view.
pub(crate) const FLOOR_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: std::mem::size_of::<MirrorVertex>() as u64,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &wgpu::vertex_attr_array![0 => Float32x3],
};

/// A mirror's vertices whole: `vs_mirror_surface`'s.
pub(crate) const MIRROR_SURFACE_LAYOUT: wgpu::VertexBufferLayout<'static> =
    wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<MirrorVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3],
    };

/// The scene shader module, the shared pipeline layout, and the pipelines that draw the scene
/// as it is.
pub(crate) struct ScenePipelines {
    /// `shaders/scene.wgsl`: a method that draws the scene's parts with a state of its own
    /// builds its pipelines from this module instead of compiling it again.
    module: wgpu::ShaderModule,
    view_layout: wgpu::BindGroupLayout,
    video_layout: wgpu::BindGroupLayout,
    layout: wgpu::PipelineLayout,
    solid: wgpu::RenderPipeline,
    screen: wgpu::RenderPipeline,
    floor: wgpu::RenderPipeline,
}

impl ScenePipelines {
    pub fn new(
        device: &wgpu::Device,
        target_format: wgpu::TextureFormat,
        video_layout: &wgpu::BindGroupLayout,
    ) -> Self {
        let view_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("view"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: UNIFORM_BLOCK,
                count: None,
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&view_layout), Some(video_layout)],
            immediate_size: 0,
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::SCENE.into()),
        });
        let build = |spec: PipelineSpec| spec.build(device, &layout, target_format);
        let solid = build(PipelineSpec::opaque(
            "solids",
            &module,
            "vs_solid",
            "fs_solid",
            SOLID_LAYOUT,
        ));
        let screen = build(PipelineSpec::opaque(
            "screen",
            &module,
            "vs_screen",
            "fs_screen",
            SCREEN_LAYOUT,
        ));
        let floor = build(PipelineSpec::opaque(
            "floor",
            &module,
            "vs_floor",
            "fs_floor",
            FLOOR_LAYOUT,
        ));
        Self {
            module,
            view_layout,
            video_layout: video_layout.clone(),
            layout,
            solid,
            screen,
            floor,
        }
    }

    pub fn module(&self) -> &wgpu::ShaderModule {
        &self.module
    }

    pub fn view_layout(&self) -> &wgpu::BindGroupLayout {
        &self.view_layout
    }

    pub fn layout(&self) -> &wgpu::PipelineLayout {
        &self.layout
    }

    /// The shared layout with a method's own bind groups, 2 onwards (for a stage that reads
    /// more than the view and the video).
    pub fn layout_with(
        &self,
        device: &wgpu::Device,
        label: &str,
        own_groups: &[&wgpu::BindGroupLayout],
    ) -> wgpu::PipelineLayout {
        let groups: Vec<Option<&wgpu::BindGroupLayout>> = [&self.view_layout, &self.video_layout]
            .into_iter()
            .chain(own_groups.iter().copied())
            .map(Some)
            .collect();
        device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: &groups,
            immediate_size: 0,
        })
    }
}

/// The scene's vertex and index buffers.
pub(crate) struct SceneBuffers {
    solid_vertices: wgpu::Buffer,
    solid_indices: wgpu::Buffer,
    /// Every screen's two triangles.
    screens: wgpu::Buffer,
    screen_vertex_count: u32,
    /// Every mirror's two triangles, the floor's first; their colours written each frame
    /// they change ([`SceneBuffers::write_mirror_colours`]).
    mirrors: wgpu::Buffer,
    mirror_vertices: Vec<MirrorVertex>,
}

/// Two triangles over four corners in order, counter-clockwise seen from the front: the
/// floor's corners run counter-clockwise seen from above.
const QUAD: [usize; 6] = [0, 1, 2, 0, 2, 3];
/// The screen's corners run top-left, top-right, bottom-right, bottom-left: clockwise seen
/// from the front, so its triangles take them the other way round.
const SCREEN_QUAD: [usize; 6] = [0, 3, 2, 0, 2, 1];

impl SceneBuffers {
    pub fn new(device: &wgpu::Device, meshes: &SceneMeshes) -> Self {
        let buffer = |label: &str, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let uvs = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let screens: Vec<ScreenVertex> = meshes
            .screens
            .iter()
            .flat_map(|corners| {
                SCREEN_QUAD.map(|i| ScreenVertex {
                    position: corners[i].to_array(),
                    uv: uvs[i],
                })
            })
            .collect();
        let mirror_vertices: Vec<MirrorVertex> = meshes
            .mirrors
            .iter()
            .zip(&meshes.mirror_normals)
            .flat_map(|(corners, normal)| {
                let normal = normal.to_array();
                QUAD.map(|i| MirrorVertex {
                    position: corners[i].to_array(),
                    normal,
                    color: [0.0; 3],
                })
            })
            .collect();
        Self {
            solid_vertices: buffer(
                "solids: vertices",
                bytemuck::cast_slice(&meshes.solids.vertices),
                wgpu::BufferUsages::VERTEX,
            ),
            solid_indices: buffer(
                "solids: indices",
                bytemuck::cast_slice(&meshes.solids.indices),
                wgpu::BufferUsages::INDEX,
            ),
            screen_vertex_count: screens.len() as u32,
            screens: buffer(
                "screens",
                bytemuck::cast_slice(&screens),
                wgpu::BufferUsages::VERTEX,
            ),
            mirrors: buffer(
                "mirrors",
                bytemuck::cast_slice(&mirror_vertices),
                wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            ),
            mirror_vertices,
        }
    }

    /// Each mirror's colour (`colours` in [`crate::Scene::mirrors`]' order), uploaded when
    /// one changed: a colour slider does not rebuild the meshes.
    pub fn write_mirror_colours(&mut self, queue: &wgpu::Queue, colours: &[glam::Vec3]) {
        let mut changed = false;
        for (quad, colour) in self.mirror_vertices.chunks_mut(QUAD.len()).zip(colours) {
            for vertex in quad {
                changed |= vertex.color != colour.to_array();
                vertex.color = colour.to_array();
            }
        }
        if changed {
            queue.write_buffer(
                &self.mirrors,
                0,
                bytemuck::cast_slice(&self.mirror_vertices),
            );
        }
    }

    /// Some of the solids: each range is an object's triangles ([`crate::scene::SceneObject`]).
    pub fn draw_solid_objects(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        objects: impl IntoIterator<Item = std::ops::Range<u32>>,
    ) {
        pass.set_vertex_buffer(0, self.solid_vertices.slice(..));
        pass.set_index_buffer(self.solid_indices.slice(..), wgpu::IndexFormat::Uint32);
        for indices in objects {
            pass.draw_indexed(indices, 0, 0..1);
        }
    }

    pub fn draw_screens(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_vertex_buffer(0, self.screens.slice(..));
        pass.draw(0..self.screen_vertex_count, 0..1);
    }

    /// The floor: [`SceneBuffers::draw_mirror`] 0.
    pub fn draw_floor(&self, pass: &mut wgpu::RenderPass<'_>) {
        self.draw_mirror(pass, 0);
    }

    /// The `index`th mirror of [`crate::Scene::mirrors`], for a pipeline of [`FLOOR_LAYOUT`]
    /// or [`MIRROR_SURFACE_LAYOUT`].
    pub fn draw_mirror(&self, pass: &mut wgpu::RenderPass<'_>, index: usize) {
        let first = (index * QUAD.len()) as u32;
        pass.set_vertex_buffer(0, self.mirrors.slice(..));
        pass.draw(first..first + QUAD.len() as u32, 0..1);
    }
}

/// What a method draws with: the shared pipelines and buffers, and the views.
pub(crate) struct SceneDraw<'a> {
    pub pipelines: &'a ScenePipelines,
    pub buffers: &'a SceneBuffers,
    /// The solids one by one, relative to the render origin like the buffers.
    pub objects: &'a [crate::scene::SceneObject],
    /// Whether objects outside a view are skipped (for a method that culls for a view of its
    /// own).
    pub culling: bool,
    /// The index ranges of the solids the real view may see (culled per object on the CPU;
    /// everything when culling is off; each mirror's mirrored view has its own, in `mirrors`).
    pub real_solids: &'a [std::ops::Range<u32>],
    pub real_view: &'a wgpu::BindGroup,
    /// Every mirror's views and mirrored solids, in [`crate::Scene::mirrors`]' order:
    /// `real_view` is the first's (the floor's).
    pub mirrors: &'a [super::MirrorViews],
    /// The mirrors whose front the eye may see this frame, nearest first.
    pub visible_mirrors: &'a [usize],
}

impl SceneDraw<'_> {
    /// The solids and the video screens as they are, seen through the real view.
    pub fn draw_objects(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(&self.pipelines.solid);
        self.draw_solids(pass);
        pass.set_pipeline(&self.pipelines.screen);
        self.buffers.draw_screens(pass);
    }

    /// The solids the real view may see, with the pipeline set.
    pub fn draw_solids(&self, pass: &mut wgpu::RenderPass<'_>) {
        self.buffers
            .draw_solid_objects(pass, self.real_solids.iter().cloned());
    }

    /// Every mirror but `reflecting`, by `pipeline` (one of [`MIRROR_SURFACE_LAYOUT`]): the
    /// other mirrors as a mirrored pass sees them, their own surfaces (one bounce). Nothing,
    /// the pipeline not even set, in a scene of one mirror.
    pub fn draw_other_mirrors(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        pipeline: &wgpu::RenderPipeline,
        reflecting: usize,
    ) {
        if self.mirrors.len() < 2 {
            return;
        }
        pass.set_pipeline(pipeline);
        for other in (0..self.mirrors.len()).filter(|&other| other != reflecting) {
            self.buffers.draw_mirror(pass, other);
        }
    }

    /// Every mirror without any reflection, each with its own view (its colour); the real
    /// view bound again after.
    pub fn draw_floor_opaque(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(&self.pipelines.floor);
        for (index, views) in self.mirrors.iter().enumerate() {
            pass.set_bind_group(0, &views.real.bind_group, &[]);
            self.buffers.draw_mirror(pass, index);
        }
        pass.set_bind_group(0, self.real_view, &[]);
    }
}
