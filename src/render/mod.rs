//! The renderer: one long-lived object holding the device's pipelines and the scene's
//! buffers, drawing one frame of the chosen method into whatever texture view the caller
//! gives it (a browser canvas, an offscreen test image, a benchmark loop: one code path).
//!
//! Each method ([`ReflectionMethod`], listed in [`registry`]) encodes its whole frame: as many
//! passes as it needs, into targets of its own if it wants, told when the drawing size
//! changes. Bind groups: group 0 is the view (the real one, or the mirrored one for the
//! stencil method's second pass); group 1 is the current video frame.

mod coarse;
mod floor_mapped;
mod geometric;
mod glossy;
mod kawase;
mod method_spec;
mod mip_chain;
mod none;
mod occluders;
mod pipeline;
mod platform;
mod readback;
pub mod registry;
mod scene_draw;
mod stencil;
mod texture;
mod timing;
mod video;

use std::borrow::Cow;

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};

use crate::geometry::{Frustum, Rect3};
use crate::scene::{Scene, SceneError};
use crate::Method;

pub use glossy::{GlossyEstimate, UnknownGlossyEstimate};
pub use platform::Platform;
pub use readback::{read_buffer, read_texture_rgba};
pub use timing::PassTimestamps;
pub use video::{VideoError, VideoTexture, VIDEO_FORMAT};

use method_spec::MethodBuild;
use pipeline::uniform_buffer;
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
    /// The first screen's plane: what the glossy polygon (one screen) reads. The occluders'
    /// planes, one per screen, are their own uniforms.
    screen_plane: [f32; 4],
}

impl ViewUniforms {
    /// The view of the scene's floor.
    pub(crate) fn new(scene: &Scene, floor: &Rect3, clip_from_world: Mat4) -> Self {
        Self::of_mirror(scene, &scene.floor, floor, clip_from_world)
    }

    /// The view with `mirror` (of rectangle `rect`) as the one its floor uniforms hold.
    pub(crate) fn of_mirror(
        scene: &Scene,
        mirror: &crate::scene::Floor,
        rect: &Rect3,
        clip_from_world: Mat4,
    ) -> Self {
        let light = scene.light.direction.normalize_or(glam::Vec3::Y);
        Self {
            clip_from_world: clip_from_world.to_cols_array_2d(),
            eye: scene.camera.eye.extend(1.0).to_array(),
            light: light.extend(scene.light.ambient).to_array(),
            floor_plane: rect.plane().to_vec4().to_array(),
            floor_color: mirror.color.extend(mirror.reflectivity).to_array(),
            screen_plane: screen_plane(&scene.screen.corners).to_array(),
        }
    }
}

/// (n, -n.C) of the screen's plane, n its front's normal (unit, or zero for a screen of no
/// area, which the scene's validation refuses).
pub(crate) fn screen_plane(corners: &[Vec3; 4]) -> glam::Vec4 {
    let [top_left, top_right, _, bottom_left] = *corners;
    let normal = (bottom_left - top_left)
        .cross(top_right - top_left)
        .normalize_or_zero();
    normal.extend(-normal.dot(top_left))
}

/// Everything a method may use to encode one frame. The scene and the floor are relative to
/// the render origin, like everything the GPU sees.
pub(crate) struct Frame<'a> {
    pub device: &'a wgpu::Device,
    pub queue: &'a wgpu::Queue,
    /// The picture goes here, `size` pixels, by the end of the method's last pass.
    pub target: &'a wgpu::TextureView,
    pub size: (u32, u32),
    /// The shared depth-stencil target of `size`, in [`DEPTH_FORMAT`].
    pub depth_stencil: &'a wgpu::TextureView,
    pub scene: &'a Scene,
    pub floor: &'a Rect3,
    /// The scene's pipelines, buffers and view bind groups.
    pub draw: SceneDraw<'a>,
    pub video: &'a VideoTexture,
    /// Whether a rough floor's wide blur is read from the coarse estimate
    /// ([`coarse`]) instead of computed at every pixel.
    pub coarse_glossy: bool,
    /// See [`Renderer::set_glossy_estimate`].
    pub glossy_estimate: GlossyEstimate,
}

