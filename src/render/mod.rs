//! The renderer: one long-lived object holding the device's pipelines and the scene's
//! buffers, drawing one frame of the chosen method into whatever texture view the caller
//! gives it (a browser canvas, an offscreen test image, a benchmark loop: one code path).
//!
//! Bind groups: group 0 is the view (the real one, or the mirrored one for the stencil
//! method's second pass); group 1 is the current video frame.

mod geometric;
mod none;
mod pipeline;
mod readback;
mod scene_draw;
mod stencil;
mod timing;
mod video;

use std::borrow::Cow;

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};

use crate::geometry::Rect3;
use crate::scene::{Scene, SceneError};
use crate::Method;

pub use readback::{read_buffer, read_texture_rgba};
pub use timing::PassTimestamps;
pub use video::{VideoError, VideoTexture, VIDEO_FORMAT};

use geometric::{CornerSolver, TextureMapping};
use scene_draw::{SceneBuffers, SceneDraw, ScenePipelines};

/// The depth-stencil format every method draws with; the stencil method uses its stencil.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24PlusStencil8;

/// Linear values: an sRGB target encodes them like any colour drawn.
const CLEAR_COLOR: wgpu::Color = wgpu::Color {
    r: crate::scene::BACKGROUND.x as f64,
    g: crate::scene::BACKGROUND.y as f64,
    b: crate::scene::BACKGROUND.z as f64,
    a: 1.0,
};

/// A single-sample 2D texture to draw into (a target, a depth buffer) of `size` pixels.
pub fn create_target(
    device: &wgpu::Device,
    label: &str,
    size: (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: size.0,
            height: size.1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | usage,
        view_formats: &[],
    })
}

/// Why the renderer refused something.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The scene description was refused.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The target format has no sRGB view, so colours would come out wrong.
    #[error("the target format {0:?} is not an sRGB format")]
    NotSrgb(wgpu::TextureFormat),
    /// A readback's buffer could not be mapped.
    #[error("reading the image back failed: {0}")]
    Readback(String),
}

/// Mirrors `View` in `shaders/common.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct ViewUniforms {
    clip_from_world: [[f32; 4]; 4],
    eye: [f32; 4],
    light: [f32; 4],
    floor_plane: [f32; 4],
    floor_color: [f32; 4],
}

impl ViewUniforms {
    fn new(scene: &Scene, floor: &Rect3, clip_from_world: Mat4) -> Self {
        let light = scene.light.direction.normalize_or(glam::Vec3::Y);
        Self {
            clip_from_world: clip_from_world.to_cols_array_2d(),
            eye: scene.camera.eye.extend(1.0).to_array(),
            light: light.extend(scene.light.ambient).to_array(),
            floor_plane: floor.plane().to_vec4().to_array(),
            floor_color: scene
                .floor
                .color
                .extend(scene.floor.reflectivity)
                .to_array(),
        }
    }
}

/// What one method needs each frame, computed on the CPU before the pass.
pub(crate) struct FrameInputs<'a> {
    pub scene: &'a Scene,
    pub floor: &'a Rect3,
}

/// One reflection method: its pipelines, built once, and the order in which it draws the
/// scene. Adding a method is one file implementing this and one entry in [`Method::ALL`].
pub(crate) trait ReflectionMethod {
    /// Per-frame CPU work and uploads, before the pass is recorded.
    fn prepare(&mut self, _queue: &wgpu::Queue, _frame: &FrameInputs) {}

    /// Records the whole scene, reflection included, into the pass.
    fn draw(&self, pass: &mut wgpu::RenderPass<'_>, scene: &SceneDraw<'_>);
}

/// The one list of method implementations.
fn build_method(
    method: Method,
    device: &wgpu::Device,
    pipelines: &ScenePipelines,
    target_format: wgpu::TextureFormat,
) -> Box<dyn ReflectionMethod> {
    match method {
        Method::None => Box::new(none::NoReflection),
        Method::Stencil => Box::new(stencil::StencilReflection::new(
            device,
            pipelines,
            target_format,
        )),
        Method::Geometric => Box::new(geometric::GeometricReflection::new(
            device,
            pipelines,
            target_format,
            CornerSolver::ClosedForm,
            TextureMapping::Projective,
        )),
        Method::GeometricAffine => Box::new(geometric::GeometricReflection::new(
            device,
            pipelines,
            target_format,
            CornerSolver::ClosedForm,
            TextureMapping::Affine,
        )),
        Method::GeometricPaper => Box::new(geometric::GeometricReflection::new(
            device,
            pipelines,
            target_format,
            CornerSolver::PrintedEquations,
            TextureMapping::Projective,
        )),
    }
}

