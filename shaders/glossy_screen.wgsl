// The rough floor's screen, shared by `geometric`'s two glossy estimates (the sampled lobe,
// geometric_glossy.wgsl, and the LTC area light, geometric_ltc.wgsl): the uniforms, the
// prefiltered video chain and its lookup, and the polygon's vertex stage. See
// src/render/glossy.rs and ../shared/GLOSSY.md.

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
    // xyz: the screen's top edge and left edge (top to bottom), world lengths.
    screen_across: vec4<f32>,
    screen_down: vec4<f32>,
    // The LTC fit at the floor's roughness (src/glossy/ltc.rs, `row_at`), one per viewing
    // angle `i * LTC_MAX_ANGLE / 31`: the inverse matrix's m00, m02, m20, m22 ...
    ltc_matrix: array<vec4<f32>, 32>,
    // ... and the lobe's reflectance there, four angles to a vector.
    ltc_reflectance: array<vec4<f32>, 8>,
}

@group(2) @binding(0) var<uniform> glossy: Glossy;
@group(2) @binding(1) var chain_texture: texture_2d<f32>;
@group(2) @binding(2) var chain_sampler: sampler;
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
    let to_chain = clamp((sigma * sigma - RAW_VARIANCE) / (CHAIN_SIGMA * CHAIN_SIGMA - RAW_VARIANCE),
        0.0, 1.0);
    var blurred = vec4<f32>(0.0);
    if to_chain > 0.0 {
        blurred = chain_blurred(uv, sigma);
    }
    var raw = vec4<f32>(0.0);
    let on_screen = all(uv >= vec2<f32>(0.0)) && all(uv <= vec2<f32>(1.0));
    if to_chain < 1.0 && on_screen {
        raw = vec4<f32>(textureSampleLevel(video_texture, video_sampler, uv, 0.0).rgb, 1.0);
    }
    return mix(raw, blurred, to_chain);
}

// The chain's part of `screen_blurred`, at the level of `sigma` (at least level 0): the one
// lookup where the blur is wide enough that the raw video has no share.
fn chain_blurred(uv: vec2<f32>, sigma: f32) -> vec4<f32> {
    let border = glossy.chain.x;
    let chain_uv = (uv + border) / (1.0 + 2.0 * border);
    let scale = clamp(log2(max(sigma, CHAIN_SIGMA) / CHAIN_SIGMA), 0.0, glossy.chain.y - 1.0);
    let whole = floor(scale);
    let level = whole + (exp2(2.0 * (scale - whole)) - 1.0) / 3.0;
    // Gradients that select `level`: software rasterisers take one level per 2x2 quad from
    // gradients, where an explicit level costs a level per pixel (several times slower on
    // llvmpipe).
    let reach = exp2(level) / vec2<f32>(textureDimensions(chain_texture, 0));
    // Past the chain's square the blurred screen is taken as nothing; the clamping sampler
    // would repeat the square's edge, which at coarse levels holds part of the screen.
    let in_chain = all(chain_uv >= vec2<f32>(0.0)) && all(chain_uv <= vec2<f32>(1.0));
    return select(vec4<f32>(0.0), textureSampleGrad(chain_texture, chain_sampler, chain_uv,
        vec2<f32>(reach.x, 0.0), vec2<f32>(0.0, reach.y)), in_chain);
}
