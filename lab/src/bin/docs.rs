//! `make docs`: rewrites the docs' generated parts (see `video_reflection_lab::docs`) from the
//! registry and the committed results files, and says which files changed.

use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    match video_reflection_lab::docs::regenerate(&root) {
        Ok(files) => {
            for (path, text) in files {
                let old = std::fs::read_to_string(&path).unwrap_or_default();
                if old != text {
                    if let Err(e) = std::fs::write(&path, text) {
                        eprintln!("{}: {e}", path.display());
                        return ExitCode::FAILURE;
                    }
                    println!("wrote {}", path.display());
                }
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("make docs: {e}");
            ExitCode::FAILURE
        }
    }
}
