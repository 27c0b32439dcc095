//! The seam between the renderer and the platform it runs on: what the renderer needs and
//! cannot do itself, without naming any platform. `headless` implements it natively and
//! `web` in a browser.

use std::future::Future;

/// What a readback needs of the platform while it waits for the GPU.
pub trait Platform {
    /// Lets the GPU make progress: natively this may block until the device is idle; in a
    /// browser nothing may block, and on the WebGL2 backend callbacks fire only from
    /// `device.poll`, so it polls once and yields to the event loop.
    fn wait_for_gpu(&self, device: &wgpu::Device) -> impl Future<Output = ()>;
}
