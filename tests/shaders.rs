//! Every WGSL module passes naga's parser and validator, so a broken shader fails here rather
//! than on a user's code path.
#![cfg(not(target_arch = "wasm32"))]

#[test]
fn every_wgsl_module_validates() {
    for (name, source) in video_reflection::shaders::ALL {
        let module = naga::front::wgsl::parse_str(source)
            .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
    }
}

#[test]
fn every_shader_file_is_in_a_module() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    for entry in std::fs::read_dir(dir).unwrap() {
        let text = std::fs::read_to_string(entry.unwrap().path()).unwrap();
        assert!(
            video_reflection::shaders::ALL
                .iter()
                .any(|(_, source)| source.contains(&text)),
            "a .wgsl file is in no module"
        );
    }
}
