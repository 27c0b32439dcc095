// The scene as it is: lit solids, the unlit video screen, and the floor.

// Mirrors `MeshVertex` in src/scene/meshes.rs.
struct SolidIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) image: u32,
}

struct SolidOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) @interpolate(flat) image: u32,
}

@vertex
fn vs_solid(in: SolidIn) -> SolidOut {
    var out: SolidOut;
    out.clip = view.clip_from_world * vec4<f32>(in.position, 1.0);
    out.world = in.position;
    out.normal = in.normal;
    out.color = in.color;
    out.uv = in.uv;
    out.image = in.image;
    return out;
}

// The base colour (factor times image), lit.
fn shade_solid(in: SolidOut) -> vec4<f32> {
    return vec4<f32>(lit(in.color * base_colour(in.uv, in.image), in.normal), 1.0);
}

@fragment
fn fs_solid(in: SolidOut) -> @location(0) vec4<f32> {
    return shade_solid(in);
}

struct ScreenIn {
    @location(0) position: vec3<f32>,
    @location(1) uv: vec2<f32>,
}

struct ScreenOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) uv: vec2<f32>,
}

@vertex
fn vs_screen(in: ScreenIn) -> ScreenOut {
    var out: ScreenOut;
    out.clip = view.clip_from_world * vec4<f32>(in.position, 1.0);
    out.world = in.position;
    out.uv = in.uv;
    return out;
}

// Unlit: the screen shows the video's own colours.
fn shade_screen(in: ScreenOut) -> vec4<f32> {
    return vec4<f32>(video_colour(in.uv), 1.0);
}

@fragment
fn fs_screen(in: ScreenOut) -> @location(0) vec4<f32> {
    return shade_screen(in);
}

struct FloorOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
}

@vertex
fn vs_floor(@location(0) position: vec3<f32>) -> FloorOut {
    var out: FloorOut;
    out.clip = view.clip_from_world * vec4<f32>(position, 1.0);
    out.world = position;
    return out;
}

// Alpha is 1 - reflectivity: where a method blends the floor over a reflection, this is the
// floor's share. Opaque pipelines write colour only.
@fragment
fn fs_floor(in: FloorOut) -> @location(0) vec4<f32> {
    return vec4<f32>(lit(floor_albedo(in.world), view.floor_plane.xyz), 1.0 - view.floor_color.a);
}
