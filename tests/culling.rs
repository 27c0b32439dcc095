//! Per-object frustum culling (on by default) never changes a picture: for every method, from
//! the paper's views and from random poses in and around the room, the image with culling on
//! equals the image with it off, to the bit (the same rasteriser draws both; a culled object
//! would have given no fragment). And it does cull: from view (a) some objects are skipped in
//! the real view and in the mirrored one, so the comparison is not vacuous.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{pattern_renderer, scene_at};
use proptest::prelude::*;
use video_reflection::headless::render_to_rgba;
use video_reflection::{Method, Scene};

const SIZE: (u32, u32) = (200, 120);

fn same_with_and_without_culling(scene: Scene) -> Result<(), String> {
    let mut renderer = pattern_renderer(scene);
    for method in Method::all() {
        renderer.set_method(method);
        renderer.set_culling(true);
        let culled = render_to_rgba(&mut renderer, SIZE).unwrap();
        renderer.set_culling(false);
        let all = render_to_rgba(&mut renderer, SIZE).unwrap();
        if culled != all {
            return Err(format!("{method}: culling changed the picture"));
        }
    }
    Ok(())
}

#[test]
fn culling_skips_objects_in_view_a_and_changes_nothing() {
    let scene = scene_at([0.0, 0.8, 2.0], [0.0, 0.0, 0.6]);
    let mut renderer = pattern_renderer(scene.clone());
    renderer.set_method(Method::STENCIL);
    render_to_rgba(&mut renderer, SIZE).unwrap();
    let total = scene.meshes().objects.len();
    let (real, mirrored) = renderer.objects_drawn();
    println!("view (a): {real} of {total} objects drawn in the real view, {mirrored} mirrored");
    assert!(real < total && mirrored < total, "nothing culled");
    same_with_and_without_culling(scene).unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    #[test]
    fn culling_never_changes_a_picture(
        eye in (-7.0f32..7.0, 0.05f32..7.0, -8.0f32..8.0),
        look_at in (-6.0f32..6.0, -1.0f32..5.0, -7.0f32..7.0),
    ) {
        let scene = scene_at([eye.0, eye.1, eye.2], [look_at.0, look_at.1, look_at.2]);
        prop_assume!(scene.validate().is_ok());
        prop_assert_eq!(same_with_and_without_culling(scene), Ok(()));
    }
}
