//! `geometric-occluders`: the geometric method, plus the mirror images of just those objects
//! that can hide part of a screen's reflection, drawn only inside that screen's reflection
//! polygon. Which objects: decided on the CPU each frame from their bounding boxes, per
//! screen ([`crate::geometry::OccluderVolume`]); the rest of the scene is never drawn
//! mirrored, so the cost grows with what the reflections show, not with the scene.
//!
//! When no object is selected the frame is the geometric method's, pass for pass. Otherwise,
//! in the same one pass:
//! 1. the geometric method's drawing, each screen's polygon (drawn first, the floor folded
//!    in) marking the stencil with its own mark, the floor drawn around them, and the scene
//!    drawn after them clearing the marks wherever it covers the floor: the marks are left on
//!    the pixels that show each screen's reflection;
//! 2. the selected objects, mirrored, where a mark is, cut at the floor and at the screen's
//!    plane (a uniform per screen, at a dynamic offset). Each fragment's colour is complete,
//!    the floor it is seen in blended in (`shaders/occluders.wgsl`), so nothing has to be
//!    drawn after them. An object wholly before the plane of every screen whose polygon is
//!    drawn (seen from the eye's mirror image: a pillar in a room of wall screens) has no
//!    plane to be cut at, and is drawn once over every screen's mark; the others once per screen that selects them,
//!    where that screen's mark is, cut at its plane. So with many screens an object is not
//!    drawn once per screen for nothing.
//!
//! Several mirrors: each polygon's occluders are selected in its own mirror's volume, mirrored
//! through that mirror's view and cut at its plane. The once-over-every-mark draw is kept to
//! polygons of one mirror (another mirror's marks would take the wrong mirror image), so with
//! several mirrors every occluder is drawn per polygon.
//!
//! Step 2 cannot test depth against what step 1 left (the floor, nearer than any mirror
//! image), yet the occluders must hide one another. So each occluder fragment writes its
//! depth scaled by the depth of the floor point it is seen in: below that floor depth, and in
//! the same order as the fragments' own depths at that pixel. A second pass with its depth
//! cleared would do the same without rescaling, but clearing depth while keeping the stencil
//! cost as much as the occluders themselves on the software rasterisers (measured with
//! `bench --quick --methods geometric-occluders`). Step 2 costs the occluders' own pixels,
//! nothing in proportion to the floor or the polygon.

use bytemuck::{Pod, Zeroable};

use super::geometric::{self, CornerSolver, GeometricReflection, TextureMapping};
use super::method_spec::MethodBuild;
use super::pipeline::{stencil_test, PipelineSpec};
use super::scene_draw::{SCREEN_LAYOUT, SOLID_LAYOUT};
use super::{Frame, ReflectionMethod};
use crate::geometry::OccluderVolume;

/// Mirrors `OccludedScreen` in `shaders/occluders.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct OccludedScreen {
    /// (n, -n.C) of the screen's plane, as `View::screen_plane`.
    plane: [f32; 4],
}

/// Each screen's plane, one uniform block each at its own dynamic offset.
struct ScreenPlanes {
    layout: wgpu::BindGroupLayout,
    buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    /// Bytes from one block to the next: the device's uniform offset alignment.
    stride: u64,
    /// The planes the buffer holds.
    written: Vec<glam::Vec4>,
}

impl ScreenPlanes {
    /// The group's layout, and the bytes from one screen's block to the next.
    fn layout(device: &wgpu::Device) -> (wgpu::BindGroupLayout, u64) {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("geometric-occluders: screen planes"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: wgpu::BufferSize::new(
                        std::mem::size_of::<OccludedScreen>() as u64
                    ),
                },
                count: None,
            }],
        });
        let alignment = device.limits().min_uniform_buffer_offset_alignment as u64;
        let stride = (std::mem::size_of::<OccludedScreen>() as u64).next_multiple_of(alignment);
        (layout, stride)
    }

    /// Room for `screens` planes, bound to `layout`.
    fn with_room(
        device: &wgpu::Device,
        layout: wgpu::BindGroupLayout,
        stride: u64,
        screens: usize,
    ) -> Self {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("geometric-occluders: screen planes"),
            size: stride * screens.max(1) as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("geometric-occluders: screen planes"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(std::mem::size_of::<OccludedScreen>() as u64),
                }),
            }],
        });
        Self {
            layout,
            buffer,
            bind_group,
            stride,
            written: Vec::new(),
        }
    }

    /// Every screen's plane written, in [`crate::Scene::screens`]' order, then [`NO_PLANE`],
    /// room made first; nothing when they are what was written last.
    fn write(&mut self, frame: &Frame<'_>) {
        let planes: Vec<glam::Vec4> = frame
            .scene
            .screens()
            .map(|s| super::screen_plane(&s.corners))
            .chain([NO_PLANE])
            .collect();
        if planes == self.written {
            return;
        }
        if self.buffer.size() < self.stride * planes.len() as u64 {
            *self = Self::with_room(frame.device, self.layout.clone(), self.stride, planes.len());
        }
        let mut bytes = vec![0u8; (self.stride as usize) * planes.len()];
        for (i, plane) in planes.iter().enumerate() {
            let block = OccludedScreen {
                plane: plane.to_array(),
            };
            let start = i * self.stride as usize;
            bytes[start..start + std::mem::size_of::<OccludedScreen>()]
                .copy_from_slice(bytemuck::bytes_of(&block));
        }
        frame.queue.write_buffer(&self.buffer, 0, &bytes);
        self.written = planes;
    }

    /// The dynamic offset of screen `screen`'s plane; `screens` (their count) gives
    /// [`NO_PLANE`]'s.
    fn offset(&self, screen: usize) -> u32 {
        (self.stride * screen as u64) as u32
    }
}