/// The point drawn as (0, 0, 0) on the GPU: the floor's centre, rounded to even coordinates
/// so that the floor's tiles (whose parity follows the position) stay where they are. Zero for
/// a scene near the origin, where nothing changes.
fn render_origin(scene: &Scene) -> Vec3 {
    (scene.floor.point / 2.0).round() * 2.0
}

/// The camera, the screen and the floor (what the uniforms and the methods read) relative to
/// `origin`; borrowed as they are when it is zero (the usual case: no copy per frame).
fn relative_frame<'a>(scene: &'a Scene, floor: &Rect3, origin: Vec3) -> (Cow<'a, Scene>, Rect3) {
    if origin == Vec3::ZERO {
        return (Cow::Borrowed(scene), *floor);
    }
    let mut scene = scene.clone();
    scene.camera.eye -= origin;
    scene.camera.look_at -= origin;
    scene.screen.corners = scene.screen.corners.map(|c| c - origin);
    scene.floor.point -= origin;
    let floor = scene
        .floor_rect()
        .expect("the floor's normal and size are unchanged");
    (Cow::Owned(scene), floor)
}

struct DepthTarget {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    size: (u32, u32),
}

/// On WebGPU a dropped texture keeps its memory until JavaScript collects the object: a
/// storm of resizes would hold hundreds of megabytes. Destroying it frees it at once (after
/// the work already submitted).
impl Drop for DepthTarget {
    fn drop(&mut self) {
        self.texture.destroy();
    }
}

/// Draws the scene with the chosen method. Pipelines for every method are built at creation,
/// so switching methods costs nothing.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    scene: Scene,
    floor: Rect3,
    /// The point that is (0, 0, 0) on the GPU: see [`render_origin`].
    origin: Vec3,
    vertex_count: usize,
    pipelines: ScenePipelines,
    buffers: SceneBuffers,
    real_view: ViewBinding,
    mirrored_view: ViewBinding,
    video: VideoTexture,
    methods: Vec<Box<dyn ReflectionMethod>>,
    method: Method,
    depth: Option<DepthTarget>,
}

/// A uniform buffer for one view and its bind group.
struct ViewBinding {
    buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

impl ViewBinding {
    fn new(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, label: &str) -> Self {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: std::mem::size_of::<ViewUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: buffer.as_entire_binding(),
            }],
        });
        Self { buffer, bind_group }
    }
}

