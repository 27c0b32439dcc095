//! Draws one frame of any method to a PNG on a native (software) adapter.
//!
//! `render --method geometric --size 1280x720 --eye 0,2,6 --look-at 0,1.4,-4 --out f.png --report`
//! `render --dump-scene [--scene scene.json]`

#[cfg(not(target_arch = "wasm32"))]
mod cli;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

/// Native only: in a browser, `web::App` draws instead.
#[cfg(target_arch = "wasm32")]
fn main() {}
