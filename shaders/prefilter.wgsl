// The video frame prefiltered for a rough floor: a mip chain of the frame in a bordered
// square, each texel premultiplied by the share of it the screen covers, (rgb c, c). The
// border, as wide as the screen's half each side (`BORDER`), holds c = 0, so a blur samples
// a screen that fades to nothing past its edges, as a bright rectangle's reflection does,
// instead of the edge texels repeated. Level k is about a Gaussian of sigma 2^k video
// texels: each texel of level 0 spans two video texels and each level halves the last.
// After fullscreen.wgsl, not common.wgsl: these passes bind nothing of the scene's.

// The border's width each side, in screen widths and heights. Mirrors `BORDER` in
// src/render/glossy.rs.
const BORDER: f32 = 0.5;

@group(0) @binding(0) var source_texture: texture_2d<f32>;
@group(0) @binding(1) var source_sampler: sampler;

// Level 0 from the video: four bilinear taps a video texel away diagonally (a 4x4 box where
// the taps fall between texels), each counted only if it lies on the screen.
@fragment
fn fs_first_level(in: FullscreenOut) -> @location(0) vec4<f32> {
    let video_uv = in.uv * (1.0 + 2.0 * BORDER) - BORDER;
    let texel = 1.0 / vec2<f32>(textureDimensions(source_texture, 0));
    var sum = vec4<f32>(0.0);
    for (var i = 0u; i < 4u; i++) {
        let offset = vec2<f32>(f32(i & 1u), f32(i >> 1u)) * 2.0 - 1.0;
        let p = video_uv + offset * texel;
        if all(p >= vec2<f32>(0.0)) && all(p <= vec2<f32>(1.0)) {
            sum += vec4<f32>(textureSampleLevel(source_texture, source_sampler, p, 0.0).rgb, 1.0);
        }
    }
    return sum * 0.25;
}

// Level k + 1 from level k: four bilinear taps 0.75 of a source texel away diagonally, the
// kernel (1, 3, 3, 1) / 8 in each direction, which keeps each level's blur at half a texel of
// its own. At the coarse levels the screen's blur reaches the square's edge: a tap past it
// adds nothing, as the border's own texels would.
@fragment
fn fs_next_level(in: FullscreenOut) -> @location(0) vec4<f32> {
    let texel = 1.0 / vec2<f32>(textureDimensions(source_texture, 0));
    var sum = vec4<f32>(0.0);
    for (var i = 0u; i < 4u; i++) {
        let offset = (vec2<f32>(f32(i & 1u), f32(i >> 1u)) * 2.0 - 1.0) * 0.75;
        let p = in.uv + offset * texel;
        // Past the square there is nothing (the sampler would repeat its edge instead).
        if all(p >= vec2<f32>(0.0)) && all(p <= vec2<f32>(1.0)) {
            sum += textureSampleLevel(source_texture, source_sampler, p, 0.0);
        }
    }
    return sum * 0.25;
}