/// What a pass does with the stencil of its depth-stencil target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StencilUse {
    /// Nothing masks in the pass: the stencil is left as it is, read-only.
    Untouched,
    /// Cleared to 0 and thrown away after the pass.
    Scratch,
}

/// A pass into `colour` and `depth`, both cleared (colour to the background, depth to the
/// far plane), depth not kept; the stencil as `stencil` says.
pub(crate) fn begin_cleared_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    colour: &wgpu::TextureView,
    depth: &wgpu::TextureView,
    stencil: StencilUse,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[colour_attachment(colour, wgpu::LoadOp::Clear(CLEAR_COLOR))],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: depth,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: wgpu::StoreOp::Discard,
            }),
            stencil_ops: (stencil == StencilUse::Scratch).then_some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(0),
                store: wgpu::StoreOp::Discard,
            }),
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// A pass into `colour` alone, no depth: the passes that make a texture for the frame's main
/// pass to read (a chain's levels, a blur's, a coarse estimate).
pub(crate) fn begin_colour_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    colour: &wgpu::TextureView,
    load: wgpu::LoadOp<wgpu::Color>,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[colour_attachment(colour, load)],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// `view` as a pass's colour target, loaded as `load` says and kept.
fn colour_attachment(
    view: &wgpu::TextureView,
    load: wgpu::LoadOp<wgpu::Color>,
) -> Option<wgpu::RenderPassColorAttachment<'_>> {
    Some(wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load,
            store: wgpu::StoreOp::Store,
        },
    })
}

impl<'a> Frame<'a> {
    /// The pass most methods draw in: `target` and the depth-stencil target cleared, the
    /// video and the real view bound.
    pub fn begin_main_pass<'e>(
        &self,
        encoder: &'e mut wgpu::CommandEncoder,
        label: &str,
    ) -> wgpu::RenderPass<'e> {
        let (target, depth) = (self.target, self.depth_stencil);
        let mut pass = begin_cleared_pass(encoder, label, target, depth, StencilUse::Scratch);
        pass.set_bind_group(1, self.video.bind_group(), &[]);
        pass.set_bind_group(0, self.draw.real_view, &[]);
        pass
    }
}

/// One reflection method. It is built once per renderer (see [`registry`]) and may own
/// pipelines, bind groups and targets of its own.
pub(crate) trait ReflectionMethod {
    /// The drawing size changed, or the method is about to draw its first frame at this size:
    /// the moment to (re)allocate targets of its own.
    fn resize(&mut self, _device: &wgpu::Device, _size: (u32, u32)) {}

    /// Another method is now drawn: the moment to free targets of its own. [`resize`] comes
    /// again before the method's next frame.
    ///
    /// [`resize`]: ReflectionMethod::resize
    fn release(&mut self) {}

    /// Encodes the whole frame, reflection included, into `encoder`: CPU work and uploads
    /// first, then as many passes as it needs, the last leaving the picture in
    /// `frame.target`.
    fn encode(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder);

    /// How many video frames it prefiltered for a rough floor (once per new frame drawn).
    fn prefilters(&self) -> u64 {
        0
    }
}

/// The point drawn as (0, 0, 0) on the GPU: the floor's centre, rounded to even coordinates
/// so that the floor's tiles (whose parity follows the position) stay where they are. Zero for
/// a scene near the origin, where nothing changes.
fn render_origin(scene: &Scene) -> Vec3 {
    (scene.floor.point / 2.0).round() * 2.0
}

