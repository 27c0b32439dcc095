//! The lab: what measures the renderer and is not shipped with it. The ground truth (a CPU
//! ray tracer), the image metrics, the test pattern that plays the video natively, the
//! benchmark (its core, the native `bench` and `render` binaries, and the in-page benchmark's
//! own wasm module, which only the benchmark loads).

pub mod bench;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod docs;
/// glTF binary files: the sample scenes and the import tests' scenes.
pub mod glb;
/// The floor's microfacet model, shared with the renderer that draws it.
pub use video_reflection::glossy;
/// The glossy floor's LTC tables, fitted to that model (`make ltc`).
pub mod ltc_fit;
pub mod metrics;
#[cfg(not(target_arch = "wasm32"))]
pub mod png_file;
pub mod reference;
#[cfg(not(target_arch = "wasm32"))]
pub mod scene_file;
/// The showroom, a sample scene the built-in room cannot describe (make scenes).
#[cfg(not(target_arch = "wasm32"))]
pub mod showroom;
pub mod test_pattern;

#[cfg(target_arch = "wasm32")]
pub mod web_bench;
#[cfg(target_arch = "wasm32")]
pub mod web_compare;
