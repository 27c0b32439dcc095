//! What the native binaries' command lines share.

use video_reflection::Method;

/// A method by its registry name, each listed with its description in `--help`; an unknown
/// name is refused with the list.
pub fn method_parser() -> impl clap::builder::TypedValueParser<Value = Method> {
    use clap::builder::TypedValueParser;
    let names =
        Method::all().map(|m| clap::builder::PossibleValue::new(m.name()).help(m.description()));
    clap::builder::PossibleValuesParser::new(names)
        .map(|name| name.parse().expect("clap passes only the registry's names"))
}

/// Whether `path` names a glTF file (.glb or .gltf) rather than a scene description.
pub fn is_gltf(path: &std::path::Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("glb") || e.eq_ignore_ascii_case("gltf"))
}

/// A glTF file made a scene, its external buffers and images read from beside it; what it leaves out
/// printed to stderr after `program`'s name.
pub fn read_gltf_scene(
    program: &str,
    path: &std::path::Path,
) -> Result<video_reflection::Scene, String> {
    let read = |p: &std::path::Path| {
        std::fs::read(p).map_err(|e| format!("cannot read {}: {e}", p.display()))
    };
    let bytes = read(path)?;
    let mut files = std::collections::HashMap::new();
    if !bytes.starts_with(b"glTF") {
        // A .gltf: the buffers it names by relative URI, from its folder.
        let document: serde_json::Value = serde_json::from_slice(&bytes)
            .map_err(|e| format!("{}: not glTF JSON: {e}", path.display()))?;
        let folder = path.parent().unwrap_or(std::path::Path::new("."));
        let uris = |key: &str| {
            let entries = document[key].as_array().into_iter().flatten();
            let uris = entries.filter_map(|b| b["uri"].as_str());
            uris.filter(|uri| !uri.starts_with("data:"))
                .map(str::to_string)
                .collect::<Vec<_>>()
        };
        // As exporters write it: `My%20Scene.bin` is the file "My Scene.bin".
        let beside = |uri: &str| {
            folder.join(
                percent_encoding::percent_decode_str(uri)
                    .decode_utf8_lossy()
                    .as_ref(),
            )
        };
        for uri in uris("buffers") {
            files.insert(uri.clone(), read(&beside(&uri))?);
        }
        // An image that cannot be read is left out: a normal map, or the screen's poster, is
        // not drawn, and the import refuses by name a drawn one it lacks.
        for uri in uris("images") {
            if let Ok(bytes) = std::fs::read(beside(&uri)) {
                files.insert(uri, bytes);
            }
        }
    }
    let (scene, notes) = crate::scene_file::scene_from_gltf(&bytes, &files)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    for note in notes {
        eprintln!("{program}: {}: {note}", path.display());
    }
    Ok(scene)
}
