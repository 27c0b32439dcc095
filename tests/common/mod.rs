//! Shared by the native rendering tests.

use std::sync::OnceLock;

use video_reflection::headless::{Gpu, TARGET_FORMAT};
use video_reflection::{Renderer, Scene};

/// One device on the native (software) adapter for all tests of a binary. `make test` runs
/// these tests twice, on lavapipe and on SwiftShader (`VK_ICD_FILENAMES` picks the driver),
/// and names the adapter each run must get in `EXPECT_ADAPTER`, so that a driver missing or
/// ignored cannot pass for the other unnoticed.
pub fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| {
        let gpu = Gpu::new().expect("a Vulkan adapter (install mesa-vulkan-drivers)");
        if let Ok(expected) = std::env::var("EXPECT_ADAPTER") {
            let name = &gpu.adapter_info.name;
            assert!(
                name.to_lowercase().contains(&expected.to_lowercase()),
                "EXPECT_ADAPTER={expected}, but the tests run on {name}"
            );
        }
        gpu
    })
}

/// A renderer of `scene` on [`gpu`] whose video texture holds the `size` pixel frame `rgba`.
pub fn renderer_showing(scene: Scene, (width, height): (u32, u32), rgba: &[u8]) -> Renderer {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue, TARGET_FORMAT, scene).unwrap();
    renderer
        .video_mut()
        .upload_rgba(&gpu.device, &gpu.queue, width, height, rgba)
        .unwrap();
    renderer
}
