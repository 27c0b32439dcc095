// The GGX lobe of a rough floor, sampled the same way by every glossy method (and by the CPU
// truth, src/glossy.rs): a fixed Hammersley set of the normals the eye sees (Heitz 2018),
// each reflected into a direction and weighted F G2 / G1, with the solid angle it stands for.
// Needs common.wgsl (the floor's plane) before it.

// Smith's Lambda for GGX, a direction at cosine `mu` from the normal.
fn smith_lambda(alpha: f32, mu: f32) -> f32 {
    let mu2 = mu * mu;
    return 0.5 * (sqrt(1.0 + alpha * alpha * max(1.0 - mu2, 0.0) / mu2) - 1.0);
}

// A normal of the GGX distribution of `alpha` from those the eye along `v` (floor frame, z
// the normal) sees, `u` in the unit square: Heitz 2018, as src/glossy.rs draws it.
fn visible_normal(v: vec3<f32>, alpha: f32, u: vec2<f32>) -> vec3<f32> {
    let vh = normalize(vec3<f32>(alpha * v.x, alpha * v.y, v.z));
    let len2 = vh.x * vh.x + vh.y * vh.y;
    var t1 = vec3<f32>(1.0, 0.0, 0.0);
    if len2 > 0.0 {
        t1 = vec3<f32>(-vh.y, vh.x, 0.0) / sqrt(len2);
    }
    let t2 = cross(vh, t1);
    let r = sqrt(u.x);
    let phi = 6.2831853 * u.y;
    let p1 = r * cos(phi);
    let s = 0.5 * (1.0 + vh.z);
    let p2 = (1.0 - s) * sqrt(max(1.0 - p1 * p1, 0.0)) + s * r * sin(phi);
    let nh = p1 * t1 + p2 * t2 + sqrt(max(0.0, 1.0 - p1 * p1 - p2 * p2)) * vh;
    return normalize(vec3<f32>(alpha * nh.x, alpha * nh.y, max(nh.z, 0.0)));
}

// Van der Corput's radical inverse in base 2: `i`'s 32 bits mirrored about the binary point,
// the Hammersley set's second coordinate. The same value as `reverseBits(i) * 2^-32`, by
// shifts and masks: naga writes reverseBits as GLSL's bitfieldReverse, which GLSL ES 3.00
// (WebGL2) lacks, so the pipeline would not build there.
fn radical_inverse(i: u32) -> f32 {
    var b = (i << 16u) | (i >> 16u);
    b = ((b & 0x55555555u) << 1u) | ((b & 0xAAAAAAAAu) >> 1u);
    b = ((b & 0x33333333u) << 2u) | ((b & 0xCCCCCCCCu) >> 2u);
    b = ((b & 0x0F0F0F0Fu) << 4u) | ((b & 0xF0F0F0F0u) >> 4u);
    b = ((b & 0x00FF00FFu) << 8u) | ((b & 0xFF00FF00u) >> 8u);
    return f32(b) * 2.3283064e-10;
}

// How much larger than its share of the lobe's solid angle, as a length, each sample's blur
// is: enough that neighbouring samples' blurs overlap into one smooth image instead of
// copies of the screen.
const SAMPLE_BLUR: f32 = 0.5;

// The floor's frame at a point: two tangents and the normal, and the direction to the eye in
// that frame (z along the normal).
struct FloorFrame {
    tangent: vec3<f32>,
    bitangent: vec3<f32>,
    normal: vec3<f32>,
    to_eye: vec3<f32>,
}

fn floor_frame(world: vec3<f32>) -> FloorFrame {
    let n = view.floor_plane.xyz;
    let to_eye = normalize(view.eye.xyz - world);
    var tangent = cross(n, vec3<f32>(0.0, 0.0, 1.0));
    if dot(tangent, tangent) < 1e-6 {
        tangent = cross(n, vec3<f32>(1.0, 0.0, 0.0));
    }
    tangent = normalize(tangent);
    let bitangent = cross(n, tangent);
    var frame: FloorFrame;
    frame.tangent = tangent;
    frame.bitangent = bitangent;
    frame.normal = n;
    frame.to_eye = vec3<f32>(dot(to_eye, tangent), dot(to_eye, bitangent),
        max(dot(to_eye, n), 1e-4));
    return frame;
}

// One of the lobe's directions: where it goes (world), its weight F G2 / G1 (0 for one that
// would leave below the floor), and the solid angle it stands for, 1 / (count pdf).
struct LobeSample {
    direction: vec3<f32>,
    weight: f32,
    solid_angle: f32,
}

// Sample `i` of `count` of the lobe of `material` (x: GGX alpha; y: Schlick's F0, or negative
// for the constant reflectivity z) seen from the eye in `frame`. At alpha 0 every sample is
// the mirror direction with the reflectance as weight and no solid angle.
fn lobe_sample(frame: FloorFrame, i: u32, count: u32, material: vec4<f32>) -> LobeSample {
    let alpha = material.x;
    let v = frame.to_eye;
    let u = vec2<f32>((f32(i) + 0.5) / f32(count), radical_inverse(i));
    var h = vec3<f32>(0.0, 0.0, 1.0);
    if alpha > 0.0 {
        h = visible_normal(v, alpha, u);
    }
    let v_dot_h = dot(v, h);
    let l = 2.0 * v_dot_h * h - v;
    var sample: LobeSample;
    sample.direction = l.x * frame.tangent + l.y * frame.bitangent + l.z * frame.normal;
    sample.weight = 0.0;
    sample.solid_angle = 0.0;
    if l.z <= 0.0 {
        return sample;
    }
    var reflectance = material.z;
    if material.y >= 0.0 {
        reflectance = material.y + (1.0 - material.y) * pow(1.0 - clamp(v_dot_h, 0.0, 1.0), 5.0);
    }
    let lambda_v = smith_lambda(alpha, v.z);
    sample.weight = reflectance * (1.0 + lambda_v) / (1.0 + lambda_v + smith_lambda(alpha, l.z));
    if alpha > 0.0 {
        // pdf = G1(v) D(h) / (4 v.z) per solid angle of l.
        let alpha2 = alpha * alpha;
        let d = h.z * h.z * (alpha2 - 1.0) + 1.0;
        let distribution = alpha2 / (3.14159265 * d * d);
        sample.solid_angle = 4.0 * v.z * (1.0 + lambda_v) / (f32(count) * distribution);
    }
    return sample;
}

