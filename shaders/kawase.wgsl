// The blur the web's planar reflectors offer today, as drei's `MeshReflectorMaterial` documents
// it: the reflection target blurred by Kawase passes (each averages four bilinear taps at the
// diagonal offsets of its pass, which grow from pass to pass) and mixed with the sharp target
// by `mixBlur * roughness`. It knows nothing of distance: near and far are blurred alike.
// After fullscreen.wgsl.

// Group 0, one per pass. Mirrors `KawasePass` in src/render/texture.rs.
struct KawasePass {
    // x: this pass's tap offset, in source texels.
    offset: vec4<f32>,
}

@group(0) @binding(0) var<uniform> pass_settings: KawasePass;
@group(0) @binding(1) var source_texture: texture_2d<f32>;
@group(0) @binding(2) var source_sampler: sampler;

@fragment
fn fs_kawase(in: FullscreenOut) -> @location(0) vec4<f32> {
    let texel = 1.0 / vec2<f32>(textureDimensions(source_texture, 0));
    var sum = vec3<f32>(0.0);
    for (var i = 0u; i < 4u; i++) {
        let corner = vec2<f32>(f32(i & 1u), f32(i >> 1u)) * 2.0 - 1.0;
        let p = in.uv + corner * pass_settings.offset.x * texel;
        sum += textureSampleLevel(source_texture, source_sampler, p, 0.0).rgb;
    }
    return vec4<f32>(sum * 0.25, 1.0);
}
