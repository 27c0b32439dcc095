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

// Group 2. Mirrors `GlossyUniforms` in src/render/glossy.rs.
struct Glossy {
    // xyz: the screen's top-left corner.
    screen_origin: vec4<f32>,
    // xyz: the screen's top edge (left to right) over its squared length, so that a world
    // offset dotted with it is an offset in u; w: the video's width in texels.
    u_from_world: vec4<f32>,
    // The same down the left edge, for v; w: the video's height in texels.
    v_from_world: vec4<f32>,
    // x: the chain's border (uv each side); y: its levels.
    chain: vec4<f32>,
    // x: GGX alpha; y: Schlick's F0, or negative for the constant reflectivity z; w: the
    // lobe's samples per fragment.
    material: vec4<f32>,
    // The coarse estimate's placement (ggx.wgsl's `full_share`).
    coarse: vec4<f32>,
}

@group(2) @binding(0) var<uniform> glossy: Glossy;
@group(2) @binding(1) var chain_texture: texture_2d<f32>;
@group(2) @binding(2) var chain_sampler: sampler;
// Group 3 of the full-resolution polygon: the coarse pass's estimate, the drawing's size over
// 4 each way.
@group(3) @binding(0) var coarse_texture: texture_2d<f32>;
@group(3) @binding(1) var coarse_sampler: sampler;

struct GlossyOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) projective_uv: vec3<f32>,
    @location(1) world: vec3<f32>,
}

@vertex
fn vs_glossy(in: ReflectionIn) -> GlossyOut {
    var out: GlossyOut;
    out.clip = view.clip_from_world * vec4<f32>(in.position, 1.0);
    out.projective_uv = in.projective_uv;
    out.world = in.position;
    return out;
}

// The blur a level of the chain adds, as a multiple of 2^level video texels: each level holds
// a blur of half its own texel (the fixed point of prefilter.wgsl's kernel, variance 1/4
// texel^2) and bilinear reconstruction adds a tent's variance, 1/6: sqrt(5/12) of a texel,
// each texel 2^(level + 1) video texels wide.
const CHAIN_SIGMA: f32 = 1.291;
// The raw video's own blur, bilinear reconstruction only: variance 1/6 texel^2.
const RAW_VARIANCE: f32 = 0.1667;

// The screen premultiplied by its coverage, (rgb c, c), blurred by a Gaussian of `sigma`
// video texels around `uv`: the raw video where the blur is under a level-0 texel's, the
// chain above. Between two levels (or the raw video and level 0) the mix is weighted so that
// the variances add up to sigma's, which a mix by the logarithm would overshoot by up to a
// quarter.
fn screen_blurred(uv: vec2<f32>, sigma: f32) -> vec4<f32> {
    let border = glossy.chain.x;
    let chain_uv = (uv + border) / (1.0 + 2.0 * border);
    let scale = clamp(log2(max(sigma, CHAIN_SIGMA) / CHAIN_SIGMA), 0.0, glossy.chain.y - 1.0);
    let whole = floor(scale);
    let level = whole + (exp2(2.0 * (scale - whole)) - 1.0) / 3.0;
    // Past the chain's square the blurred screen is taken as nothing; the clamping sampler
    // would repeat the square's edge, which at coarse levels holds part of the screen.
    let in_chain = all(chain_uv >= vec2<f32>(0.0)) && all(chain_uv <= vec2<f32>(1.0));
    let to_chain = clamp((sigma * sigma - RAW_VARIANCE) / (CHAIN_SIGMA * CHAIN_SIGMA - RAW_VARIANCE),
        0.0, 1.0);
    var blurred = vec4<f32>(0.0);
    if to_chain > 0.0 && in_chain {
        // Gradients that select `level`: software rasterisers take one level per 2x2 quad
        // from gradients, where an explicit level costs a level per pixel (several times
        // slower on llvmpipe).
        let reach = exp2(level) / vec2<f32>(textureDimensions(chain_texture, 0));
        blurred = textureSampleGrad(chain_texture, chain_sampler, chain_uv,
            vec2<f32>(reach.x, 0.0), vec2<f32>(0.0, reach.y));
    }
    var raw = vec4<f32>(0.0);
    let on_screen = all(uv >= vec2<f32>(0.0)) && all(uv <= vec2<f32>(1.0));
    if to_chain < 1.0 && on_screen {
        raw = vec4<f32>(textureSampleLevel(video_texture, video_sampler, uv, 0.0).rgb, 1.0);
    }
    return mix(raw, blurred, to_chain);
}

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
@fragment
fn fs_glossy(in: GlossyOut) -> @location(0) vec4<f32> {
    let n = view.floor_plane.xyz;
    let to_eye = normalize(view.eye.xyz - in.world);
    let mirror = 2.0 * dot(n, to_eye) * n - to_eye;
    let facing = dot(view.screen_plane.xyz, mirror);
    let to_screen = -dot(view.screen_plane, vec4<f32>(in.world, 1.0));
    let meets_screen = facing < 0.0 && to_screen < 0.0;
    // 0 where it does not, so that nothing infinite reaches the derivatives.
    let travel = select(0.0, to_screen / facing, meets_screen);
    let u = dot(in.world + travel * mirror - glossy.screen_origin.xyz, glossy.u_from_world.xyz);
    let pixel_texels = length(vec2<f32>(dpdx(u), dpdy(u))) * glossy.u_from_world.w;
    let frame = floor_frame(in.world);
    // A mirror ray that never meets the screen leaves only the lobe's far tails to reach
    // it: a smooth glow, which the coarse pass holds.
    var blur = COARSE_ABOVE;
    if meets_screen {
        let texels_per_metre = glossy.u_from_world.w * length(glossy.u_from_world.xyz);
        blur = lobe_spread_across(glossy.material.x, frame.to_eye.z) * travel * texels_per_metre
            / max(pixel_texels, 1e-6);
    }
    let to_full = full_share(blur, glossy.coarse);
    if to_full >= 1.0 {
        return glossy_estimate(in.world, frame);
    }
    let coarse = textureSampleLevel(coarse_texture, coarse_sampler, in.clip.xy * glossy.coarse.xy,
        0.0);
    if to_full <= 0.0 {
        return coarse;
    }
    return mix(coarse, glossy_estimate(in.world, frame), to_full);
}