// The coarse estimate (src/render/coarse.rs): a rough floor's reflection computed first at a
// pixel per 4x4 block, read back where the lobe blurs it over many pixels. Under FULL_BELOW
// pixels of blur (the lobe's sigma across the plane of incidence, its narrow side, in pixels
// of the drawing) a fragment computes the whole estimate itself; over COARSE_ABOVE it reads
// the coarse one; between the two it mixes them. The coarse texels are 4 pixels apart:
// bilinear reconstruction widens a blur by a tent of variance 16/6 pixels^2, 1% of the width
// at 12 pixels. Chosen against the truth in tests/glossy.rs, which bounds the whole: at 3 and
// 8 the texture method's far edge (its contact-hardening test) widened by 2% and failed.
const FULL_BELOW: f32 = 4.0;
const COARSE_ABOVE: f32 = 12.0;

// How much of its estimate a fragment computes itself, from the blur there in pixels.
// `coarse` as src/render/coarse.rs's `coarse_uniform` writes it: z 0 turns the coarse
// estimate off, and every pixel computes its own.
fn full_share(blur_pixels: f32, coarse: vec4<f32>) -> f32 {
    if coarse.z == 0.0 {
        return 1.0;
    }
    return 1.0 - smoothstep(FULL_BELOW, COARSE_ABOVE, blur_pixels);
}

// The lobe's spread across the plane of incidence (radians, its interquartile sigma) at the
// viewing cosine `mu`: src/render/coarse.rs's `SPREAD_ACROSS`, checked there against the
// lobe table.
const SPREAD_ACROSS: f32 = 1.75;

fn lobe_spread_across(alpha: f32, mu: f32) -> f32 {
    return SPREAD_ACROSS * alpha * mu;
}

// A Gaussian footprint in texels as four taps along its long axis, each blurred by its short
// one: its covariance is A A^T with A's rows `a_u` and `a_v` (how its two axes move u and v,
// in texels). The taps stand at -3, -1, 1 and 3 steps of `step` about the centre: their spread
// adds 5 steps^2 to each tap's own variance. Taps narrower than a step would show as copies:
// widened then.
struct FootprintTaps {
    // One step, in texels.
    step: vec2<f32>,
    // Each tap's own sigma, in texels.
    sigma: f32,
}

fn footprint_taps(a_u: vec2<f32>, a_v: vec2<f32>) -> FootprintTaps {
    let cuu = dot(a_u, a_u);
    let cuv = dot(a_u, a_v);
    let cvv = dot(a_v, a_v);
    let mean = 0.5 * (cuu + cvv);
    let deviation = sqrt(0.25 * (cuu - cvv) * (cuu - cvv) + cuv * cuv);
    let long_variance = mean + deviation;
    let short_variance = max(mean - deviation, 0.0);
    var axis = vec2<f32>(1.0, 0.0);
    if abs(cuv) > 1e-12 {
        axis = normalize(vec2<f32>(long_variance - cvv, cuv));
    } else if cvv > cuu {
        axis = vec2<f32>(0.0, 1.0);
    }
    var tap_sigma = sqrt(short_variance);
    var step = sqrt(max(long_variance - short_variance, 0.0) / 5.0);
    if step > tap_sigma {
        tap_sigma = sqrt(0.5 * (short_variance + step * step));
        step = sqrt(max(long_variance - tap_sigma * tap_sigma, 0.0) / 5.0);
    }
    return FootprintTaps(axis * step, tap_sigma);
}

// One viewing angle's lobe (src/glossy.rs's `Lobe`) as its four quarters in the plane of
// incidence (`LobeQuarter`), one per component, and its albedo: a bin of the lobe table.
struct LobeBin {
    centre: vec4<f32>,
    spread_in_plane: vec4<f32>,
    spread_across: vec4<f32>,
    // x: the albedo.
    albedo: vec4<f32>,
}

// The lobe table's bins, `cos = (i + 0.5) / LOBE_BINS`.
const LOBE_BINS: f32 = 32.0;

// Where the viewing cosine `mu` falls in the lobe table: between bins `i` and `i + 1`, `t` of
// the way, as `LobeTable::at` takes it.
struct LobeBinsAt {
    i: u32,
    t: f32,
}

fn lobe_bins_at(mu: f32) -> LobeBinsAt {
    let x = clamp(mu * LOBE_BINS - 0.5, 0.0, LOBE_BINS - 1.0);
    let i = min(u32(x), u32(LOBE_BINS) - 2u);
    return LobeBinsAt(i, x - f32(i));
}

fn mix_lobe_bins(a: LobeBin, b: LobeBin, t: f32) -> LobeBin {
    return LobeBin(mix(a.centre, b.centre, t), mix(a.spread_in_plane, b.spread_in_plane, t),
        mix(a.spread_across, b.spread_across, t), mix(a.albedo, b.albedo, t));
}