impl Renderer {
    /// Builds every method's pipelines for targets of `target_format` (an sRGB format, so the
    /// video's sRGB values reach the screen unchanged) and uploads `scene`.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target_format: wgpu::TextureFormat,
        scene: Scene,
    ) -> Result<Self, RenderError> {
        if !target_format.is_srgb() {
            return Err(RenderError::NotSrgb(target_format));
        }
        scene.validate()?;
        let floor = scene.floor_rect()?;
        let video = VideoTexture::new(device, queue);
        let pipelines = ScenePipelines::new(device, target_format, video.bind_group_layout());
        let origin = render_origin(&scene);
        let meshes = scene.meshes().relative_to(origin);
        let buffers = SceneBuffers::new(device, &meshes);
        let methods = Method::ALL
            .iter()
            .map(|&method| build_method(method, device, &pipelines, target_format))
            .collect();
        Ok(Self {
            real_view: ViewBinding::new(device, pipelines.view_layout(), "view: real"),
            mirrored_view: ViewBinding::new(device, pipelines.view_layout(), "view: mirrored"),
            device: device.clone(),
            queue: queue.clone(),
            vertex_count: meshes.vertex_count(),
            scene,
            floor,
            origin,
            pipelines,
            buffers,
            video,
            methods,
            method: Method::Geometric,
            depth: None,
        })
    }

    pub fn method(&self) -> Method {
        self.method
    }

    /// Takes effect on the next frame; nothing is rebuilt.
    pub fn set_method(&mut self, method: Method) {
        self.method = method;
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Replaces the scene; on error the previous scene stays. The meshes are rebuilt only when
    /// the geometry changed: a dragged reflectivity slider at a million vertices would
    /// otherwise rebuild them every frame.
    pub fn set_scene(&mut self, scene: Scene) -> Result<(), RenderError> {
        scene.validate()?;
        let floor = scene.floor_rect()?;
        if !scene.has_meshes_of(&self.scene) {
            self.origin = render_origin(&scene);
            let meshes = scene.meshes().relative_to(self.origin);
            self.buffers = SceneBuffers::new(&self.device, &meshes);
            self.vertex_count = meshes.vertex_count();
        }
        self.floor = floor;
        self.scene = scene;
        Ok(())
    }

    /// Moves the camera; on error the previous camera stays.
    pub fn set_camera(&mut self, camera: crate::geometry::Camera) -> Result<(), RenderError> {
        let mut scene = self.scene.clone();
        scene.camera = camera;
        scene.validate()?;
        self.scene.camera = camera;
        Ok(())
    }

    /// The vertices of the scene's meshes, drawn once per view.
    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }

    pub fn video(&self) -> &VideoTexture {
        &self.video
    }

    pub fn video_mut(&mut self) -> &mut VideoTexture {
        &mut self.video
    }

    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    fn depth_view(&mut self, size: (u32, u32)) -> &wgpu::TextureView {
        if self.depth.as_ref().is_none_or(|d| d.size != size) {
            let texture = create_target(
                &self.device,
                "depth-stencil",
                size,
                DEPTH_FORMAT,
                wgpu::TextureUsages::empty(),
            );
            self.depth = Some(DepthTarget {
                view: texture.create_view(&wgpu::TextureViewDescriptor::default()),
                texture,
                size,
            });
        }
        &self.depth.as_ref().expect("just made").view
    }

    /// Draws one frame of the current method into `target`, of `size` pixels, and submits it.
    pub fn render(&mut self, target: &wgpu::TextureView, size: (u32, u32)) {
        self.render_timed(target, size, None);
    }

    /// [`Renderer::render`], writing GPU timestamps at the start and end of the frame's one
    /// pass (benchmarks; needs `Features::TIMESTAMP_QUERY`).
    pub fn render_timed(
        &mut self,
        target: &wgpu::TextureView,
        size: (u32, u32),
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let size = (size.0.max(1), size.1.max(1));
        let aspect = size.0 as f32 / size.1 as f32;
        // Everything the GPU sees is relative to the render origin, like the meshes.
        let (scene, floor) = relative_frame(&self.scene, &self.floor, self.origin);
        let clip_from_world = scene.camera.clip_from_world(aspect);
        let mirror_from_world = floor.plane().mirror_from_world();
        let real = ViewUniforms::new(&scene, &floor, clip_from_world);
        let mirrored = ViewUniforms::new(&scene, &floor, clip_from_world * mirror_from_world);
        self.queue
            .write_buffer(&self.real_view.buffer, 0, bytemuck::bytes_of(&real));
        self.queue
            .write_buffer(&self.mirrored_view.buffer, 0, bytemuck::bytes_of(&mirrored));
        let frame = FrameInputs {
            scene: &scene,
            floor: &floor,
        };
        let method = &mut self.methods[self.method.index()];
        method.prepare(&self.queue, &frame);

        let depth = self.depth_view(size).clone();
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some(self.method.name()),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(CLEAR_COLOR),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(0),
                        store: wgpu::StoreOp::Discard,
                    }),
                }),
                timestamp_writes,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(1, self.video.bind_group(), &[]);
            let scene = SceneDraw {
                pipelines: &self.pipelines,
                buffers: &self.buffers,
                real_view: &self.real_view.bind_group,
                mirrored_view: &self.mirrored_view.bind_group,
            };
            pass.set_bind_group(0, scene.real_view, &[]);
            self.methods[self.method.index()].draw(&mut pass, &scene);
        }
        self.queue.submit([encoder.finish()]);
    }
}
