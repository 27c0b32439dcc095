//! Native, offscreen rendering on whatever adapter Vulkan offers (lavapipe on the build
//! machines): the `render` binary, the native tests and the benchmarks draw through this.

use crate::render::{create_target, read_texture_rgba, Platform, RenderError, Renderer};

/// The offscreen target format: sRGB, like the browser's canvas view.
pub const TARGET_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// Gives Mesa a runtime directory when the environment has none. Mesa's Vulkan drivers print
/// "XDG_RUNTIME_DIR is invalid or not set" on every start unless `XDG_RUNTIME_DIR` names an
/// absolute path; a user who runs `render` by hand would read that as a failure. Only a
/// missing or unusable value is replaced, by a private folder (mode 0700) in the temporary
/// directory; errors of the driver itself still reach the terminal.
///
/// Call it first thing in `main`, before any thread starts: it sets an environment variable.
#[cfg(unix)]
pub fn ensure_runtime_dir() {
    use std::os::unix::fs::{DirBuilderExt, PermissionsExt};
    let usable = std::env::var_os("XDG_RUNTIME_DIR")
        .map(std::path::PathBuf::from)
        .is_some_and(|dir| dir.is_absolute() && dir.is_dir());
    if usable {
        return;
    }
    let dir = std::env::temp_dir().join("video-reflection-runtime");
    // It may exist already, from an earlier run: whether it is ours is checked next.
    let _ = std::fs::DirBuilder::new().mode(0o700).create(&dir);
    let private = std::fs::metadata(&dir)
        .is_ok_and(|m| m.is_dir() && m.permissions().mode() & 0o777 == 0o700);
    // Not made and not ours (another user's, or not a folder): leave the variable alone.
    if private {
        std::env::set_var("XDG_RUNTIME_DIR", &dir);
    }
}

/// The native platform: waiting for the GPU may block.
pub struct Native;

impl Platform for Native {
    async fn wait_for_gpu(&self, device: &wgpu::Device) {
        // An error here is a lost device; the map callback then reports it.
        let _ = device.poll(wgpu::PollType::wait_indefinitely());
    }
}

/// Why no GPU could be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum HeadlessError {
    /// No adapter: install a Vulkan driver (on Debian, `mesa-vulkan-drivers` gives lavapipe).
    #[error("no GPU adapter found ({0}); on Debian, `apt-get install mesa-vulkan-drivers` gives a software one")]
    NoAdapter(String),
    /// The adapter refused a device.
    #[error("the adapter refused a device: {0}")]
    NoDevice(String),
}

/// A device and queue on a native adapter, preferring a CPU (software) one so results are
/// deterministic across machines.
pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub adapter_info: wgpu::AdapterInfo,
}

impl Gpu {
    pub fn new() -> Result<Self, HeadlessError> {
        let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
        descriptor.backends = wgpu::Backends::VULKAN;
        let instance = wgpu::Instance::new(descriptor);
        let adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::VULKAN));
        let adapter = adapters
            .iter()
            .find(|a| a.get_info().device_type == wgpu::DeviceType::Cpu)
            .or(adapters.first())
            .cloned()
            .ok_or_else(|| HeadlessError::NoAdapter("Vulkan lists no adapter".into()))?;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("headless"),
            // For benchmarks, where the adapter has them.
            required_features: adapter.features() & wgpu::Features::TIMESTAMP_QUERY,
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| HeadlessError::NoDevice(e.to_string()))?;
        Ok(Self {
            device,
            queue,
            adapter_info: adapter.get_info(),
        })
    }
}

/// Draws one frame of the renderer's current method at `size` and reads it back as sRGB
/// RGBA8, top row first.
pub fn render_to_rgba(renderer: &mut Renderer, size: (u32, u32)) -> Result<Vec<u8>, RenderError> {
    let texture = create_target(
        renderer.device(),
        "offscreen target",
        size,
        TARGET_FORMAT,
        wgpu::TextureUsages::COPY_SRC,
    );
    renderer.render(&texture.create_view(&Default::default()), size);
    let (device, queue) = (renderer.device().clone(), renderer.queue().clone());
    pollster::block_on(read_texture_rgba(&device, &queue, &texture, &Native))
}
