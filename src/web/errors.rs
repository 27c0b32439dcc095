//! The errors the API throws: a JavaScript `Error` with a `kind` saying what failed, and
//! the scene's field names turned into the setters' argument names.

use wasm_bindgen::prelude::*;

/// The scene's fields as the setters' arguments name them.
const API_NAMES: [(&str, &str); 7] = [
    ("scene field `camera.look_at`", "lookAt"),
    ("`camera.eye`", "eye"),
    ("scene field `camera.fov_y_deg`", "fovYDeg"),
    ("scene field `floor.reflectivity`", "reflectivity"),
    ("scene field `floor.roughness`", "roughness"),
    ("scene field `floor.fresnel_f0`", "fresnelF0"),
    ("scene field `vertex_budget`", "vertexBudget"),
];

/// A setter's error in the names of its arguments: `reflectivity is 1.5, outside [0, 1]`
/// rather than the scene's `floor.reflectivity`, with the same rule behind it.
pub(crate) fn in_api_names(error: crate::RenderError) -> JsValue {
    let message = API_NAMES
        .iter()
        .fold(error.to_string(), |m, (field, name)| m.replace(field, name));
    js_error(message)
}

/// What kind of failure an error thrown to JavaScript is, as its `kind` property says, so
/// that the component acts on it without reading the message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// A bad argument or scene: nothing changed, the previous state keeps working.
    Input,
    /// The video failed; drawing goes on with its last picture.
    Video,
    /// The GPU device or context was lost: rebuild on a new one.
    Context,
    /// The GPU could not start, or reported an error while drawing.
    Gpu,
    /// A bug.
    Internal,
}

impl ErrorKind {
    pub fn name(self) -> &'static str {
        match self {
            ErrorKind::Input => "input",
            ErrorKind::Video => "video",
            ErrorKind::Context => "context",
            ErrorKind::Gpu => "gpu",
            ErrorKind::Internal => "internal",
        }
    }
}

/// A JavaScript `Error` with `message` and a `kind` property.
pub(crate) fn failure(kind: ErrorKind, message: impl std::fmt::Display) -> JsValue {
    let error = js_sys::Error::new(&message.to_string());
    let _ = js_sys::Reflect::set(&error, &"kind".into(), &kind.name().into());
    error.into()
}

/// An error in the caller's input.
pub(crate) fn js_error(message: impl std::fmt::Display) -> JsValue {
    failure(ErrorKind::Input, message)
}
