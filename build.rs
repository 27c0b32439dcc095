//! Writes each shader of `shaders/` into OUT_DIR without its comments, for `src/shaders.rs` to
//! compile into the binary: the comments explain the source, and in the shipped .wasm, where
//! every module repeats `common.wgsl`, they were two thirds of the shaders' 94 KB (12 KB
//! gzipped). Every line is kept, emptied of its comment, so that a compiler's line numbers
//! still point into the source file.

use std::path::Path;

fn main() {
    let out = Path::new(&std::env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("shaders");
    std::fs::create_dir_all(&out).expect("OUT_DIR is writable");
    println!("cargo:rerun-if-changed=shaders");
    for entry in std::fs::read_dir("shaders").expect("the shaders/ folder") {
        let path = entry.expect("a readable folder").path();
        if path.extension().is_none_or(|e| e != "wgsl") {
            continue;
        }
        let source = std::fs::read_to_string(&path).expect("a readable shader");
        let stripped: String = source
            .lines()
            .map(|line| {
                // WGSL has no string literals: `//` always begins a comment. (No shader of
                // ours uses block comments, which would need more than this.)
                let code = line.split("//").next().unwrap_or_default().trim_end();
                format!("{code}\n")
            })
            .collect();
        assert!(
            !stripped.contains("/*"),
            "{}: a block comment, which build.rs does not strip",
            path.display()
        );
        std::fs::write(out.join(path.file_name().expect("a file")), stripped)
            .expect("OUT_DIR is writable");
    }
}
