// The mirrored occluders of `geometric-occluders`, drawn over the geometric reflection where
// the stencil marks it (see src/render/occluders.rs), each fragment's colour complete: the
// floor point the eye sees there, blended with the occluder in the proportions every method
// blends them.

// Drawn with the mirrored view, so `world` is the unmirrored point X, seen at the fragment
// through its mirror image X'. Below the floor it would be mirrored above it; beyond the
// screen's plane (seen from the eye's mirror image) the screen hides it: both are cut away,
// which leaves only what stands between the screen and the floor along the line of sight.
// The plane of the screen whose reflection this draw's occluders can hide: (n, -n.C), as
// `View::screen_plane` has the first screen's.
struct OccludedScreen {
    plane: vec4<f32>,
}

@group(2) @binding(0) var<uniform> occluded_screen: OccludedScreen;

struct OccluderOut {
    @location(0) colour: vec4<f32>,
    // This fragment's depth times that of the floor point it is seen in: below the floor's
    // depth, which the pass holds there, and in the order of the fragments' own depths.
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_solid_occluder(in: SolidOut) -> OccluderOut {
    // Shaded (its image sampled) before the discard, in uniform control flow.
    let solid_colour = shade_solid(in).rgb;
    let n = view.floor_plane.xyz;
    let eye = view.eye.xyz;
    let d_eye = floor_distance(eye);
    let d_world = floor_distance(in.world);
    let mirrored_eye = eye - 2.0 * d_eye * n;
    let screen_side = dot(occluded_screen.plane, vec4<f32>(mirrored_eye, 1.0));
    let side = dot(occluded_screen.plane, vec4<f32>(in.world, 1.0));
    if d_world < 0.0 || side * screen_side < 0.0 {
        discard;
    }
    // The eye's line to X' crosses the floor d(E) / (d(E) + d(X)) of the way along.
    let mirrored = in.world - 2.0 * d_world * n;
    let on_floor = eye + (mirrored - eye) * (d_eye / (d_eye + d_world));
    let floor_colour = lit(floor_albedo(on_floor), n);
    let colour = mix(floor_colour, solid_colour, view.floor_color.a);
    // The mirrored view leaves floor points where they are.
    let floor_clip = view.clip_from_world * vec4<f32>(on_floor, 1.0);
    let floor_depth = clamp(floor_clip.z / floor_clip.w, 0.0, 1.0);
    return OccluderOut(vec4<f32>(colour, 1.0), in.clip.z * floor_depth);
}
