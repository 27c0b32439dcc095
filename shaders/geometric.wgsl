// Lee & Lee's geometric reflection: the current video frame drawn on the floor polygon where
// the screen appears reflected, mixed with the floor's own colour by its reflectivity.

struct ReflectionIn {
    @location(0) position: vec3<f32>,
    // (t u, t v, t), affine on the floor: interpolate, then divide (exact texture mapping).
    @location(1) projective_uv: vec3<f32>,
}

struct ReflectionOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) projective_uv: vec3<f32>,
    @location(1) world: vec3<f32>,
}

@vertex
fn vs_reflection(in: ReflectionIn) -> ReflectionOut {
    var out: ReflectionOut;
    out.clip = view.clip_from_world * vec4<f32>(in.position, 1.0);
    out.projective_uv = in.projective_uv;
    out.world = in.position;
    return out;
}

// The floor's own colour folded in: the polygon is the floor where it lies, drawn before the
// rest of the floor, which the stencil then keeps off these pixels. Each pixel is shaded once.
@fragment
fn fs_reflection_on_floor(in: ReflectionOut) -> @location(0) vec4<f32> {
    let uv = in.projective_uv.xy / in.projective_uv.z;
    let floor_colour = lit(floor_albedo(in.world), view.floor_plane.xyz);
    return vec4<f32>(mix(floor_colour, video_colour(uv), view.floor_color.a), 1.0);
}
