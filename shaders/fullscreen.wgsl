// The vertex stage of every pass that fills a whole target from a texture (prefilter.wgsl,
// kawase.wgsl): one triangle over the target, with the target's own uv.

struct FullscreenOut {
    @builtin(position) clip: vec4<f32>,
    // (0, 0) at the target's top-left corner, (1, 1) at its bottom-right.
    @location(0) uv: vec2<f32>,
}

// One triangle over the whole target.
@vertex
fn vs_fullscreen(@builtin(vertex_index) index: u32) -> FullscreenOut {
    let corner = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    var out: FullscreenOut;
    out.clip = vec4<f32>(corner * 2.0 - 1.0, 0.0, 1.0);
    out.uv = vec2<f32>(corner.x, 1.0 - corner.y);
    return out;
}
