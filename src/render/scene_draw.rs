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

pub(crate) const FLOOR_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: std::mem::size_of::<[f32; 3]>() as u64,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &wgpu::vertex_attr_array![0 => Float32x3],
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
    floor: wgpu::Buffer,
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
        let floor = QUAD.map(|i| meshes.floor[i].to_array());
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
            floor: buffer(
                "floor",
                bytemuck::cast_slice(&floor),
                wgpu::BufferUsages::VERTEX,
            ),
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

    pub fn draw_floor(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_vertex_buffer(0, self.floor.slice(..));
        pass.draw(0..QUAD.len() as u32, 0..1);
    }
}

/// What a method draws with: the shared pipelines and buffers, and the two views.
pub(crate) struct SceneDraw<'a> {
    pub pipelines: &'a ScenePipelines,
    pub buffers: &'a SceneBuffers,
    /// The solids one by one, relative to the render origin like the buffers.
    pub objects: &'a [crate::scene::SceneObject],
    /// Whether objects outside a view are skipped (for a method that culls for a view of its
    /// own).
    pub culling: bool,
    /// The index ranges of the solids the real view may see, and the mirrored view (culled
    /// per object on the CPU; everything when culling is off).
    pub real_solids: &'a [std::ops::Range<u32>],
    pub mirrored_solids: &'a [std::ops::Range<u32>],
    pub real_view: &'a wgpu::BindGroup,
    pub mirrored_view: &'a wgpu::BindGroup,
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

    /// The solids the mirrored view may see, with the pipeline set.
    pub fn draw_solids_mirrored(&self, pass: &mut wgpu::RenderPass<'_>) {
        self.buffers
            .draw_solid_objects(pass, self.mirrored_solids.iter().cloned());
    }

    /// The floor without any reflection.
    pub fn draw_floor_opaque(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(&self.pipelines.floor);
        self.buffers.draw_floor(pass);
    }
}
