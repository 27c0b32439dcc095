// The texture method on a rough floor. The reflection pass (mirrored.wgsl's `_distance`
// stages) leaves in the target's alpha how far each reflected point stands from the floor
// along its ray; the target's mip chain holds the reflection blurred at every scale. Each
// floor fragment then samples the GGX lobe as glossy `geometric` does (ggx.wgsl), takes each
// direction as far as the mirror ray went, finds that point in the target, and looks it up
// blurred by the sample's share of the lobe at that distance: sharp where things touch the
// floor, soft far from it. What the mirror ray meets stands in for what every ray of the lobe
// meets, so the blur leaks across jumps in distance (a pillar's edge over a far wall), the
// method's artefact.
//
// Where the blur is wide, the reflection is read from the coarse estimate (ggx.wgsl's
// `full_share`, src/render/coarse.rs), drawn first at a pixel per 4x4 block by
// `fs_floor_glossy_coarse`.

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
    // The coarse estimate's placement (ggx.wgsl's `full_share`).
    coarse: vec4<f32>,
    // The lobe at LOBE_BINS viewing cosines (src/glossy.rs's `LobeTable`). Read by
    // `fs_floor_glossy_footprint` alone.
    lobe: array<LobeBin, 32>,
}

@group(2) @binding(0) var<uniform> reflection: GlossyReflection;
@group(2) @binding(1) var reflection_texture: texture_2d<f32>;
@group(2) @binding(2) var reflection_sampler: sampler;
// Group 3 of the floor in the frame: the coarse pass's estimate.
@group(3) @binding(0) var coarse_texture: texture_2d<f32>;
@group(3) @binding(1) var coarse_sampler: sampler;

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

// Where a floor fragment's mirror ray went, and how far past the floor.
struct MirrorRay {
    // The fragment's place on the target.
    own_uv: vec2<f32>,
    travel: f32,
    // `travel` as the target's alpha holds it.
    encoded: f32,
}

fn mirror_ray(clip_xy: vec2<f32>) -> MirrorRay {
    var ray: MirrorRay;
    // The target holds a view wider than the camera's by the guard band, `chain.y` of it.
    ray.own_uv = 0.5 + (clip_xy * reflection.placement.xy - 0.5) * reflection.chain.y;
    ray.encoded = textureSampleLevel(reflection_texture, reflection_sampler, ray.own_uv, 0.0).a;
    ray.travel = decode_reflected_distance(ray.encoded);
    return ray;
}

// Filtered importance sampling of the reflection target: (sum w reflection / N, W), the
// reflection premultiplied and the share of the floor it takes, as the truth shades a floor
// pixel: floor (1 - W) + sum w reflection / N.
fn reflection_estimate(world: vec3<f32>, frame: FloorFrame, ray: MirrorRay) -> vec4<f32> {
    let n = view.floor_plane.xyz;
    let travel = ray.travel;
    let from_eye = length(view.eye.xyz - world);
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
        let clip = view.clip_from_world * vec4<f32>(world + travel * mirrored, 1.0);
        var uv = ray.own_uv;
        if clip.w > 0.0 {
            uv = target_uv(clip);
        }
        let sigma = SAMPLE_BLUR * sqrt(sample.solid_angle) * travel * texels_per_length;
        sum += sample.weight * reflection_blurred(uv, sigma);
        weights += sample.weight;
    }
    return vec4<f32>(sum, weights) / f32(count);
}

// The lobe table at the viewing cosine `mu`.
fn lobe_at(mu: f32) -> LobeBin {
    let at = lobe_bins_at(mu);
    return mix_lobe_bins(reflection.lobe[at.i], reflection.lobe[at.i + 1u], at.t);
}

// Where the point whose clip position (in the camera's view) is `clip`, in front of the eye,
// lies on the target, which holds a view wider by the guard band.
fn target_uv(clip: vec4<f32>) -> vec2<f32> {
    return vec2<f32>(0.5, -0.5) * clip.xy / clip.w * reflection.chain.y + 0.5;
}

