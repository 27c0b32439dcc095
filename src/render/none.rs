//! `none`: the scene and the floor, no reflection. The baseline both methods add to.

use super::scene_draw::SceneDraw;
use super::ReflectionMethod;

pub(crate) struct NoReflection;

impl ReflectionMethod for NoReflection {
    fn draw(&self, pass: &mut wgpu::RenderPass<'_>, scene: &SceneDraw<'_>) {
        scene.draw_floor_opaque(pass);
        scene.draw_objects(pass);
    }
}
