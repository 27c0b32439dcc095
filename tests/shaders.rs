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

/// Every file of `shaders/` is compiled into some module, as `build.rs` wrote it: every line
/// kept (a compiler's line numbers point into the source), no comment left, no code lost.
#[test]
fn every_shader_file_is_in_a_module_without_its_comments() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let built = std::path::Path::new(env!("OUT_DIR")).join("shaders");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let source = std::fs::read_to_string(&path).unwrap();
        let shipped = std::fs::read_to_string(built.join(path.file_name().unwrap())).unwrap();
        let name = path.display();
        assert_eq!(
            source.lines().count(),
            shipped.lines().count(),
            "{name}: its lines kept"
        );
        for (line, kept) in source.lines().zip(shipped.lines()) {
            let code = line.split("//").next().unwrap().trim_end();
            assert_eq!(
                kept, code,
                "{name}: the code of {line:?}, without its comment"
            );
        }
        assert!(
            video_reflection::shaders::ALL
                .iter()
                .any(|(_, module)| module.contains(&shipped)),
            "{name} is in no module"
        );
    }
}

/// Every module with a fragment stage translates to GLSL ES 3.00, what WebGL2 compiles: a
/// WGSL built-in that naga writes as a later GLSL's (`reverseBits` as `bitfieldReverse`, ES
/// 3.10) fails here instead of on WebGL2 only, where the pipeline would not build. Each entry
/// point on its own, as wgpu's GL backend translates them.
#[test]
fn every_entry_point_translates_to_webgl2_glsl() {
    use naga::back::glsl;
    for (name, source) in video_reflection::shaders::ALL {
        let module = naga::front::wgsl::parse_str(source).unwrap();
        let info = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap();
        for entry in &module.entry_points {
            let options = glsl::Options {
                version: glsl::Version::Embedded {
                    version: 300,
                    is_webgl: true,
                },
                ..Default::default()
            };
            let pipeline = glsl::PipelineOptions {
                shader_stage: entry.stage,
                entry_point: entry.name.clone(),
                multiview: None,
            };
            let mut out = String::new();
            glsl::Writer::new(
                &mut out,
                &module,
                &info,
                &options,
                &pipeline,
                naga::proc::BoundsCheckPolicies::default(),
            )
            .and_then(|mut writer| writer.write())
            .unwrap_or_else(|e| panic!("{name}, {}: {e}", entry.name));
            assert!(
                !out.contains("bitfieldReverse"),
                "{name}, {}: GLSL ES 3.00 has no bitfieldReverse",
                entry.name
            );
        }
    }
}
