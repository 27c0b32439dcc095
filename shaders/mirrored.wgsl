// The mirrored scene, drawn by the stencil method (into the floor's pixels) and the texture
// method (into its reflection target): the scene's own vertex stages run with the mirrored
// view (clip_from_world * mirror_from_world), so `world` is still the unmirrored position;
// these fragment stages cut away whatever lies below the floor before it would be mirrored
// above.

@fragment
fn fs_solid_mirrored(in: SolidOut) -> @location(0) vec4<f32> {
    // Shaded (its image sampled) before the discard, in uniform control flow.
    let colour = shade_solid(in);
    if floor_distance(in.world) < 0.0 {
        discard;
    }
    return colour;
}

@fragment
fn fs_screen_mirrored(in: ScreenOut) -> @location(0) vec4<f32> {
    // Sample before the discard, in uniform control flow.
    let colour = shade_screen(in);
    if floor_distance(in.world) < 0.0 {
        discard;
    }
    return colour;
}

// Another mirror seen in the one whose mirrored view draws: one bounce, so its own lit tiles
// as `none` draws them, its normal and colour from its vertices (the view holds the
// reflecting mirror's).
struct MirrorSurfaceOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
}

@vertex
fn vs_mirror_surface(
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
) -> MirrorSurfaceOut {
    var out: MirrorSurfaceOut;
    out.clip = view.clip_from_world * vec4<f32>(position, 1.0);
    out.world = position;
    out.normal = normal;
    out.color = color;
    return out;
}

@fragment
fn fs_mirror_surface_mirrored(in: MirrorSurfaceOut) -> @location(0) vec4<f32> {
    if floor_distance(in.world) < 0.0 {
        discard;
    }
    return vec4<f32>(lit(tile_albedo(in.world, in.normal, in.color), in.normal), 1.0);
}

// For a rough floor (the texture method's glossy floor, texture_glossy.wgsl) the target's alpha
// holds how far each reflected point stands from where its ray meets the floor, the length
// its blur grows with. Logarithmic, 8 bits: about 1.6% steps from a centimetre to 64 m; the
// clear value 1 reads as far.
const FAR_DISTANCE: f32 = 64.0;

fn encode_reflected_distance(t: f32) -> f32 {
    return log2(1.0 + t) / log2(1.0 + FAR_DISTANCE);
}

fn decode_reflected_distance(a: f32) -> f32 {
    return exp2(a * log2(1.0 + FAR_DISTANCE)) - 1.0;
}

// The distance from `world` (above the floor) to the point where the ray from the eye to its
// mirror image crosses the floor: the image's distance from the eye times the share of it
// that lies beyond the floor.
fn reflected_distance(world: vec3<f32>) -> f32 {
    let n = view.floor_plane.xyz;
    let above = floor_distance(world);
    let image = world - 2.0 * above * n;
    let eye_above = max(floor_distance(view.eye.xyz), 1e-6);
    return length(image - view.eye.xyz) * above / (eye_above + above);
}

@fragment
fn fs_solid_mirrored_distance(in: SolidOut) -> @location(0) vec4<f32> {
    let colour = shade_solid(in);
    if floor_distance(in.world) < 0.0 {
        discard;
    }
    return vec4<f32>(colour.rgb, encode_reflected_distance(reflected_distance(in.world)));
}

@fragment
fn fs_screen_mirrored_distance(in: ScreenOut) -> @location(0) vec4<f32> {
    let colour = shade_screen(in);
    if floor_distance(in.world) < 0.0 {
        discard;
    }
    return vec4<f32>(colour.rgb, encode_reflected_distance(reflected_distance(in.world)));
}

@fragment
fn fs_mirror_surface_mirrored_distance(in: MirrorSurfaceOut) -> @location(0) vec4<f32> {
    if floor_distance(in.world) < 0.0 {
        discard;
    }
    let colour = lit(tile_albedo(in.world, in.normal, in.color), in.normal);
    return vec4<f32>(colour, encode_reflected_distance(reflected_distance(in.world)));
}