/// The camera, the screens and the floor (what the uniforms and the methods read) relative to
/// `origin`; borrowed as they are when it is zero (the usual case: no copy per frame).
fn relative_frame<'a>(scene: &'a Scene, floor: &Rect3, origin: Vec3) -> (Cow<'a, Scene>, Rect3) {
    if origin == Vec3::ZERO {
        return (Cow::Borrowed(scene), *floor);
    }
    let mut scene = scene.clone();
    scene.camera.eye -= origin;
    scene.camera.look_at -= origin;
    scene.screen = scene.screen.translated(-origin);
    for screen in &mut scene.other_screens {
        *screen = screen.translated(-origin);
    }
    scene.floor.point -= origin;
    for mirror in &mut scene.other_mirrors {
        *mirror = mirror.translated(-origin);
    }
    let floor = scene
        .floor_rect()
        .expect("the floor's normal and size are unchanged");
    (Cow::Owned(scene), floor)
}

/// The index ranges of the `objects` that `frustum` may see (all when `culling` is off) into
/// `ranges`, neighbours merged into one draw.
pub(crate) fn cull(
    objects: &[crate::scene::SceneObject],
    culling: bool,
    frustum: &Frustum,
    ranges: &mut Vec<std::ops::Range<u32>>,
) {
    ranges.clear();
    for object in objects
        .iter()
        .filter(|o| !culling || frustum.may_hold(&o.bounds))
    {
        match ranges.last_mut() {
            Some(last) if last.end == object.indices.start => last.end = object.indices.end,
            _ => ranges.push(object.indices.clone()),
        }
    }
}

/// The mirrors of `rects` whose front the eye may see (it stands in front of the plane, and the
/// rectangle meets the view's frustum), nearest first ([`crate::geometry::front_to_back`]) into
/// `visible`: a mirror facing away or outside the view costs nothing.
fn visible_mirrors(rects: &[Rect3], eye: Vec3, frustum: &Frustum, visible: &mut Vec<usize>) {
    let (seen, corners): (Vec<usize>, Vec<[Vec3; 4]>) = rects
        .iter()
        .enumerate()
        .filter(|(_, rect)| rect.plane().signed_distance(eye) > 0.0)
        .map(|(i, rect)| (i, rect.corners()))
        .filter(|(_, corners)| {
            crate::geometry::Aabb::enclosing(*corners).is_some_and(|b| frustum.may_hold(&b))
        })
        .unzip();
    visible.clear();
    visible.extend(
        crate::geometry::front_to_back(eye, &corners)
            .into_iter()
            .map(|i| seen[i]),
    );
}

/// A method as the renderer holds it, with the drawing size it was last told of.
struct BuiltMethod {
    method: Box<dyn ReflectionMethod>,
    size: Option<(u32, u32)>,
}

/// A texture a renderer or a method owns, with its view and size.
pub(crate) struct OwnedTarget {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    size: (u32, u32),
}

impl OwnedTarget {
    /// See [`create_target`].
    pub fn new(
        device: &wgpu::Device,
        label: &str,
        size: (u32, u32),
        format: wgpu::TextureFormat,
        usage: wgpu::TextureUsages,
    ) -> Self {
        let texture = create_target(device, label, size, format, usage);
        Self {
            view: texture.create_view(&wgpu::TextureViewDescriptor::default()),
            texture,
            size,
        }
    }

    pub fn view(&self) -> &wgpu::TextureView {
        &self.view
    }

    pub fn size(&self) -> (u32, u32) {
        self.size
    }
}

/// On WebGPU a dropped texture keeps its memory until JavaScript collects the object: a
/// storm of resizes would hold hundreds of megabytes. Destroying it frees it at once (after
/// the work already submitted).
impl Drop for OwnedTarget {
    fn drop(&mut self) {
        self.texture.destroy();
    }
}

