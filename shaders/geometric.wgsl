// Lee & Lee's geometric reflection: the current video frame drawn on the floor polygon where
// the screen appears reflected, blended with the floor's reflectivity.

struct ReflectionIn {
    @location(0) position: vec3<f32>,
    // (t u, t v, t), affine on the floor: interpolate, then divide (exact texture mapping).
    @location(1) projective_uv: vec3<f32>,
}

struct ReflectionOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) projective_uv: vec3<f32>,
}

@vertex
fn vs_reflection(in: ReflectionIn) -> ReflectionOut {
    var out: ReflectionOut;
    out.clip = view.clip_from_world * vec4<f32>(in.position, 1.0);
    out.projective_uv = in.projective_uv;
    return out;
}

@fragment
fn fs_reflection(in: ReflectionOut) -> @location(0) vec4<f32> {
    let uv = in.projective_uv.xy / in.projective_uv.z;
    return vec4<f32>(video_colour(uv), view.floor_color.a);
}
