// The mirrored scene, drawn by the stencil method (into the floor's pixels) and the texture
// method (into its reflection target): the scene's own vertex stages run with the mirrored
// view (clip_from_world * mirror_from_world), so `world` is still the unmirrored position;
// these fragment stages cut away whatever lies below the floor before it would be mirrored
// above.

@fragment
fn fs_solid_mirrored(in: SolidOut) -> @location(0) vec4<f32> {
    if floor_distance(in.world) < 0.0 {
        discard;
    }
    return shade_solid(in);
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
