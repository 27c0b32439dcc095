//! Shared by the native rendering tests.

use std::sync::OnceLock;

use video_reflection::headless::Gpu;

/// One device on the native (software) adapter for all tests of a binary.
pub fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| Gpu::new().expect("a Vulkan adapter (install mesa-vulkan-drivers)"))
}
