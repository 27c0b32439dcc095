// The render-to-texture reflection: the mirrored scene's stages (mirrored.wgsl) draw into the
// reflection target; then this floor stage samples that target where each floor pixel lands
// on it.

// Group 2: the reflection target of the frame being drawn.
struct Reflection {
    // 1 / the drawing size in pixels: a fragment's position times this is its place on the
    // reflection target, whatever that target's own size.
    target_from_pixel: vec2<f32>,
    // WebGL2 wants uniform blocks in multiples of 16 bytes.
    _padding: vec2<f32>,
}

@group(2) @binding(0) var<uniform> reflection: Reflection;
@group(2) @binding(1) var reflection_texture: texture_2d<f32>;
@group(2) @binding(2) var reflection_sampler: sampler;

// The floor over its reflection, in the proportions every method blends them:
// floor * (1 - reflectivity) + reflection * reflectivity.
@fragment
fn fs_floor_reflected(in: FloorOut) -> @location(0) vec4<f32> {
    let floor_colour = lit(floor_albedo(in.world), view.floor_plane.xyz);
    let uv = in.clip.xy * reflection.target_from_pixel;
    let mirrored = textureSample(reflection_texture, reflection_sampler, uv).rgb;
    return vec4<f32>(mix(floor_colour, mirrored, view.floor_color.a), 1.0);
}
