// `geometric` on a rough floor, the screen as a textured area light: per fragment, the GGX
// lobe's share over the screen by linearly transformed cosines (Heitz, Dupuy, Hill and
// Neubelt 2016) in closed form, and the video's colour under the lobe's footprint on the
// screen as eight lookups in the prefiltered chain: sharp where the screen meets the floor,
// wide far from it, from the geometry alone. src/glossy/ltc.rs does the
// same on the CPU and says where the fit comes from; glossy_screen.wgsl holds the uniforms,
// the chain and the vertex stage.

// The last viewing angle of the fit's columns (src/glossy/ltc.rs's MAX_ANGLE), radians.
const LTC_MAX_ANGLE: f32 = 1.55;
const LTC_COLUMNS: f32 = 32.0;

// The lobe's weight on the screen's plane as two Gaussians of Laplace's sigma there: for a
// cosine seen square-on, w is 1 / (1 + r^2)^2 (Laplace's sigma 1/2), whose radial quartiles
// and 90% point two Gaussians of 1.1 and 3.2 times that sigma, 55% and 45%, meet within
// 0.025; scaled by 0.9, the best of 0.8 to 1.2 against the truth in tests/glossy.rs's cases
// (FLIP 0.041 / 0.056 / 0.027 at roughness 0.15 / 0.3 / 0.5, against 0.051 / 0.057 / 0.028 at
// 1). With one Gaussian the best was 0.066 / 0.090 / 0.030. With the tail moved to the form
// factor's point (`ltc_estimate`) 0.039 / 0.051 / 0.027, and 0.9 still the best of 0.8, 0.9
// and 1 (0.044 / 0.055 / 0.032 and 0.053 / 0.060 / 0.028).
const FOOTPRINT_CORE: f32 = 0.99;
const FOOTPRINT_TAIL: f32 = 2.88;
const FOOTPRINT_CORE_SHARE: f32 = 0.55;

// One edge's term of Lambert's formula between unit directions: the normal of their great
// circle times the angle between them, by atan2 (acos of the dot loses its digits on short
// edges in f32).
fn ltc_edge(a: vec3<f32>, b: vec3<f32>) -> vec3<f32> {
    let normal = cross(a, b);
    let s = length(normal);
    if s < 1e-7 {
        return normal;
    }
    return normal * (atan2(s, dot(a, b)) / s);
}

// The part of the edge from `a` to `b` above the horizon, as Lambert's term, and where it
// crosses the horizon (`c`): a quad clipped to z >= 0 is its edges' parts above it and one
// edge along the horizon, from where the quad goes under to where it comes back.
struct ClippedEdge {
    term: vec3<f32>,
    crossing: vec3<f32>,
}

fn ltc_clipped_edge(a: vec3<f32>, b: vec3<f32>) -> ClippedEdge {
    let crossing = a + (b - a) * (a.z / (a.z - b.z + select(0.0, 1e-12, a.z == b.z)));
    let start = select(crossing, a, a.z >= 0.0);
    let end = select(crossing, b, b.z >= 0.0);
    var edge: ClippedEdge;
    edge.crossing = crossing;
    edge.term = select(vec3<f32>(0.0), ltc_edge(normalize(start), normalize(end)),
        a.z >= 0.0 || b.z >= 0.0);
    return edge;
}

// The vector form factor of the quad `q0 q1 q2 q3` (directions from the shading point in the
// cosine's space, any length) clipped to the horizon z >= 0: its z is the cosine's share over
// the quad, signed by the quad's winding; its direction, where the quad's light comes from.
// Without arrays or loops: software rasterisers run every lane through both sides of a branch
// and keep a dynamically indexed array in memory.
fn ltc_quad(q0: vec3<f32>, q1: vec3<f32>, q2: vec3<f32>, q3: vec3<f32>) -> vec3<f32> {
    let e0 = ltc_clipped_edge(q0, q1);
    let e1 = ltc_clipped_edge(q1, q2);
    let e2 = ltc_clipped_edge(q2, q3);
    let e3 = ltc_clipped_edge(q3, q0);
    // Where the quad goes under the horizon (an edge from above to below) and where it comes
    // back; a convex quad does each at most once.
    var under = vec3<f32>(0.0);
    var back = vec3<f32>(0.0);
    under = select(under, e0.crossing, q0.z >= 0.0 && q1.z < 0.0);
    under = select(under, e1.crossing, q1.z >= 0.0 && q2.z < 0.0);
    under = select(under, e2.crossing, q2.z >= 0.0 && q3.z < 0.0);
    under = select(under, e3.crossing, q3.z >= 0.0 && q0.z < 0.0);
    back = select(back, e0.crossing, q0.z < 0.0 && q1.z >= 0.0);
    back = select(back, e1.crossing, q1.z < 0.0 && q2.z >= 0.0);
    back = select(back, e2.crossing, q2.z < 0.0 && q3.z >= 0.0);
    back = select(back, e3.crossing, q3.z < 0.0 && q0.z >= 0.0);
    let clipped = min(min(q0.z, q1.z), min(q2.z, q3.z)) < 0.0
        && max(max(q0.z, q1.z), max(q2.z, q3.z)) >= 0.0;
    let horizon = select(vec3<f32>(0.0), ltc_edge(normalize(under), normalize(back)), clipped);
    return (e0.term + e1.term + e2.term + e3.term + horizon) / 6.2831853;
}

