//! Real-time floor reflections of a playing video, by two methods behind one interface:
//! Kilgard's stencil planar reflection, and Lee & Lee's (2009) geometric method, which
//! computes where the video's corners appear reflected and texture-maps the current frame
//! there instead of rendering the scene twice.
//!
//! Layers: [`geometry`] (plain maths, no GPU), [`scene`] (the serde description and its
//! meshes), [`scene::gltf`] (a user's glTF 2.0 scene: its triangles, screens and mirrors), [`render`] (wgpu: one module per method), and platform glue apart from them:
//! `headless` natively, `web` in a browser.

pub mod geometry;
pub mod glossy;
mod method;
pub mod render;
pub mod scene;
pub mod shaders;

#[cfg(not(target_arch = "wasm32"))]
pub mod headless;
#[cfg(target_arch = "wasm32")]
pub mod web;

pub use method::{Declined, Method, UnknownMethod};
pub use render::{RenderError, Renderer};
pub use scene::{Scene, SceneError};
