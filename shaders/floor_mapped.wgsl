// `geometric-floor`: Lee & Lee's reflection evaluated in the floor's own fragment stage. The
// screen's reflected corners define where each floor point sees the screen: (t u, t v, t) is
// an affine function of the floor point (see ReflectionPolygon::projective_uv_map), so each
// floor pixel finds its video coordinate with three dot products and a division, and the
// floor is drawn once, with no polygon over it.

// Group 2: this frame's mapping. Mirrors `FloorMapping` in src/render/floor_mapped.rs.
struct FloorMapping {
    // The rows of the affine map from a floor point (x, 1) to (t u, t v, t).
    tu: vec4<f32>,
    tv: vec4<f32>,
    t: vec4<f32>,
    // (d0, du, dv, 0): the screen point at (u, v) lies d0 + u du + v dv above the floor.
    screen_height: vec4<f32>,
}

@group(2) @binding(0) var<uniform> mapping: FloorMapping;

@fragment
fn fs_floor_mapped(in: FloorOut) -> @location(0) vec4<f32> {
    let floor_colour = lit(floor_albedo(in.world), view.floor_plane.xyz);
    let p = vec4<f32>(in.world, 1.0);
    let q = vec3<f32>(dot(mapping.tu, p), dot(mapping.tv, p), dot(mapping.t, p));
    // Where no screen point is seen: t <= 0 (also the frames with no reflection at all, whose
    // map is zero), outside the screen, or on its part below the floor (which the polygon
    // methods clip away).
    if q.z <= 0.0 {
        return vec4<f32>(floor_colour, 1.0);
    }
    let uv = q.xy / q.z;
    let height = dot(mapping.screen_height.xyz, vec3<f32>(1.0, uv));
    if any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) || height < 0.0 {
        return vec4<f32>(floor_colour, 1.0);
    }
    // The video has one mip level: the explicit level is the same sample, allowed here, where
    // control flow depends on the pixel.
    let video = textureSampleLevel(video_texture, video_sampler, uv, 0.0).rgb;
    return vec4<f32>(mix(floor_colour, video, view.floor_color.a), 1.0);
}