/// Draws the scene with the chosen method. A method is built (its pipelines and buffers) by its
/// first frame, so that start-up pays for the method shown only; a caller that wants switching
/// to cost nothing builds the others between frames ([`Renderer::build_next_method`]).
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
    /// The solids one by one, relative to `origin`.
    objects: Vec<crate::scene::SceneObject>,
    /// Whether objects outside a view's frustum are skipped (on unless a test turns it off).
    culling: bool,
    /// See [`Renderer::set_coarse_glossy`].
    coarse_glossy: bool,
    /// See [`Renderer::set_glossy_estimate`].
    glossy_estimate: GlossyEstimate,
    /// This frame's solids (index ranges) for the real view.
    real_solids: Vec<std::ops::Range<u32>>,
    /// Per mirror, in [`Scene::mirrors`]' order (the floor first): its views and what its
    /// mirrored view may see. Grown to the scene's mirrors, never shrunk.
    mirror_views: Vec<MirrorViews>,
    /// This frame's mirrors that the eye may see the front of, nearest first.
    visible_mirrors: Vec<usize>,
    video: VideoTexture,
    target_format: wgpu::TextureFormat,
    /// The texture method's pipelines, built by its first size and shared by the others.
    texture_pipelines: std::cell::OnceCell<texture::TexturePipelines>,
    /// One per entry of the registry, in its order; `None` until built (see
    /// [`Renderer::build_method`]).
    methods: Vec<Option<BuiltMethod>>,
    method: Method,
    depth: Option<OwnedTarget>,
}

/// One mirror's two views: the real one (its floor uniforms this mirror's) and the mirrored
/// one, with the solids the mirrored view may see this frame.
pub(crate) struct MirrorViews {
    pub real: ViewBinding,
    pub mirrored: ViewBinding,
    pub mirrored_solids: Vec<std::ops::Range<u32>>,
    /// Its rectangle this frame, relative to the render origin.
    pub rect: Rect3,
}

impl MirrorViews {
    fn new(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, index: usize) -> Self {
        Self {
            real: ViewBinding::new(device, layout, &format!("view: real, mirror {index}")),
            mirrored: ViewBinding::new(device, layout, &format!("view: mirrored, mirror {index}")),
            mirrored_solids: Vec::new(),
            rect: Rect3::new(Vec3::ZERO, Vec3::Y, glam::Vec2::ONE).expect("a unit square"),
        }
    }
}

/// A uniform buffer for one view and its bind group.
pub(crate) struct ViewBinding {
    buffer: wgpu::Buffer,
    pub bind_group: wgpu::BindGroup,
}

impl ViewBinding {
    pub(crate) fn new(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, label: &str) -> Self {
        let buffer = uniform_buffer::<ViewUniforms>(device, label);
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

    pub(crate) fn write(&self, queue: &wgpu::Queue, uniforms: &ViewUniforms) {
        queue.write_buffer(&self.buffer, 0, bytemuck::bytes_of(uniforms));
    }
}

impl Renderer {
    /// Prepares to draw into targets of `target_format` (an sRGB format, so the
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
        let mut video = VideoTexture::new(device, queue);
        if scene.imported.is_some() {
            video.set_base_colours(device, queue, &scene.base_colour_layers());
        }
        let pipelines = ScenePipelines::new(device, target_format, video.bind_group_layout());
        let origin = render_origin(&scene);
        let meshes = scene.meshes().relative_to(origin);
        let buffers = SceneBuffers::new(device, &meshes);
        Ok(Self {
            mirror_views: vec![MirrorViews::new(device, pipelines.view_layout(), 0)],
            visible_mirrors: Vec::new(),
            device: device.clone(),
            queue: queue.clone(),
            vertex_count: meshes.vertex_count(),
            objects: meshes.objects,
            culling: true,
            coarse_glossy: true,
            glossy_estimate: GlossyEstimate::default(),
            real_solids: Vec::new(),
            scene,
            floor,
            origin,
            pipelines,
            buffers,
            video,
            target_format,
            texture_pipelines: std::cell::OnceCell::new(),
            methods: registry::METHODS.iter().map(|_| None).collect(),
            method: Method::GEOMETRIC,
            depth: None,
        })
    }

