// The texture method on a rough floor. The reflection pass (mirrored.wgsl's `_distance`
// stages) leaves in the target's alpha how far each reflected point stands from the floor
// along its ray; the target's mip chain holds the reflection blurred at every scale. Each
// floor fragment then samples the GGX lobe as glossy `geometric` does (ggx.wgsl), takes each
// direction as far as the mirror ray went, finds that point in the target, and looks it up
// blurred by the sample's share of the lobe at that distance: sharp where things touch the
// floor, soft far from it. What the mirror ray meets stands in for what every ray of the lobe
// meets, so the blur leaks across jumps in distance (a pillar's edge over a far wall), the
// method's artefact.

// Group 2. Mirrors `GlossyReflectionUniforms` in src/render/texture.rs.
struct GlossyReflection {
    // xy: 1 / the drawing size in pixels (a fragment's position to its place on the target);
    // z: the target's texels per drawing pixel of the same view; w: drawing pixels per radian at
    // the centre.
    placement: vec4<f32>,
    // As `lobe_sample` takes it; w: the lobe's samples per fragment.
    material: vec4<f32>,
    // x: the target's levels; y: the camera's view as a share of the target's (the target is
    // wider by a guard band each side).
    chain: vec4<f32>,
}

@group(2) @binding(0) var<uniform> reflection: GlossyReflection;
@group(2) @binding(1) var reflection_texture: texture_2d<f32>;
@group(2) @binding(2) var reflection_sampler: sampler;

// The blur level k of the target holds, in level-0 texels: the fixed point of prefilter.wgsl's
// kernel and bilinear reconstruction, sqrt(5/12) of its own texel (see geometric_glossy.wgsl).
const REFLECTION_SIGMA: f32 = 0.645;

// The reflection blurred by a Gaussian of about `sigma` target texels around `uv`, between
// levels mixed so that the variances add up.
fn reflection_blurred(uv: vec2<f32>, sigma: f32) -> vec3<f32> {
    let scale = clamp(log2(max(sigma, REFLECTION_SIGMA) / REFLECTION_SIGMA), 0.0,
        reflection.chain.x - 1.0);
    let whole = floor(scale);
    let level = whole + (exp2(2.0 * (scale - whole)) - 1.0) / 3.0;
    // Gradients that select `level`, one level per quad (see geometric_glossy.wgsl).
    let reach = exp2(level) / vec2<f32>(textureDimensions(reflection_texture, 0));
    return textureSampleGrad(reflection_texture, reflection_sampler, uv,
        vec2<f32>(reach.x, 0.0), vec2<f32>(0.0, reach.y)).rgb;
}

// Filtered importance sampling of the reflection target: floor (1 - W) + sum w reflection / N,
// as the truth shades a floor pixel.
@fragment
fn fs_floor_glossy(in: FloorOut) -> @location(0) vec4<f32> {
    let n = view.floor_plane.xyz;
    let floor_colour = lit(floor_albedo(in.world), n);
    // The target holds a view wider than the camera's by the guard band, `chain.y` of it.
    let own_uv = 0.5 + (in.clip.xy * reflection.placement.xy - 0.5) * reflection.chain.y;
    let travel = decode_reflected_distance(
        textureSampleLevel(reflection_texture, reflection_sampler, own_uv, 0.0).a);
    let from_eye = length(view.eye.xyz - in.world);
    let frame = floor_frame(in.world);
    let count = u32(reflection.material.w);
    // A length across the ray at `travel` past the floor, as target texels.
    let texels_per_length = reflection.placement.w * reflection.placement.z / (from_eye + travel);
    var sum = vec3<f32>(0.0);
    var weights = 0.0;
    for (var i = 0u; i < count; i++) {
        let sample = lobe_sample(frame, i, count, reflection.material);
        if sample.weight <= 0.0 {
            continue;
        }
        // The point the sample's ray reaches at the mirror ray's distance, seen in the
        // mirror: its image below the floor, where the reflection pass drew it.
        let mirrored = sample.direction - 2.0 * dot(sample.direction, n) * n;
        let clip = view.clip_from_world * vec4<f32>(in.world + travel * mirrored, 1.0);
        var uv = own_uv;
        if clip.w > 0.0 {
            uv = vec2<f32>(0.5, -0.5) * clip.xy / clip.w * reflection.chain.y + 0.5;
        }
        let sigma = SAMPLE_BLUR * sqrt(sample.solid_angle) * travel * texels_per_length;
        sum += sample.weight * reflection_blurred(uv, sigma);
        weights += sample.weight;
    }
    let inverse_count = 1.0 / f32(count);
    return vec4<f32>(floor_colour * (1.0 - weights * inverse_count) + sum * inverse_count, 1.0);
}