// The reflection of the screen in the rough floor at `world`, premultiplied: rgb the video
// there times the share W of the light the lobe brings from the screen, a W. Blended
// `src + dst (1 - src.a)`: floor (1 - W) + W video_blurred.
fn ltc_estimate(world: vec3<f32>) -> vec4<f32> {
    // Only the screen's lit side shows.
    if dot(view.screen_plane, vec4<f32>(world, 1.0)) <= 0.0 {
        return vec4<f32>(0.0);
    }
    // The plane of incidence's frame: z the floor's normal, the eye towards +x.
    let n = view.floor_plane.xyz;
    let to_eye = normalize(view.eye.xyz - world);
    let cos_view = clamp(dot(n, to_eye), 0.0, 1.0);
    var x_axis = to_eye - n * cos_view;
    if dot(x_axis, x_axis) < 1e-8 {
        x_axis = cross(n, vec3<f32>(0.0, 0.0, 1.0));
        if dot(x_axis, x_axis) < 1e-8 {
            x_axis = cross(n, vec3<f32>(1.0, 0.0, 0.0));
        }
    }
    x_axis = normalize(x_axis);
    let y_axis = cross(n, x_axis);

    // The fit at this viewing angle, between two of the row's columns.
    let column = clamp(acos(cos_view) / LTC_MAX_ANGLE * (LTC_COLUMNS - 1.0), 0.0, LTC_COLUMNS - 1.0);
    let i = min(u32(column), u32(LTC_COLUMNS) - 2u);
    let t = column - f32(i);
    let m = mix(glossy.ltc_matrix[i], glossy.ltc_matrix[i + 1u], t);
    let reflectance = mix(glossy.ltc_reflectance[i / 4u][i % 4u],
        glossy.ltc_reflectance[(i + 1u) / 4u][(i + 1u) % 4u], t);
    // Columns: x, y, z of the inverse matrix (m00, m02, m20, m22 with m11 = 1).
    let inverse = mat3x3<f32>(vec3<f32>(m.x, 0.0, m.z), vec3<f32>(0.0, 1.0, 0.0),
        vec3<f32>(m.y, 0.0, m.w));
    let to_frame = transpose(mat3x3<f32>(x_axis, y_axis, n));
    let to_cosine = inverse * to_frame;

    let top_left = glossy.screen_origin.xyz - world;
    let across = to_cosine * glossy.screen_across.xyz;
    let down = to_cosine * glossy.screen_down.xyz;
    let p0 = to_cosine * top_left;
    let form = ltc_quad(p0, p0 + across, p0 + across + down, p0 + down);
    let share = abs(form.z);
    if share <= 0.0 {
        return vec4<f32>(0.0);
    }

    // The texture term: in the cosine's space the lobe weighs a point x of the screen's plane
    // by its cosine over the square of its distance, times the solid angle per area:
    // `w(x) = (x.z) d / |x|^4`, d the plane's distance. The colour is the screen's average
    // under that weight: taken as a Gaussian about w's peak with w's curvature there
    // (Laplace's approximation), looked up in the chain, whose coverage the share replaces.
    let normal = cross(across, down);
    let area2 = dot(normal, normal);
    let signed_distance = dot(normal, p0) * inverseSqrt(area2);
    let towards_plane = normal * (inverseSqrt(area2) * sign(signed_distance));
    let d = abs(signed_distance);
    let zm = towards_plane.z;
    let in_plane = vec3<f32>(0.0, 0.0, 1.0) - zm * towards_plane;
    let q = length(in_plane);
    // The peak: d m + s z_p / |z_p|, s = d |z_p| / (sqrt(3 + zm^2) + 2 zm), from w's gradient.
    let offset = in_plane * (d / (sqrt(3.0 + zm * zm) + 2.0 * zm));
    let peak = towards_plane * d + offset;
    let s2 = dot(offset, offset);
    let r2 = d * d + s2;
    let lit = dot(peak, vec3<f32>(0.0, 0.0, 1.0));
    // The curvature of log w at the peak: across z_p 4 / r^2; along it
    // q^2 / (x.z)^2 + 4 / r^2 - 8 s^2 / r^4. Their inverses are the variances.
    var along = normalize(across);
    if q > 1e-4 {
        along = in_plane / q;
    }
    let side = cross(towards_plane, along);
    let curvature_along = q * q / max(lit * lit, 1e-12) + 4.0 / r2 - 8.0 * s2 / (r2 * r2);
    let sigma_along = inverseSqrt(max(curvature_along, 1e-12));
    let sigma_side = 0.5 * sqrt(r2);
    let w = peak - p0;
    let uv = vec2<f32>(dot(cross(w, down), normal), dot(cross(across, w), normal)) / area2;
    let grad_u = cross(down, normal) / area2;
    let grad_v = cross(normal, across) / area2;
    // w has a cosine's heavy tails: as two Gaussians (see FOOTPRINT_CORE), the core about
    // w's peak, the tail about where the light the lobe takes from the screen comes from on
    // average, the form factor's direction met with the screen's plane: the tail is skewed
    // away from the peak, and the screen's edges cut it where they cut the lobe.
    let towards = form * sign(dot(form, towards_plane));
    let average = towards * (d / max(dot(towards, towards_plane), 1e-6)) - p0;
    let uv_average = vec2<f32>(dot(cross(average, down), normal),
        dot(cross(across, average), normal)) / area2;
    var sum = FOOTPRINT_CORE_SHARE * screen_footprint(uv, along * (FOOTPRINT_CORE * sigma_along),
        side * (FOOTPRINT_CORE * sigma_side), grad_u, grad_v, false)
        + (1.0 - FOOTPRINT_CORE_SHARE) * screen_footprint(uv_average, along * (FOOTPRINT_TAIL * sigma_along),
        side * (FOOTPRINT_TAIL * sigma_side), grad_u, grad_v, true);
    if sum.a < 1e-3 {
        sum = screen_blurred(clamp(uv, vec2<f32>(0.0), vec2<f32>(1.0)), 0.0);
    }
    // The chain holds the screen premultiplied by its coverage; the share is the coverage,
    // exactly: the colour alone is wanted here.
    let colour = sum.rgb / max(sum.a, 4.0 / 255.0);
    let weight = reflectance * share;
    return vec4<f32>(weight * colour, weight);
}

