//! The docs' generated parts are what `make docs` writes from the registry and the committed
//! results files: text from data, the same on any machine.
#![cfg(not(target_arch = "wasm32"))]

use std::path::Path;

#[test]
fn the_committed_docs_are_what_make_docs_writes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let files = video_reflection_lab::docs::regenerate(&root).unwrap();
    assert!(!files.is_empty());
    for (path, text) in files {
        let committed = std::fs::read_to_string(&path).unwrap();
        assert!(
            committed == text,
            "{} is not what `make docs` writes from the registry and the results files: run `make docs`",
            path.display()
        );
    }
}
