// Shared by every shader: the bind-group convention and the lighting model.
// Each module is this file followed by its own (see src/shaders.rs).

// Group 0: the view, one uniform block per pass (the real view, or the mirrored one).
// Mirrors `ViewUniforms` in src/render/mod.rs.
struct View {
    clip_from_world: mat4x4<f32>,
    eye: vec4<f32>,
    // xyz: unit vector towards the light; w: ambient fraction.
    light: vec4<f32>,
    // (n, -n.B): dot(floor_plane, vec4(x, 1.0)) is the signed distance to the floor.
    floor_plane: vec4<f32>,
    // rgb: linear albedo of the floor tiles; a: the floor's reflectivity.
    floor_color: vec4<f32>,
    // (n, -n.C): dot(screen_plane, vec4(x, 1.0)) is the signed distance to the first
    // screen's plane, positive in front of it (the glossy polygon's; it reflects one screen).
    screen_plane: vec4<f32>,
}

@group(0) @binding(0) var<uniform> view: View;

// Group 1: the textures any draw may read (src/render/video.rs): the current video frame,
// shared by the screen and its reflection, and the scene's base colour images, one layer
// each (layer 0 white, for the untextured).
@group(1) @binding(0) var video_texture: texture_2d<f32>;
@group(1) @binding(1) var video_sampler: sampler;
@group(1) @binding(2) var base_colour_images: texture_2d_array<f32>;
@group(1) @binding(3) var base_colour_sampler: sampler;

// albedo * (ambient + (1 - ambient) * max(n.l, 0))
fn lit(albedo: vec3<f32>, normal: vec3<f32>) -> vec3<f32> {
    let diffuse = max(dot(normalize(normal), view.light.xyz), 0.0);
    return albedo * (view.light.w + (1.0 - view.light.w) * diffuse);
}

fn floor_distance(world: vec3<f32>) -> f32 {
    return dot(view.floor_plane, vec4<f32>(world, 1.0));
}

// One-metre tiles of two shades of `colour`, by the two world axes nearest the plane of
// `normal` (x and z on a floor, y and z on a wall facing x).
fn tile_albedo(world: vec3<f32>, normal: vec3<f32>, colour: vec3<f32>) -> vec3<f32> {
    let n = abs(normal);
    var along = world.xz;
    if n.x >= n.y && n.x >= n.z {
        along = world.yz;
    } else if n.z > n.y {
        along = world.xy;
    }
    let tile = floor(along.x) + floor(along.y);
    let checker = tile - 2.0 * floor(tile * 0.5);
    return colour * (0.8 + 0.2 * checker);
}

// The tiles of the mirror the view holds.
fn floor_albedo(world: vec3<f32>) -> vec3<f32> {
    return tile_albedo(world, view.floor_plane.xyz, view.floor_color.rgb);
}

// Linear RGB of a base colour image; sampled in uniform control flow (before any discard).
fn base_colour(uv: vec2<f32>, layer: u32) -> vec3<f32> {
    return textureSample(base_colour_images, base_colour_sampler, uv, layer).rgb;
}

fn video_colour(uv: vec2<f32>) -> vec3<f32> {
    return textureSample(video_texture, video_sampler, uv).rgb;
}
