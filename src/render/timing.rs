//! GPU time of frames, from timestamp queries, for the benchmarks (native and browser): two
//! timestamps per frame, around all of the method's passes, resolved and read back together.

use super::{read_buffer, Platform, RenderError};

pub struct PassTimestamps {
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    read: wgpu::Buffer,
    frames: u32,
    period_ns: f64,
}

impl PassTimestamps {
    /// Room for `frames` frames; `None` when the device lacks `Features::TIMESTAMP_QUERY`.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, frames: u32) -> Option<Self> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let size = 16 * u64::from(frames);
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(Self {
            queries: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("pass timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2 * frames,
            }),
            resolve: buffer(
                "pass timestamps: resolve",
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            ),
            read: buffer(
                "pass timestamps: read",
                wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            ),
            frames,
            period_ns: f64::from(queue.get_timestamp_period()),
        })
    }

    pub fn frames(&self) -> u32 {
        self.frames
    }

    /// The write at the start of frame `frame` of the batch (below [`PassTimestamps::frames`]).
    pub fn begin_writes(&self, frame: u32) -> wgpu::RenderPassTimestampWrites<'_> {
        wgpu::RenderPassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(2 * frame),
            end_of_pass_write_index: None,
        }
    }

    /// The write at the end of frame `frame` of the batch.
    pub fn end_writes(&self, frame: u32) -> wgpu::RenderPassTimestampWrites<'_> {
        wgpu::RenderPassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: None,
            end_of_pass_write_index: Some(2 * frame + 1),
        }
    }

    /// An empty pass over `target` (loaded and stored as it is) that only writes `writes`: a
    /// method's frame may have any number of passes, so its time is taken between two of
    /// these rather than inside one of its own.
    pub(crate) fn mark(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        writes: wgpu::RenderPassTimestampWrites<'_>,
    ) {
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("timestamp"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: Some(writes),
            occlusion_query_set: None,
            multiview_mask: None,
        });
    }

    /// After the batch's submissions: each frame's GPU time in milliseconds. Waits for the
    /// GPU to finish the batch.
    pub async fn read_ms(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        platform: &impl Platform,
    ) -> Result<Vec<f64>, RenderError> {
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("pass timestamps"),
        });
        encoder.resolve_query_set(&self.queries, 0..2 * self.frames, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.read, 0, 16 * u64::from(self.frames));
        queue.submit([encoder.finish()]);
        let ticks: Vec<u64> =
            bytemuck::pod_collect_to_vec(&read_buffer(device, &self.read, platform).await?);
        Ok(ticks
            .chunks_exact(2)
            .map(|t| t[1].saturating_sub(t[0]) as f64 * self.period_ns / 1e6)
            .collect())
    }
}
