// `geometric` on a rough floor. The polygon is the reflection of the screen grown by the
// blur's reach. Each of its fragments traces a fixed set of the GGX lobe's directions to the
// screen's plane, exactly, and looks each up in the prefiltered video chain (prefilter.wgsl)
// blurred by the share of the lobe it stands for at the distance it travels: sharp where the
// screen touches the floor, soft far from it, with no depth pass and no second scene. The
// screen is a textured area light and this is its filtered importance sampling. See
// ../shared/GLOSSY.md.
//
// Where the blur is wide the estimate changes slowly across the image, so it is computed
// first at a pixel per 4x4 block (`fs_glossy_coarse`, the coarse pass) and read back there
// (`fs_glossy`); only where the blur is narrow, near where the screen meets the floor, does a
// pixel compute it itself.

// Uniforms, chain and vertex stage: glossy_screen.wgsl.

// Group 3 of the full-resolution polygon: the coarse pass's estimate, the drawing's size over
// 4 each way.
@group(3) @binding(0) var coarse_texture: texture_2d<f32>;
@group(3) @binding(1) var coarse_sampler: sampler;

// Filtered importance sampling (Colbert & Krivanek 2007): a fixed set of the lobe's
// directions, the same for every pixel, each traced to the screen's plane exactly and
// looked up in the chain blurred by the share of the lobe it stands for (its solid angle,
// 1 / (samples pdf), spread over the screen at the distance it travels). Weighted
// F G2 / G1 as the truth weights them: the lobe's skew at grazing angles, its heavy tails,
// Fresnel per facet and the distance each ray travels are all exact but for the count.
// Premultiplied, blended `src + dst (1 - src.a)`: floor (1 - W c) + W video_blurred.
fn glossy_estimate(world: vec3<f32>, frame: FloorFrame) -> vec4<f32> {
    let count = u32(glossy.material.w);
    let screen_normal = view.screen_plane.xyz;
    let to_screen = -dot(view.screen_plane, vec4<f32>(world, 1.0));
    let texel_area = 1.0 / (glossy.u_from_world.w * glossy.v_from_world.w
        * sqrt(dot(glossy.u_from_world.xyz, glossy.u_from_world.xyz)
        * dot(glossy.v_from_world.xyz, glossy.v_from_world.xyz)));
    var sum = vec4<f32>(0.0);
    for (var i = 0u; i < count; i++) {
        let sample = lobe_sample(frame, i, count, glossy.material);
        let facing = dot(screen_normal, sample.direction);
        let travel = to_screen / facing;
        if sample.weight <= 0.0 || facing >= 0.0 || travel <= 0.0 {
            continue;
        }
        let hit = world + travel * sample.direction;
        let uv = vec2<f32>(dot(hit - glossy.screen_origin.xyz, glossy.u_from_world.xyz),
            dot(hit - glossy.screen_origin.xyz, glossy.v_from_world.xyz));
        // The sample's solid angle as an area on the screen's plane, in video texels.
        let area = sample.solid_angle * travel * travel / abs(facing);
        let sigma = SAMPLE_BLUR * sqrt(area / texel_area);
        sum += sample.weight * screen_blurred(uv, sigma);
    }
    return sum / f32(count);
}

// The coarse pass: the estimate at a pixel per 4x4 block, into a texture of its own.
@fragment
fn fs_glossy_coarse(in: GlossyOut) -> @location(0) vec4<f32> {
    return glossy_estimate(in.world, floor_frame(in.world));
}

// The full-resolution polygon. The blur's width in pixels here is the lobe's spread across
// the plane of incidence (its narrow side) carried as far as the mirror ray travels to the
// screen's plane, in video texels, over the video texels one pixel spans there (from the
// derivatives of where the mirror ray lands, taken before any branch).
// How much of its estimate the fragment at `world` computes itself (ggx.wgsl's `full_share`),
// from the blur there: the lobe's spread across the plane of incidence (its narrow side)
// carried as far as the mirror ray travels to the screen's plane, in video texels, over the
// video texels one pixel spans there (from the derivatives of where the mirror ray lands,
// taken before any branch). The same for both estimates.
fn own_share(world: vec3<f32>) -> f32 {
    let n = view.floor_plane.xyz;
    let to_eye = normalize(view.eye.xyz - world);
    let mirror = 2.0 * dot(n, to_eye) * n - to_eye;
    let facing = dot(view.screen_plane.xyz, mirror);
    let to_screen = -dot(view.screen_plane, vec4<f32>(world, 1.0));
    let meets_screen = facing < 0.0 && to_screen < 0.0;
    // 0 where it does not, so that nothing infinite reaches the derivatives.
    let travel = select(0.0, to_screen / facing, meets_screen);
    let u = dot(world + travel * mirror - glossy.screen_origin.xyz, glossy.u_from_world.xyz);
    let pixel_texels = length(vec2<f32>(dpdx(u), dpdy(u))) * glossy.u_from_world.w;
    // A mirror ray that never meets the screen leaves only the lobe's far tails to reach
    // it: a smooth glow, which the coarse pass holds.
    var blur = COARSE_ABOVE;
    if meets_screen {
        let texels_per_metre = glossy.u_from_world.w * length(glossy.u_from_world.xyz);
        blur = lobe_spread_across(glossy.material.x, max(dot(n, to_eye), 1e-4)) * travel
            * texels_per_metre / max(pixel_texels, 1e-6);
    }
    return full_share(blur, glossy.coarse);
}

// The coarse estimate where the fragment does not compute its own.
fn coarse_here(clip: vec4<f32>) -> vec4<f32> {
    return textureSampleLevel(coarse_texture, coarse_sampler, clip.xy * glossy.coarse.xy, 0.0);
}

// The full-resolution polygon where the blur is wide, for either estimate: the coarse
// estimate, the stencil marked so that the estimate's own draw after it skips the pixel.
// Elsewhere discarded and left to that draw.
@fragment
fn fs_wide_blur(in: GlossyOut) -> @location(0) vec4<f32> {
    if own_share(in.world) > 0.0 {
        discard;
    }
    return coarse_here(in.clip);
}

// The full-resolution polygon, the lobe sampled.
@fragment
fn fs_glossy(in: GlossyOut) -> @location(0) vec4<f32> {
    let to_full = own_share(in.world);
    if to_full >= 1.0 {
        return glossy_estimate(in.world, floor_frame(in.world));
    }
    let coarse = coarse_here(in.clip);
    if to_full <= 0.0 {
        return coarse;
    }
    return mix(coarse, glossy_estimate(in.world, floor_frame(in.world)), to_full);
}

// The coarse pass of the area light (geometric_ltc.wgsl).
@fragment
fn fs_area_light_coarse(in: GlossyOut) -> @location(0) vec4<f32> {
    return ltc_estimate(in.world);
}

// The full-resolution polygon, the screen an LTC area light.
@fragment
fn fs_area_light(in: GlossyOut) -> @location(0) vec4<f32> {
    let to_full = own_share(in.world);
    // One call: a software rasteriser would run two for every lane that takes either.
    var own = vec4<f32>(0.0);
    if to_full > 0.0 {
        own = ltc_estimate(in.world);
    }
    return mix(coarse_here(in.clip), own, to_full);
}
