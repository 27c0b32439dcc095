//! Browser glue (wasm32 only): the canvas surface, the `<video>` element's frames, and the
//! JS-facing `App`. The renderer itself knows nothing of the browser.

mod app;
mod errors;
mod gpu;
mod js_values;
mod platform;
mod video;

pub use app::App;
pub use errors::ErrorKind;
pub use gpu::{connect, Backend, BrowserGpu, ConnectError};
pub use js_values::set_field;
pub use platform::{now_ms, yield_to_event_loop, Browser};
pub use video::{may_read_pixels, pixels_readable, UploadVideoElement};

use wasm_bindgen::prelude::*;

#[wasm_bindgen(start)]
fn start() {
    console_error_panic_hook::set_once();
    // wgpu says what it works around or refuses through `log`; without a logger it is lost.
    // An error here means a logger is already installed, which then hears it.
    let _ = console_log::init_with_level(log::Level::Warn);
}