// How far a small step `step` from the point whose clip position is `clip` moves on the
// target, in uv: the projection's derivative there.
fn target_uv_step(clip: vec4<f32>, step: vec3<f32>) -> vec2<f32> {
    let moved = view.clip_from_world * vec4<f32>(step, 0.0);
    return vec2<f32>(0.5, -0.5) * (moved.xy * clip.w - clip.xy * moved.w) / (clip.w * clip.w)
        * reflection.chain.y;
}

// The plane of incidence at a floor point as the mirror ray's image below the floor sees it:
// the eye's ray, a direction in the plane at right angles to it towards where a ray tilted to
// the normal has its image (away from the floor, below it), and the direction across.
struct ImageFrame {
    ray: vec3<f32>,
    towards_normal: vec3<f32>,
    across: vec3<f32>,
}

// One quarter of the lobe (`LobeQuarter`) as a lookup: at the mirror ray's distance `travel`,
// `centre` from the mirror ray towards the normal, blurred by its spreads.
fn quarter_lookup(world: vec3<f32>, frame: ImageFrame, travel: f32, centre: f32,
    spread_in_plane: f32, spread_across: f32) -> vec3<f32> {
    let direction = frame.ray * cos(centre) + frame.towards_normal * sin(centre);
    let in_plane = frame.towards_normal * cos(centre) - frame.ray * sin(centre);
    let clip = view.clip_from_world * vec4<f32>(world + travel * direction, 1.0);
    if clip.w <= 0.0 {
        return vec3<f32>(0.0);
    }
    let texels = vec2<f32>(textureDimensions(reflection_texture, 0));
    let axis_1 = target_uv_step(clip, in_plane * (travel * spread_in_plane)) * texels;
    let axis_2 = target_uv_step(clip, frame.across * (travel * spread_across)) * texels;
    // The levels blur alike every way: their sigma the footprint's, of the same area.
    return reflection_blurred(target_uv(clip), sqrt(length(axis_1) * length(axis_2)));
}

// The reflection under the lobe seen the engines' way: what the mirror ray met stands in for
// what the whole lobe meets, at that distance. The lobe is four lookups in the target's
// chain, one per quarter of its weight in the plane of incidence (GGX's lobe is skewed and
// heavy-tailed there), each blurred by its quarter's spread: four lookups in place of the
// lobe's samples. Premultiplied by the lobe's albedo.
fn footprint_estimate(world: vec3<f32>, ray: MirrorRay) -> vec4<f32> {
    let n = view.floor_plane.xyz;
    // What the mirror ray met, as far as every lookup goes.
    let distance = ray.travel;
    var frame: ImageFrame;
    // Below the floor the mirror ray's image goes on along the eye's ray.
    frame.ray = normalize(world - view.eye.xyz);
    let lobe = lobe_at(max(-dot(frame.ray, n), 1e-4));
    var across = cross(frame.ray, n);
    if dot(across, across) < 1e-8 {
        across = cross(vec3<f32>(1.0, 0.0, 0.0), n);
    }
    frame.across = normalize(across);
    frame.towards_normal = cross(frame.ray, frame.across);
    // Unrolled: a software rasteriser runs a loop lane by lane under a mask.
    let colour = 0.25 * (
        quarter_lookup(world, frame, distance, lobe.centre.x, lobe.spread_in_plane.x,
            lobe.spread_across.x)
        + quarter_lookup(world, frame, distance, lobe.centre.y, lobe.spread_in_plane.y,
            lobe.spread_across.y)
        + quarter_lookup(world, frame, distance, lobe.centre.z, lobe.spread_in_plane.z,
            lobe.spread_across.z)
        + quarter_lookup(world, frame, distance, lobe.centre.w, lobe.spread_in_plane.w,
            lobe.spread_across.w));
    return vec4<f32>(lobe.albedo.x * colour, lobe.albedo.x);
}

// Jumps in the encoded distance (mirrored.wgsl's encoding: 0.023 is 10% of 1 + distance) under
// which the coarse estimate is used, and over which every pixel computes its own.
const JUMP_BELOW: f32 = 0.01;
const JUMP_ABOVE: f32 = 0.03;