/// A plane every point is in front of (0 x + 1 > 0): nothing is cut at it.
const NO_PLANE: glam::Vec4 = glam::Vec4::W;

pub(crate) struct OccluderReflection {
    geometric: GeometricReflection,
    /// The geometric method's polygon, marking the stencil.
    marked_reflection: wgpu::RenderPipeline,
    /// The scene as it is, clearing the mark where it is drawn.
    solid_unmarking: wgpu::RenderPipeline,
    screen_unmarking: wgpu::RenderPipeline,
    /// Drawn where one screen's mark is (the stencil reference).
    solid_occluder: wgpu::RenderPipeline,
    /// Drawn where any screen's mark is.
    solid_occluder_any_mark: wgpu::RenderPipeline,
    screen_planes: ScreenPlanes,
    selected: Selected,
}

/// This frame's selected objects (indices into the frame's objects), kept to reuse the
/// allocations.
#[derive(Default)]
struct Selected {
    /// Those wholly before every screen's plane, drawn once over every mark.
    uncut: Vec<usize>,
    /// The others, per drawn polygon: drawn over its mark, cut at its screen's plane.
    per_polygon: Vec<Vec<usize>>,
}

impl OccluderReflection {
    pub fn new(build: &MethodBuild) -> Self {
        let (device, shared, target_format) = (build.device, build.pipelines, build.target_format);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("geometric-occluders: occluders.wgsl"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::OCCLUDERS.into()),
        });
        // Every pipeline of a module takes the groups it declares (the GL backend wants them
        // all in the layout): the screen planes are group 2.
        let (planes_layout, stride) = ScreenPlanes::layout(device);
        let layout = shared.layout_with(device, "geometric-occluders", &[&planes_layout]);
        let pipeline = |spec: PipelineSpec| spec.build(device, &layout, target_format);

        // As `geometric.rs` draws it (first, the floor folded in, no depth test), each
        // screen's polygon marking the stencil with its own mark.
        let mut marked_reflection = PipelineSpec::opaque(
            "geometric-occluders: reflection",
            &module,
            "vs_reflection",
            "fs_reflection_on_floor",
            geometric::LAYOUT,
        );
        marked_reflection.depth_compare = wgpu::CompareFunction::Always;
        marked_reflection.stencil = geometric::polygon_stencil();

        let unmarking = |label, vertex_entry, fragment_entry, layout| {
            let mut spec =
                PipelineSpec::opaque(label, &module, vertex_entry, fragment_entry, layout);
            spec.stencil =
                stencil_test(wgpu::CompareFunction::Always, wgpu::StencilOperation::Zero);
            pipeline(spec)
        };

        let mut solid_occluder = PipelineSpec::opaque(
            "geometric-occluders: occluders mirrored",
            &module,
            "vs_solid",
            "fs_solid_occluder",
            SOLID_LAYOUT,
        );
        solid_occluder.front_face = wgpu::FrontFace::Cw;
        solid_occluder.stencil =
            stencil_test(wgpu::CompareFunction::Equal, wgpu::StencilOperation::Keep);
        let mut any_mark = solid_occluder.clone();
        any_mark.label = "geometric-occluders: occluders mirrored, over every mark";
        // Passes where the stencil is not the reference 0: any mark.
        any_mark.stencil = stencil_test(
            wgpu::CompareFunction::NotEqual,
            wgpu::StencilOperation::Keep,
        );

        Self {
            geometric: GeometricReflection::new(
                build,
                CornerSolver::ClosedForm,
                TextureMapping::Projective,
            ),
            marked_reflection: pipeline(marked_reflection),
            solid_unmarking: unmarking(
                "geometric-occluders: solids",
                "vs_solid",
                "fs_solid",
                SOLID_LAYOUT,
            ),
            screen_unmarking: unmarking(
                "geometric-occluders: screen",
                "vs_screen",
                "fs_screen",
                SCREEN_LAYOUT,
            ),
            solid_occluder: pipeline(solid_occluder),
            solid_occluder_any_mark: pipeline(any_mark),
            screen_planes: ScreenPlanes::with_room(device, planes_layout, stride, 2),
            selected: Selected::default(),
        }
    }
}

