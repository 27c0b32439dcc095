//! The registry of methods is the one list: everything that names methods agrees with it.
#![cfg(not(target_arch = "wasm32"))]

use std::collections::HashSet;

use video_reflection::Method;

#[test]
fn every_named_method_is_registered_once_with_what_the_lists_show() {
    for method in [
        Method::NONE,
        Method::STENCIL,
        Method::GEOMETRIC,
        Method::GEOMETRIC_AFFINE,
        Method::GEOMETRIC_PAPER,
        Method::TEXTURE,
    ] {
        assert!(
            Method::all().any(|m| m == method),
            "{method:?} is not registered"
        );
    }
    let names: HashSet<&str> = Method::all().map(Method::name).collect();
    assert_eq!(
        names.len(),
        Method::all().count(),
        "a name is registered twice"
    );
    let colours: HashSet<[u8; 3]> = Method::all().map(Method::chart_colour).collect();
    assert_eq!(
        colours.len(),
        names.len(),
        "two methods share a chart colour"
    );
    for method in Method::all() {
        assert!(
            !method.label().is_empty() && !method.description().is_empty(),
            "{method}"
        );
        assert_eq!(method.name().parse::<Method>(), Ok(method));
        if let Some(variant) = method.variant() {
            assert!(
                method.name().starts_with(&format!("{}@", variant.family)),
                "{method} is a variant of {:?} but its name does not say so",
                variant.family
            );
        }
    }
    let unknown = "mirror".parse::<Method>().unwrap_err().to_string();
    for name in &names {
        assert!(
            unknown.contains(name),
            "the unknown-method error omits {name}: {unknown}"
        );
    }
}

/// `MethodName` in the component's TypeScript declarations lists the registry's names.
#[test]
fn the_typescript_method_names_are_the_registrys() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/www/video-reflection.d.ts");
    let declarations = std::fs::read_to_string(path).unwrap();
    let union = declarations
        .split("export type MethodName =")
        .nth(1)
        .and_then(|rest| rest.split(';').next())
        .expect("video-reflection.d.ts declares MethodName");
    let declared: Vec<&str> = union
        .split('|')
        .map(str::trim)
        .filter_map(|part| part.strip_prefix('\'')?.strip_suffix('\''))
        .collect();
    assert_eq!(
        declared,
        Method::names(),
        "MethodName in www/video-reflection.d.ts is not the registry's list"
    );
}
