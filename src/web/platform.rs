//! The browser as the renderer's `Platform`: its clock and its event loop.

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use crate::render::Platform;

/// The browser as the renderer's platform: nothing may block.
pub struct Browser;

impl Platform for Browser {
    async fn wait_for_gpu(&self, device: &wgpu::Device) {
        let _ = device.poll(wgpu::PollType::Poll);
        yield_to_event_loop().await;
    }
}

/// Yields to the browser's event loop once (a zero-delay timer), so GPU callbacks can run.
pub async fn yield_to_event_loop() {
    let promise = js_sys::Promise::new(&mut |resolve, _reject| {
        let global = js_sys::global();
        let set_timeout = js_sys::Reflect::get(&global, &"setTimeout".into())
            .ok()
            .and_then(|f| f.dyn_into::<js_sys::Function>().ok());
        let scheduled = set_timeout.and_then(|f| f.call2(&global, &resolve, &0.into()).ok());
        if scheduled.is_none() {
            let _ = resolve.call0(&JsValue::NULL);
        }
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

/// `performance.now()`: milliseconds since the page's navigation started (`Date.now()`
/// where there is no window or no `performance`).
pub fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or_else(js_sys::Date::now, |p| p.now())
}