/// The objects that can hide part of each drawn polygon's reflection, into `selected`;
/// whether any was selected.
fn select(
    frame: &Frame<'_>,
    polygons: &[geometric::DrawnPolygon],
    selected: &mut Selected,
) -> bool {
    let eye = frame.scene.camera.eye;
    let screens: Vec<_> = frame.scene.screens().collect();
    let volumes: Vec<OccluderVolume> = polygons
        .iter()
        .map(|drawn| {
            let corners = &screens[drawn.screen].corners;
            let mirror = frame.draw.mirrors[drawn.mirror].rect.plane();
            OccluderVolume::new(mirror, eye, corners, &drawn.polygon)
        })
        .collect();
    let one_mirror = polygons.windows(2).all(|p| p[0].mirror == p[1].mirror);
    // Wholly before the plane of every screen that marks the stencil: never cut. (Where no
    // screen's polygon is drawn there is no mark to draw over.)
    let uncut = |bounds: &crate::geometry::Aabb| {
        one_mirror && volumes.iter().all(|v| v.lies_before_screen(bounds))
    };
    let objects = frame.draw.objects;
    selected.uncut.clear();
    selected.per_polygon.resize_with(polygons.len(), Vec::new);
    // Per object, once it is first kept: whether it is never cut, and whether it is listed.
    let mut never_cut: Vec<Option<bool>> = vec![None; objects.len()];
    for (volume, chosen) in volumes.iter().zip(selected.per_polygon.iter_mut()) {
        chosen.clear();
        for (i, object) in objects.iter().enumerate() {
            if !volume.may_hold(&object.bounds) {
                continue;
            }
            match never_cut[i] {
                Some(true) => {}
                Some(false) => chosen.push(i),
                None if uncut(&object.bounds) => {
                    never_cut[i] = Some(true);
                    selected.uncut.push(i);
                }
                None => {
                    never_cut[i] = Some(false);
                    chosen.push(i);
                }
            }
        }
    }
    !selected.uncut.is_empty()
        || selected.per_polygon[..polygons.len()]
            .iter()
            .any(|chosen| !chosen.is_empty())
}

impl ReflectionMethod for OccluderReflection {
    fn encode(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        let polygons = self.geometric.prepare(frame);
        if !select(frame, polygons, &mut self.selected) {
            self.geometric.encode_prepared(frame, encoder);
            return;
        }
        self.screen_planes.write(frame);
        let scene = &frame.draw;
        let mut pass = frame.begin_main_pass(encoder, "geometric-occluders");
        pass.set_bind_group(2, &self.screen_planes.bind_group, &[0]);
        self.geometric
            .draw_polygon(&mut pass, scene, &self.marked_reflection);
        self.geometric.draw_floor_around_polygons(&mut pass, scene);
        pass.set_pipeline(&self.solid_unmarking);
        scene.draw_solids(&mut pass);
        pass.set_pipeline(&self.screen_unmarking);
        scene.buffers.draw_screens(&mut pass);

        let ranges = |chosen: &[usize]| {
            let objects = scene.objects;
            chosen
                .iter()
                .map(move |&i| objects[i].indices.clone())
                .collect::<Vec<_>>()
        };
        let polygons = self.geometric.polygons();
        if let (false, Some(first)) = (self.selected.uncut.is_empty(), polygons.first()) {
            // All the polygons' mirror (see `select`).
            let views = &scene.mirrors[first.mirror];
            pass.set_bind_group(0, &views.mirrored.bind_group, &[]);
            let no_plane = self.screen_planes.offset(frame.scene.screens().count());
            pass.set_bind_group(2, &self.screen_planes.bind_group, &[no_plane]);
            pass.set_stencil_reference(0);
            pass.set_pipeline(&self.solid_occluder_any_mark);
            scene
                .buffers
                .draw_solid_objects(&mut pass, ranges(&self.selected.uncut));
        }
        pass.set_pipeline(&self.solid_occluder);
        for (drawn, chosen) in polygons.iter().zip(&self.selected.per_polygon) {
            if chosen.is_empty() {
                continue;
            }
            let views = &scene.mirrors[drawn.mirror];
            pass.set_bind_group(0, &views.mirrored.bind_group, &[]);
            let offset = self.screen_planes.offset(drawn.screen);
            pass.set_bind_group(2, &self.screen_planes.bind_group, &[offset]);
            pass.set_stencil_reference(drawn.mark);
            scene.buffers.draw_solid_objects(&mut pass, ranges(chosen));
        }
    }
}