// The coarse pass: the estimate at a pixel per 4x4 block, into a texture of its own.
@fragment
fn fs_floor_glossy_coarse(in: FloorOut) -> @location(0) vec4<f32> {
    // The fragment's place in the drawing's pixels, which the target's placement is in.
    return reflection_estimate(in.world, floor_frame(in.world),
        mirror_ray(in.clip.xy * reflection.coarse.zw));
}

// How much of its estimate a floor fragment computes itself (ggx.wgsl's `full_share`), from
// the blur's width in pixels there: the lobe's spread across the plane of incidence (its
// narrow side) carried as far as the mirror ray travelled, seen from the eye that far away.
fn floor_to_full(world: vec3<f32>, ray: MirrorRay) -> f32 {
    let from_eye = length(view.eye.xyz - world);
    // As floor_frame's `to_eye.z`, without the frame, which most fragments never need.
    let mu = max(dot(normalize(view.eye.xyz - world), view.floor_plane.xyz), 1e-4);
    let blur = lobe_spread_across(reflection.material.x, mu) * ray.travel
        * reflection.placement.w / (from_eye + ray.travel);
    // Where what the floor reflects jumps in distance (an object's edge over what stands
    // behind it) the estimate jumps too, which the coarse one, interpolated between blocks,
    // cannot hold: there the fragment computes its own. A jump shows as the distance here far
    // from its average over two coarse blocks around, from the chain's level of that size.
    let around = textureSampleLevel(reflection_texture, reflection_sampler, ray.own_uv,
        log2(max(2.0 * reflection.coarse.z * reflection.placement.z, 1.0))).a;
    return max(full_share(blur, reflection.coarse),
        smoothstep(JUMP_BELOW, JUMP_ABOVE, abs(around - ray.encoded)));
}

fn coarse_here(clip: vec4<f32>) -> vec4<f32> {
    return textureSampleLevel(coarse_texture, coarse_sampler, clip.xy * reflection.coarse.xy, 0.0);
}

// The lit floor under the premultiplied estimate.
fn floor_under(world: vec3<f32>, estimate: vec4<f32>) -> vec4<f32> {
    let floor_colour = lit(floor_albedo(world), view.floor_plane.xyz);
    return vec4<f32>(floor_colour * (1.0 - estimate.a) + estimate.rgb, 1.0);
}

// The floor where the blur is wide: the coarse estimate, the stencil marked so that the
// floor's own draw after it skips the pixel (a software rasteriser runs every lane through
// both sides of a branch). Elsewhere discarded and left to that draw.
@fragment
fn fs_floor_glossy_wide(in: FloorOut) -> @location(0) vec4<f32> {
    if floor_to_full(in.world, mirror_ray(in.clip.xy)) > 0.0 {
        discard;
    }
    return floor_under(in.world, coarse_here(in.clip));
}

// The floor the wide draw left: each fragment computes its own estimate, mixed with the
// coarse one where the blur is neither narrow nor wide.
@fragment
fn fs_floor_glossy(in: FloorOut) -> @location(0) vec4<f32> {
    let ray = mirror_ray(in.clip.xy);
    let to_full = floor_to_full(in.world, ray);
    var estimate: vec4<f32>;
    if to_full >= 1.0 {
        estimate = reflection_estimate(in.world, floor_frame(in.world), ray);
    } else {
        estimate = coarse_here(in.clip);
        if to_full > 0.0 {
            estimate = mix(estimate, reflection_estimate(in.world, floor_frame(in.world), ray),
                to_full);
        }
    }
    return floor_under(in.world, estimate);
}

// The floor of `texture@1-footprint`: every fragment its footprint estimate, no coarse pass.
@fragment
fn fs_floor_glossy_footprint(in: FloorOut) -> @location(0) vec4<f32> {
    return floor_under(in.world, footprint_estimate(in.world, mirror_ray(in.clip.xy)));
}
