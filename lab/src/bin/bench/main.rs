//! Speed and accuracy of every method, measured in one run on the same scene: `make bench`
//! (the full matrix) and `make bench-quick`. Native, on the software adapter.

#[cfg(not(target_arch = "wasm32"))]
mod glossy;
#[cfg(not(target_arch = "wasm32"))]
mod run;
#[cfg(not(target_arch = "wasm32"))]
mod sweep;

#[cfg(not(target_arch = "wasm32"))]
use run::{bench_target, FrameLoop, View};

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    run::main()
}

/// Native only.
#[cfg(target_arch = "wasm32")]
fn main() {}