    pub fn method(&self) -> Method {
        self.method
    }

    /// Takes effect on the next frame; nothing is rebuilt. The method left frees what targets
    /// it holds, so that only the method drawn holds memory for them.
    pub fn set_method(&mut self, method: Method) {
        if method != self.method {
            if let Some(left) = &mut self.methods[self.method.index()] {
                left.method.release();
                left.size = None;
            }
        }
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
            self.objects = meshes.objects;
            self.video
                .set_base_colours(&self.device, &self.queue, &scene.base_colour_layers());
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

    /// Turns per-object frustum culling off or on (on by default): the pictures are the same
    /// either way, which the tests check.
    pub fn set_culling(&mut self, culling: bool) {
        self.culling = culling;
    }

    /// Turns the coarse estimate of a rough floor's reflection off or on (on by default; see
    /// `coarse.rs`): off, every pixel of the reflection computes its own, at several times the
    /// cost. The pictures differ by little, which `tests/glossy.rs` bounds, and the benchmark
    /// times both.
    pub fn set_coarse_glossy(&mut self, coarse: bool) {
        self.coarse_glossy = coarse;
    }

    /// How `geometric` estimates a rough floor: the screen as an LTC area light (the default)
    /// or the lobe sampled (the reference). The other methods are not affected.
    pub fn set_glossy_estimate(&mut self, estimate: GlossyEstimate) {
        self.glossy_estimate = estimate;
    }

    /// See [`Renderer::set_glossy_estimate`].
    pub fn glossy_estimate(&self) -> GlossyEstimate {
        self.glossy_estimate
    }

    /// The objects (walls, benches, pillars) the last frame drew in the real view and in the
    /// floor's mirrored one, whichever method drew it: what culling kept.
    pub fn objects_drawn(&self) -> (usize, usize) {
        let count = |ranges: &[std::ops::Range<u32>]| {
            self.objects
                .iter()
                .filter(|o| {
                    ranges
                        .iter()
                        .any(|r| r.start <= o.indices.start && o.indices.end <= r.end)
                })
                .count()
        };
        (
            count(&self.real_solids),
            count(&self.mirror_views[0].mirrored_solids),
        )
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
        if self.depth.as_ref().is_none_or(|d| d.size() != size) {
            self.depth = Some(OwnedTarget::new(
                &self.device,
                "depth-stencil",
                size,
                DEPTH_FORMAT,
                wgpu::TextureUsages::empty(),
            ));
        }
        self.depth.as_ref().expect("just made").view()
    }

    /// Draws one frame of the current method into `target`, of `size` pixels, and submits it.
    pub fn render(&mut self, target: &wgpu::TextureView, size: (u32, u32)) {
        self.render_timed(target, size, None);
    }

    /// [`Renderer::render`], writing GPU timestamps (needs `Features::TIMESTAMP_QUERY`) for
    /// frame `index` of `timestamps` around the method's whole frame, all its passes: an empty
    /// pass before them writes the first, an empty pass after them the second (benchmarks).
    pub fn render_timed(
        &mut self,
        target: &wgpu::TextureView,
        size: (u32, u32),
        timestamps: Option<(&PassTimestamps, u32)>,
    ) {
        let size = (size.0.max(1), size.1.max(1));
        let current = self.method.index();
        self.build_method(current);
        let depth = self.depth_view(size).clone();
        let aspect = size.0 as f32 / size.1 as f32;
        // Everything the GPU sees is relative to the render origin, like the meshes.
        let (scene, floor) = relative_frame(&self.scene, &self.floor, self.origin);
        let clip_from_world = scene.camera.clip_from_world(aspect);
        let real_frustum = Frustum::from_clip(clip_from_world);
        cull(
            &self.objects,
            self.culling,
            &real_frustum,
            &mut self.real_solids,
        );
        let rects = scene.mirror_rects().expect("validated with the scene");
        while self.mirror_views.len() < rects.len() {
            let index = self.mirror_views.len();
            let layout = self.pipelines.view_layout();
            self.mirror_views
                .push(MirrorViews::new(&self.device, layout, index));
        }
        for ((mirror, rect), views) in scene.mirrors().zip(&rects).zip(&mut self.mirror_views) {
            let mirror_from_world = rect.plane().mirror_from_world();
            let mirrored_clip = clip_from_world * mirror_from_world;
            let real = ViewUniforms::of_mirror(&scene, mirror, rect, clip_from_world);
            let mirrored = ViewUniforms::of_mirror(&scene, mirror, rect, mirrored_clip);
            views.real.write(&self.queue, &real);
            views.mirrored.write(&self.queue, &mirrored);
            let mirrored_frustum = Frustum::from_clip(mirrored_clip).in_front_of(rect.plane());
            cull(
                &self.objects,
                self.culling,
                &mirrored_frustum,
                &mut views.mirrored_solids,
            );
            views.rect = *rect;
        }
        let colours: Vec<Vec3> = scene.mirrors().map(|m| m.color).collect();
        self.buffers.write_mirror_colours(&self.queue, &colours);
        visible_mirrors(
            &rects,
            scene.camera.eye,
            &real_frustum,
            &mut self.visible_mirrors,
        );

        let built = self.methods[current].as_mut().expect("built above");
        if built.size != Some(size) {
            built.method.resize(&self.device, size);
            built.size = Some(size);
        }
        let frame = Frame {
            device: &self.device,
            queue: &self.queue,
            target,
            size,
            depth_stencil: &depth,
            scene: &scene,
            floor: &floor,
            draw: SceneDraw {
                pipelines: &self.pipelines,
                buffers: &self.buffers,
                objects: &self.objects,
                culling: self.culling,
                real_solids: &self.real_solids,
                real_view: &self.mirror_views[0].real.bind_group,
                mirrors: &self.mirror_views[..rects.len()],
                visible_mirrors: &self.visible_mirrors,
            },
            video: &self.video,
            coarse_glossy: self.coarse_glossy,
            glossy_estimate: self.glossy_estimate,
        };
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some(self.method.name()),
            });
        if let Some((timestamps, index)) = timestamps {
            timestamps.mark(&mut encoder, target, timestamps.begin_writes(index));
        }
        built.method.encode(&frame, &mut encoder);
        if let Some((timestamps, index)) = timestamps {
            timestamps.mark(&mut encoder, target, timestamps.end_writes(index));
        }
        self.queue.submit([encoder.finish()]);
    }

    /// Builds one method not built yet, in the registry's order; false when all were built.
    /// The component calls it after each frame, outside the frame, until it returns false.
    pub fn build_next_method(&mut self) -> bool {
        match self.methods.iter().position(Option::is_none) {
            Some(next) => {
                self.build_method(next);
                true
            }
            None => false,
        }
    }

    /// How many video frames the methods prefiltered for a rough floor, all together: at most
    /// one per upload drawn, none on a mirror floor.
    pub fn prefilters(&self) -> u64 {
        self.methods
            .iter()
            .flatten()
            .map(|built| built.method.prefilters())
            .sum()
    }

    /// How many of the registry's methods are built: none before the first frame.
    pub fn methods_built(&self) -> usize {
        self.methods.iter().filter(|m| m.is_some()).count()
    }

    /// Builds the `index`th method of the registry (its pipelines and buffers) unless it is.
    fn build_method(&mut self, index: usize) {
        if self.methods[index].is_some() {
            return;
        }
        let build = MethodBuild {
            device: &self.device,
            pipelines: &self.pipelines,
            target_format: self.target_format,
            texture_pipelines: &self.texture_pipelines,
        };
        self.methods[index] = Some(BuiltMethod {
            method: (registry::METHODS[index].build)(&build),
            size: None,
        });
    }
}