// The video's colour under a Gaussian about `uv` whose axes in the screen's plane are
// `axis_1` and `axis_2` (their lengths the sigmas), `grad_u` and `grad_v` the gradients of the
// screen's u and v in that plane. In texels the Gaussian is an ellipse: looked up as
// ggx.wgsl's `footprint_taps`.
fn screen_footprint(uv: vec2<f32>, axis_1: vec3<f32>, axis_2: vec3<f32>, grad_u: vec3<f32>,
    grad_v: vec3<f32>, wide: bool) -> vec4<f32> {
    let texels = vec2<f32>(glossy.u_from_world.w, glossy.v_from_world.w);
    // The footprint's axes in texels: its covariance is A A^T.
    let a_u = vec2<f32>(dot(grad_u, axis_1), dot(grad_u, axis_2)) * texels.x;
    let a_v = vec2<f32>(dot(grad_v, axis_1), dot(grad_v, axis_2)) * texels.y;
    let taps = footprint_taps(a_u, a_v);
    let tap_sigma = taps.sigma;
    let offset = taps.step / texels;
    // Unrolled: a software rasteriser runs a loop lane by lane under a mask.
    if wide {
        return 0.25 * (chain_blurred(uv - 3.0 * offset, tap_sigma) + chain_blurred(uv - offset, tap_sigma)
            + chain_blurred(uv + offset, tap_sigma) + chain_blurred(uv + 3.0 * offset, tap_sigma));
    }
    return 0.25 * (screen_blurred(uv - 3.0 * offset, tap_sigma) + screen_blurred(uv - offset, tap_sigma)
        + screen_blurred(uv + offset, tap_sigma) + screen_blurred(uv + 3.0 * offset, tap_sigma));
}
