//! `none`: the scene and the floor, no reflection. The baseline both methods add to.

use super::{Frame, ReflectionMethod};

pub(crate) struct NoReflection;

impl ReflectionMethod for NoReflection {
    fn encode(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        let mut pass = frame.begin_main_pass(encoder, "none");
        frame.draw.draw_floor_opaque(&mut pass);
        frame.draw.draw_objects(&mut pass);
    }
}
