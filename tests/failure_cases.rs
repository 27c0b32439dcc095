//! Where each method fails, case by case, in two tables that `docs/failure-cases.md` holds:
//!
//! - **Corners**: where the reflected corners land, by the exact closed form (`geometric`, and
//!   `geometric-affine`, which places the same corners) and by the paper's printed equations
//!   (`geometric-paper`, solved numerically), against the exact corners computed in f64.
//! - **Pixels**: what every method draws on the GPU (the native software adapter) against the
//!   ground-truth ray tracer (`video_reflection::reference`), over the pixels where the floor
//!   shows the screen's reflection.
//!
//! Each outcome is asserted. The test regenerates the document with `UPDATE_FAILURE_TABLE=1`
//! (`make failure-table`) and otherwise checks that it is current.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use glam::{Vec2, Vec3};
use video_reflection::bench::exact_corners_px;
use video_reflection::geometry::{
    paper_reflection_point, paper_reflection_polygon, reflection_polygon, ReflectionPolygon,
};
use video_reflection::headless::render_to_rgba;
use video_reflection::reference::{ReferenceScene, VideoFrame};
use video_reflection::{metrics, test_pattern, Method, Renderer, Scene};

const SIZE: (u32, u32) = (1280, 720);
/// Corners closer than this to the exact ones count as correct.
const CORRECT_PX: f64 = 0.5;

#[derive(Debug, Clone, PartialEq)]
enum Outcome {
    /// Within half a pixel of the exact reflection (largest corner error given).
    Correct(f64),
    /// The part of the reflection that exists is drawn, the rest cut away, as it should be.
    Clipped(&'static str),
    /// A reflection drawn in the wrong place: the largest corner error, in pixels.
    Degraded(f64),
    /// No reflection drawn, rightly: there is none to see.
    Declines(String),
    /// The input is refused with an error naming the problem.
    Refused(String),
    /// A reflection drawn where there is none, or none where there is one.
    Wrong(String),
}

impl Outcome {
    fn kind(&self) -> &'static str {
        match self {
            Outcome::Correct(_) | Outcome::Clipped(_) => "correct",
            Outcome::Degraded(_) => "degraded",
            Outcome::Declines(_) => "declines",
            Outcome::Refused(_) => "refused",
            Outcome::Wrong(_) => "wrong",
        }
    }

    fn cell(&self) -> String {
        match self {
            Outcome::Correct(px) => format!("correct ({})", px_text(*px)),
            Outcome::Clipped(to) => format!("correct: clipped to {to}"),
            Outcome::Degraded(px) => format!("degraded: off by {}", px_text(*px)),
            Outcome::Declines(why) => format!("declines: {why}"),
            Outcome::Refused(why) => format!("refused: {why}"),
            Outcome::Wrong(why) => format!("wrong: {why}"),
        }
    }
}

fn px_text(px: f64) -> String {
    if px < 0.01 {
        "< 0.01 px".into()
    } else {
        format!("{px:.2} px")
    }
}

fn by_error(px: f64) -> Outcome {
    if px < CORRECT_PX {
        Outcome::Correct(px)
    } else {
        Outcome::Degraded(px)
    }
}

/// What the exact answer reflects.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Truth {
    /// All four corners, beyond the near plane.
    Whole,
    /// All four corners, but behind the eye or nearer to it than the near plane: nothing is
    /// visible.
    TooNear,
    /// All four corners, but some off the floor's rectangle: only part is on the floor.
    PartlyOffFloor,
    /// All four corners, but beyond one edge of the floor's rectangle: nothing is on the floor.
    OffFloor,
    /// Only the part of the screen above the floor.
    Part,
    /// Nothing: the eye is on or behind the mirror, or the screen is.
    Nothing,
}

fn truth(scene: &Scene) -> Truth {
    let floor = scene.floor_rect().unwrap();
    let plane = floor.plane();
    let above = scene
        .screen
        .corners
        .iter()
        .filter(|&&c| plane.signed_distance(c) > 0.0)
        .count();
    if plane.signed_distance(scene.camera.eye) <= 0.0 || above == 0 {
        return Truth::Nothing;
    }
    if above < 4 {
        return Truth::Part;
    }
    // The exact reflection points, in f64.
    let (b, n) = (plane.point().as_dvec3(), plane.normal().as_dvec3());
    let eye = scene.camera.eye.as_dvec3();
    let points = scene.screen.corners.map(|c| {
        let p = c.as_dvec3();
        let mirrored = p - 2.0 * (p - b).dot(n) * n;
        let t = (b - eye).dot(n) / (mirrored - eye).dot(n);
        eye + t * (mirrored - eye)
    });
    let forward = (scene.camera.look_at.as_dvec3() - eye).normalize();
    if points
        .iter()
        .all(|r| (r - eye).dot(forward) < f64::from(scene.camera.near))
    {
        return Truth::TooNear;
    }
    let half = floor.half_size().as_dvec2();
    let local = points.map(|r| floor.local(r.as_vec3()).as_dvec2());
    let beyond = |axis: glam::DVec2, limit: f64| local.iter().all(|l| l.dot(axis) > limit);
    if beyond(glam::DVec2::X, half.x)
        || beyond(glam::DVec2::NEG_X, half.x)
        || beyond(glam::DVec2::Y, half.y)
        || beyond(glam::DVec2::NEG_Y, half.y)
    {
        return Truth::OffFloor;
    }
    if local.iter().any(|l| l.abs().cmpgt(half).any()) {
        return Truth::PartlyOffFloor;
    }
    Truth::Whole
}

const TOO_NEAR: &str = "the reflection lies behind the eye or nearer than the near plane";

fn closed_form(scene: &Scene) -> Outcome {
    if let Err(e) = scene.validate() {
        return Outcome::Refused(e.to_string());
    }
    let floor = scene.floor_rect().unwrap();
    let polygon = reflection_polygon(&floor, scene.camera.eye, &scene.screen.corners);
    let finite = polygon
        .iter()
        .flat_map(|p| &p.vertices)
        .all(|v| v.position.is_finite() && v.projective_uv.is_finite());
    assert!(finite, "NaN or infinity in the polygon");
    let on_floor = |p: &ReflectionPolygon| {
        p.vertices.iter().all(|v| {
            let local = floor.local(v.position).abs();
            floor.plane().signed_distance(v.position).abs() < 1e-3
                && local.cmple(floor.half_size() + 1e-3).all()
                && v.uv().is_finite()
        })
    };
    let truth = truth(scene);
    match (truth, polygon) {
        (Truth::Whole | Truth::PartlyOffFloor, Some(p)) => {
            let size = Vec2::new(SIZE.0 as f32, SIZE.1 as f32);
            let placed = scene
                .reflection_corners_px(size)
                .expect("the corners exist");
            let exact = exact_corners_px(scene, SIZE);
            let error = exact
                .iter()
                .zip(placed)
                .map(|(e, p)| e.distance(p.as_dvec2()))
                .fold(0.0, f64::max);
            match by_error(error) {
                Outcome::Correct(_) if truth == Truth::PartlyOffFloor && on_floor(&p) => {
                    Outcome::Clipped("the floor's bounds")
                }
                outcome => outcome,
            }
        }
        (Truth::TooNear, _) => Outcome::Declines(format!("{TOO_NEAR}; the GPU clips it")),
        (Truth::OffFloor, None) => Outcome::Declines("the reflection lies off the floor".into()),
        (Truth::Part, Some(p)) if on_floor(&p) => Outcome::Clipped("the part above the floor"),
        (Truth::Part, Some(_)) => Outcome::Wrong("polygon off the floor".into()),
        (Truth::Whole | Truth::PartlyOffFloor | Truth::Part, None) => {
            Outcome::Wrong("draws nothing".into())
        }
        (Truth::Nothing | Truth::OffFloor, Some(_)) => {
            Outcome::Wrong("draws a reflection where there is none".into())
        }
        (Truth::Nothing, None) => Outcome::Declines("no reflection to see".into()),
    }
}

fn printed_equations(scene: &Scene) -> Outcome {
    if let Err(e) = scene.validate() {
        return Outcome::Refused(e.to_string());
    }
    let truth = truth(scene);
    if truth == Truth::TooNear {
        return Outcome::Declines(TOO_NEAR.into());
    }
    let floor = scene.floor_rect().unwrap();
    let (eye, up) = (scene.camera.eye, scene.camera.up());
    let points: Result<Vec<Vec3>, _> = scene
        .screen
        .corners
        .iter()
        .map(|&c| paper_reflection_point(floor.plane(), eye, up, c))
        .collect();
    match (truth, points) {
        (Truth::Whole | Truth::PartlyOffFloor, Ok(points)) => {
            let size = Vec2::new(SIZE.0 as f32, SIZE.1 as f32);
            let exact = exact_corners_px(scene, SIZE);
            let error = points
                .iter()
                .zip(exact)
                .map(|(&r, e)| match scene.camera.project_to_pixels(r, size) {
                    Some(p) => e.distance(p.as_dvec2()),
                    None => f64::INFINITY,
                })
                .fold(0.0, f64::max);
            if error.is_finite() {
                by_error(error)
            } else {
                Outcome::Wrong("places a corner behind the eye".into())
            }
        }
        (Truth::OffFloor, Ok(_)) => {
            match paper_reflection_polygon(&floor, eye, up, &scene.screen.corners) {
                Ok(None) => Outcome::Declines("the reflection lies off the floor".into()),
                _ => Outcome::Wrong("draws a reflection where there is none".into()),
            }
        }
        (Truth::Whole | Truth::PartlyOffFloor | Truth::OffFloor, Err(e)) => {
            Outcome::Wrong(format!("draws nothing ({e})"))
        }
        (Truth::Part, Err(e)) => {
            Outcome::Wrong(format!("draws nothing of the part above the floor ({e})"))
        }
        (Truth::Part, Ok(_)) => Outcome::Wrong("reflects the part below the floor too".into()),
        (Truth::Nothing, Ok(_)) => Outcome::Wrong("draws a reflection where there is none".into()),
        (Truth::Nothing, Err(e)) => Outcome::Declines(e.to_string()),
        (Truth::TooNear, _) => unreachable!("returned above"),
    }
}

// --- pixels ------------------------------------------------------------------------------

/// Small, so that the ray tracer (in a debug build) and FLIP stay quick.
const PIXEL_SIZE: (u32, u32) = (320, 180);
const PATTERN: (u32, u32) = (320, 180);
const PIXEL_METHODS: [Method; 4] = [
    Method::Stencil,
    Method::Geometric,
    Method::GeometricAffine,
    Method::GeometricPaper,
];
/// Mean FLIP over the reflected screen up to which a reflection counts as correct. The
/// stencil method, exact but for rasterisation and tessellated pillars, scores 0.003-0.03 here.
const CORRECT_FLIP: f64 = 0.05;
/// Fewer pixels than this showing the screen's reflection count as none to see.
const MIN_PIXELS: usize = 12;
/// A pixel counts as drawn wrongly when it is this much further (largest channel difference,
/// of 255) from the truth than the same pixel drawn with no reflection at all.
const WRONG_LEVEL: i32 = 24;
/// More pixels than this drawn wrongly outside the reflected screen is a failure on its own.
const MAX_WRONG_PIXELS: usize = 40;

#[derive(Debug, Clone, PartialEq)]
enum Drawn {
    /// Mean FLIP over the reflected screen within [`CORRECT_FLIP`], little drawn elsewhere.
    Correct(f64),
    /// A reflection, but with this mean FLIP over the reflected screen and this many pixels
    /// drawn wrongly outside it.
    Degraded(f64, usize),
    /// No reflection of the screen drawn; `true` when there is none to see.
    Declines(bool),
    /// Pixels drawn where the truth has no reflection of the screen.
    Wrong(usize),
    Refused(String),
}

impl Drawn {
    fn kind(&self) -> &'static str {
        match self {
            Drawn::Correct(_) => "correct",
            Drawn::Degraded(..) => "degraded",
            Drawn::Declines(_) => "declines",
            Drawn::Wrong(_) => "wrong",
            Drawn::Refused(_) => "refused",
        }
    }

    fn cell(&self) -> String {
        match self {
            Drawn::Correct(flip) => format!("correct (FLIP {flip:.3})"),
            Drawn::Degraded(flip, 0) => format!("degraded (FLIP {flip:.3})"),
            Drawn::Degraded(flip, wrong) => {
                format!("degraded (FLIP {flip:.3}; {wrong} px wrong outside it)")
            }
            Drawn::Declines(true) => "declines: no reflection to see".into(),
            Drawn::Declines(false) => "declines: draws none of a visible reflection".into(),
            Drawn::Wrong(px) => format!("wrong: {px} px drawn where there is no reflection"),
            Drawn::Refused(_) => "refused (see above)".into(),
        }
    }
}

/// Largest channel difference of pixel `i`.
fn difference(a: &[u8], b: &[u8], i: usize) -> i32 {
    (0..3)
        .map(|c| (i32::from(a[4 * i + c]) - i32::from(b[4 * i + c])).abs())
        .max()
        .unwrap()
}

/// With `FAILURE_CASE_IMAGES=<folder>`, the images judged are written there as PNG.
fn save(stem: &str, what: &str, rgba: &[u8]) {
    let Some(folder) = std::env::var_os("FAILURE_CASE_IMAGES") else {
        return;
    };
    let folder = std::path::PathBuf::from(folder);
    std::fs::create_dir_all(&folder).unwrap();
    let file = std::fs::File::create(folder.join(format!("{stem}-{what}.png"))).unwrap();
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), PIXEL_SIZE.0, PIXEL_SIZE.1);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder
        .write_header()
        .unwrap()
        .write_image_data(rgba)
        .unwrap();
}

/// The images judged for one case: the truth, then [`PIXEL_METHODS`] in order.
type Images = Vec<Vec<u8>>;

/// What each of [`PIXEL_METHODS`] draws in `scene`, showing `video`, against the ray tracer,
/// and the images; `stem` names the images [`save`] writes.
fn drawn(
    renderer: &mut Renderer,
    video: &VideoFrame,
    scene: &Scene,
    traced: &Scene,
    stem: &str,
) -> ([Drawn; 4], Images) {
    if let Err(e) = renderer.set_scene(scene.clone()) {
        return (PIXEL_METHODS.map(|_| Drawn::Refused(e.to_string())), vec![]);
    }
    let reference = ReferenceScene::new(traced).unwrap();
    let truth = reference.render(PIXEL_SIZE, video);
    let reflection = reference.regions(PIXEL_SIZE).reflection;
    renderer.set_method(Method::None);
    let none = render_to_rgba(renderer, PIXEL_SIZE).unwrap();
    save(stem, "truth", &truth);
    save(stem, "none", &none);
    let mut images = Vec::with_capacity(1 + PIXEL_METHODS.len());
    let outcomes = PIXEL_METHODS.map(|method| {
        renderer.set_method(method);
        let image = render_to_rgba(renderer, PIXEL_SIZE).unwrap();
        save(stem, method.name(), &image);
        let outcome = judge(&image, &truth, &none, &reflection);
        images.push(image);
        outcome
    });
    images.insert(0, truth);
    (outcomes, images)
}

/// One method's `image` against the `truth`, with `none` (no reflection) as the baseline,
/// over the pixels where the floor shows the screen's reflection.
fn judge(image: &[u8], truth: &[u8], none: &[u8], reflection: &[bool]) -> Drawn {
    let reflected = reflection.iter().filter(|&&r| r).count();
    let pixels = 0..reflection.len();
    let wrong_outside = pixels
        .clone()
        .filter(|&i| !reflection[i])
        .filter(|&i| difference(image, truth, i) > difference(none, truth, i) + WRONG_LEVEL)
        .count();
    if reflected < MIN_PIXELS {
        return if wrong_outside > MAX_WRONG_PIXELS {
            Drawn::Wrong(wrong_outside)
        } else {
            Drawn::Declines(true)
        };
    }
    let changed: f64 = pixels
        .filter(|&i| reflection[i])
        .map(|i| f64::from(difference(image, none, i)))
        .sum::<f64>()
        / reflected as f64;
    if changed < 1.0 {
        return Drawn::Declines(false);
    }
    let flip = metrics::flip(truth, image, PIXEL_SIZE, reflection);
    if flip <= CORRECT_FLIP && wrong_outside <= MAX_WRONG_PIXELS {
        Drawn::Correct(flip)
    } else {
        Drawn::Degraded(flip, wrong_outside)
    }
}

/// The cases shown in `docs/failure-cases.png`, one row each.
const SHOWN: [&str; 6] = [
    "camera pitched 25° down",
    "camera pitched 10° down and rolled 20°",
    "vertical wall mirror",
    "screen crossing the floor",
    "an occluder between the screen and the floor",
    "screen parallel to the floor, facing it",
];

/// Rows of images at half size, side by side: an RGBA picture `width` wide.
#[derive(Default)]
struct Sheet {
    rgba: Vec<u8>,
    width: u32,
    rows: u32,
}

impl Sheet {
    fn add_row(&mut self, images: &[Vec<u8>]) {
        let (w, h) = (PIXEL_SIZE.0 / 2, PIXEL_SIZE.1 / 2);
        self.width = w * images.len() as u32;
        for y in 0..h {
            for image in images {
                for x in 0..w {
                    // A 2x2 box filter, on the sRGB values (good enough to look at).
                    for c in 0..4 {
                        let at = |dx: u32, dy: u32| {
                            u32::from(
                                image
                                    [(4 * ((2 * y + dy) * PIXEL_SIZE.0 + 2 * x + dx) + c) as usize],
                            )
                        };
                        let sum = at(0, 0) + at(1, 0) + at(0, 1) + at(1, 1);
                        self.rgba.push(((sum + 2) / 4) as u8);
                    }
                }
            }
        }
        self.rows += 1;
    }

    fn write_png(&self, path: &std::path::Path) {
        let file = std::fs::File::create(path).unwrap();
        let height = self.rows * PIXEL_SIZE.1 / 2;
        let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), self.width, height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Best);
        encoder
            .write_header()
            .unwrap()
            .write_image_data(&self.rgba)
            .unwrap();
    }
}

// --- the cases ---------------------------------------------------------------------------

struct Case {
    name: &'static str,
    scene: Scene,
    /// Expected kinds of the corner outcomes: closed form, printed equations.
    corners: [&'static str; 2],
    /// Expected kinds of the pixel outcomes, in the order of [`PIXEL_METHODS`].
    pixels: [&'static str; 4],
    /// The scene the ray tracer traces instead, where it shows the same image with less
    /// rounding.
    traced: Option<Scene>,
}

fn case(
    name: &'static str,
    scene: Scene,
    corners: [&'static str; 2],
    pixels: [&'static str; 4],
) -> Case {
    Case {
        name,
        scene,
        corners,
        pixels,
        traced: None,
    }
}

/// The default room without its pillars and bench, so that only the case's own geometry
/// is judged; the occluder cases put objects back.
fn bare(eye: [f32; 3], look_at: [f32; 3]) -> Scene {
    let mut scene = Scene::default();
    scene.pillars.clear();
    scene.benches.clear();
    scene.camera.eye = Vec3::from(eye);
    scene.camera.look_at = Vec3::from(look_at);
    scene
}

/// The paper's view (b) of the screen and its reflection, pitched `degrees` (down when
/// negative) and rolled `roll` degrees.
fn view(pitch: f32, roll: f32) -> Scene {
    let mut scene = bare(
        [0.0, 2.0, 6.0],
        [0.0, 2.0 + 10.0 * pitch.to_radians().tan(), -4.0],
    );
    scene.camera.roll_deg = roll;
    scene
}

fn shifted_screen(dy: f32) -> Scene {
    let mut scene = bare([0.0, 2.0, 6.0], [0.0, 0.5, -4.0]);
    scene.screen.corners.iter_mut().for_each(|c| c.y += dy);
    scene
}

/// The screen lying flat at height 3 above the middle of the room, its front facing down
/// (towards the floor) or up.
fn flat_screen(facing_down: bool) -> Scene {
    let mut scene = view(-15.0, 0.0);
    let (near, far) = (-1.2, -4.8);
    let (front, back) = if facing_down {
        (near, far)
    } else {
        (far, near)
    };
    // The front is (bottom-left - top-left) x (top-right - top-left).
    scene.screen.corners = [
        Vec3::new(-3.2, 3.0, front),
        Vec3::new(3.2, 3.0, front),
        Vec3::new(3.2, 3.0, back),
        Vec3::new(-3.2, 3.0, back),
    ];
    scene
}

fn cases() -> Vec<Case> {
    use std::f32::consts::FRAC_PI_6;
    let room = Scene::default().room.depth;
    // Level, so that grazing is not confused with pitch.
    let grazing = |fraction: f32| bare([0.0, fraction * room, 6.0], [0.0, fraction * room, -6.0]);
    // Falling towards the screen, so that the eye and the screen both stay on its front; it
    // mirrors the screen steeply downwards, so the camera looks down at it.
    let mut ramp = bare([0.0, 4.0, 3.0], [0.0, 1.2, 2.0]);
    ramp.floor.normal = Vec3::new(0.0, FRAC_PI_6.cos(), -FRAC_PI_6.sin());
    let mut wall_mirror = bare([0.0, 1.6, 4.0], [6.0, 2.0, -3.0]);
    wall_mirror.floor.point = Vec3::new(5.99, 3.0, 0.0);
    wall_mirror.floor.normal = Vec3::NEG_X;
    wall_mirror.floor.size = Vec2::new(14.0, 6.0);
    // The floor's front half only: the reflection reaches beyond its far edge, or lies
    // wholly beyond it.
    let mut part_off = view(-10.0, 0.0);
    part_off.floor.point.z = 3.5;
    part_off.floor.size.y = 7.0;
    let mut all_off = view(-10.0, 0.0);
    all_off.floor.point.z = 4.75;
    all_off.floor.size.y = 4.5;
    // Looking away from the screen; looking down steeply near the wall, so that the screen
    // is behind the eye's plane but its mirror image below the floor is in front.
    let behind = bare([0.0, 2.0, 0.0], [0.0, 1.0, 6.0]);
    let screen_behind = bare([0.0, 2.0, -5.0], [0.0, 0.0, -5.5]);
    // Low and level with a deep near plane: the nearer part of the reflection is cut.
    let mut near_cut = bare([0.0, 0.1, 6.0], [0.0, 0.1, -6.0]);
    near_cut.camera.near = 0.6;
    // Close to the screen, looking down at its reflection, with a deep near plane: the top of
    // the screen is behind the eye, and the near plane cuts through the screen.
    let mut screen_cut = bare([0.0, 3.0, -5.0], [0.0, 0.0, -6.5]);
    screen_cut.camera.near = 0.9;
    // A bench between the screen and the floor: its mirror image hides part of the screen's.
    let mut occluder_above = view(-10.0, 0.0);
    occluder_above.benches = Scene::default().benches;
    occluder_above.benches[0].center = Vec3::new(0.0, 0.0, -6.4);
    occluder_above.benches[0].size = Vec3::new(3.0, 1.6, 0.8);
    // A bench standing on the reflection, between it and the eye.
    let mut occluder_on = view(-10.0, 0.0);
    occluder_on.benches = Scene::default().benches;
    occluder_on.benches[0].center = Vec3::new(0.0, 0.0, -2.5);
    occluder_on.benches[0].size = Vec3::new(2.4, 0.3, 0.4);
    // Inside a pillar of the default room.
    let mut inside = view(-10.0, 0.0);
    inside.pillars = Scene::default().pillars;
    inside.camera.eye = Vec3::new(-4.5, 2.0, 1.0);
    // The room's walls stay at the origin, beyond the far plane; the tracer (single precision
    // too) traces the same scene moved back to the origin, with walls as far away.
    let mut far = view(-10.0, 0.0);
    let offset = Vec3::new(1e5, 0.0, 1e5);
    let shift = |scene: &mut Scene, by: Vec3| {
        scene.floor.point += by;
        scene.screen.corners.iter_mut().for_each(|c| *c += by);
        scene.camera.eye += by;
        scene.camera.look_at += by;
    };
    shift(&mut far, offset);
    // Moved back, exactly (differences of nearby floats), the numbers as rounded out there.
    let mut near_origin = far.clone();
    shift(&mut near_origin, -offset);
    near_origin.room.width = 1e4;
    near_origin.room.depth = 1e4;
    let mut tiny = view(-10.0, 0.0);
    let centre = tiny.screen.corners.iter().sum::<Vec3>() / 4.0;
    tiny.screen
        .corners
        .iter_mut()
        .for_each(|c| *c = centre + (*c - centre) * (0.0016 / 6.4));
    let mut zero_area = view(-10.0, 0.0);
    zero_area.screen.corners = [centre; 4];
    let mut no_floor = view(-10.0, 0.0);
    no_floor.floor.normal = Vec3::ZERO;
    vec![
        case(
            "level camera over a horizontal floor",
            view(0.0, 0.0),
            ["correct", "correct"],
            ["correct", "correct", "degraded", "correct"],
        ),
        case(
            "camera pitched 10° down",
            view(-10.0, 0.0),
            ["correct", "degraded"],
            ["correct", "correct", "degraded", "degraded"],
        ),
        case(
            "camera pitched 25° down",
            view(-25.0, 0.0),
            ["correct", "degraded"],
            ["correct", "correct", "degraded", "degraded"],
        ),
        case(
            "camera pitched 10° up",
            view(10.0, 0.0),
            ["correct", "degraded"],
            ["correct", "correct", "degraded", "degraded"],
        ),
        case(
            "camera rolled 20°, level",
            view(0.0, 20.0),
            ["correct", "degraded"],
            ["correct", "correct", "degraded", "degraded"],
        ),
        case(
            "camera pitched 10° down and rolled 20°",
            view(-10.0, 20.0),
            ["correct", "degraded"],
            ["correct", "correct", "degraded", "degraded"],
        ),
        case(
            "30° ramp mirror",
            ramp,
            ["correct", "degraded"],
            ["correct", "correct", "degraded", "degraded"],
        ),
        case(
            "vertical wall mirror",
            wall_mirror,
            ["correct", "wrong"],
            ["correct", "correct", "degraded", "degraded"],
        ),
        case(
            "eye 1e-2 of the room above the floor, level",
            grazing(1e-2),
            ["correct", "correct"],
            ["correct", "correct", "degraded", "correct"],
        ),
        case(
            "eye 1e-4 of the room above the floor, level",
            grazing(1e-4),
            ["declines", "declines"],
            ["declines", "declines", "declines", "declines"],
        ),
        case(
            "eye 1e-6 of the room above the floor, level",
            grazing(1e-6),
            ["declines", "declines"],
            ["declines", "declines", "declines", "declines"],
        ),
        case(
            "eye on the floor plane: the floor seen edge-on",
            grazing(0.0),
            ["declines", "declines"],
            ["declines", "declines", "declines", "declines"],
        ),
        case(
            "eye below the floor",
            grazing(-0.05),
            ["declines", "declines"],
            ["declines", "declines", "declines", "declines"],
        ),
        case(
            "screen crossing the floor",
            shifted_screen(-2.4),
            ["correct", "wrong"],
            ["correct", "correct", "degraded", "declines"],
        ),
        case(
            "screen entirely below the floor",
            shifted_screen(-6.0),
            ["declines", "declines"],
            ["declines", "declines", "declines", "declines"],
        ),
        case(
            "reflection partly off the floor",
            part_off,
            ["correct", "degraded"],
            ["correct", "correct", "degraded", "degraded"],
        ),
        case(
            "reflection wholly off the floor",
            all_off,
            ["declines", "declines"],
            ["declines", "declines", "declines", "declines"],
        ),
        case(
            "screen and reflection behind the camera",
            behind,
            ["declines", "declines"],
            ["declines", "declines", "declines", "declines"],
        ),
        case(
            "screen behind the camera, its reflection in view",
            screen_behind,
            ["correct", "degraded"],
            ["correct", "correct", "degraded", "degraded"],
        ),
        case(
            "reflection crossing the near plane",
            near_cut,
            ["correct", "correct"],
            ["correct", "correct", "degraded", "correct"],
        ),
        case(
            "screen crossing the near plane",
            screen_cut,
            ["correct", "degraded"],
            ["correct", "correct", "degraded", "degraded"],
        ),
        case(
            "an occluder between the screen and the floor",
            occluder_above,
            ["correct", "degraded"],
            ["correct", "degraded", "degraded", "degraded"],
        ),
        case(
            "an occluder standing on the reflection",
            occluder_on,
            ["correct", "degraded"],
            ["correct", "degraded", "degraded", "degraded"],
        ),
        case(
            "screen parallel to the floor, facing it",
            flat_screen(true),
            ["correct", "degraded"],
            ["correct", "correct", "correct", "degraded"],
        ),
        case(
            "screen parallel to the floor, facing away",
            flat_screen(false),
            ["correct", "degraded"],
            ["declines", "declines", "declines", "declines"],
        ),
        case(
            "camera inside a pillar",
            inside,
            ["correct", "degraded"],
            ["correct", "correct", "degraded", "degraded"],
        ),
        Case {
            traced: Some(near_origin),
            ..case(
                "scene 1e5 units from the origin",
                far,
                ["degraded", "wrong"],
                ["correct", "correct", "degraded", "degraded"],
            )
        },
        case(
            "screen 1.6 mm wide, centred",
            tiny,
            ["correct", "correct"],
            ["declines", "declines", "declines", "declines"],
        ),
        case(
            "zero-area screen",
            zero_area,
            ["refused", "refused"],
            ["refused", "refused", "refused", "refused"],
        ),
        case(
            "floor with no normal",
            no_floor,
            ["refused", "refused"],
            ["refused", "refused", "refused", "refused"],
        ),
    ]
}

// --- the tables --------------------------------------------------------------------------

const INTRO: &str = "# Where the methods fail\n\n\
Generated by `make failure-table` (`tests/failure_cases.rs`, which also asserts every outcome).\n\
Every case is the room of the demo, without its pillars and bench unless the case needs them.\n\n";

const CORNERS_INTRO: &str = "## Corners\n\n\
The largest distance, at 1280x720, between a reflected corner as the method places it and the\n\
exact one computed in f64; correct means under half a pixel. `geometric-affine` places the same\n\
corners as `geometric`.\n\n\
| case | geometric (closed form) | geometric-paper (printed equations, U = view up) |\n|---|---|---|\n";

const PIXELS_INTRO: &str = "## Pixels\n\n\
Each method drawn on the native software adapter at 320x180 against the ground-truth ray tracer\n\
(`src/reference.rs`), over the pixels where the floor shows the screen's reflection (occluders\n\
ignored in choosing them, so a mirrored occluder counts against a method that cannot draw it).\n\
Correct: mean FLIP there at most 0.05 and at most 40 pixels elsewhere drawn wrongly (24/255\n\
further from the truth than with no reflection); declines: none of the reflection drawn (fewer\n\
than 12 pixels of it to see counts as none); wrong: a reflection drawn where the truth has\n\
none. The tracer works in single precision too: for the 1e5 row it traces the same scene moved\n\
back to the origin. The renderer works relative to the floor's centre (its render origin), so\n\
its 1e5 row is not the corners table's, which computes in world coordinates.\n\n\
| case | stencil | geometric | geometric-affine | geometric-paper |\n|---|---|---|---|---|\n";

const SHEET_INTRO: &str = "## Some of them, seen\n\n\
![truth, stencil, geometric, geometric-affine, geometric-paper](failure-cases.png)\n\n\
Columns: the ray tracer's truth, then stencil, geometric, geometric-affine and geometric-paper,\n\
at 160x90. Rows:\n\n";

fn tables() -> (String, Vec<String>, Sheet) {
    let pattern = test_pattern::frame_rgba(5, PATTERN.0, PATTERN.1);
    let video = VideoFrame {
        width: PATTERN.0,
        height: PATTERN.1,
        rgba: &pattern,
    };
    let mut renderer = common::renderer_showing(Scene::default(), PATTERN, &pattern);
    let (mut corners, mut pixels) = (String::from(CORNERS_INTRO), String::from(PIXELS_INTRO));
    let (mut mismatches, mut sheet) = (Vec::new(), Sheet::default());
    let mut check = |case: &str, method: &str, expected: &str, kind: &str, cell: &str| {
        if kind != expected {
            mismatches.push(format!("{case}, {method}: expected {expected}, got {cell}"));
        }
    };
    for (index, case) in cases().into_iter().enumerate() {
        let (closed, paper) = (closed_form(&case.scene), printed_equations(&case.scene));
        for (method, outcome, expected) in [
            ("geometric corners", &closed, case.corners[0]),
            ("geometric-paper corners", &paper, case.corners[1]),
        ] {
            check(case.name, method, expected, outcome.kind(), &outcome.cell());
        }
        corners += &format!("| {} | {} | {} |\n", case.name, closed.cell(), paper.cell());
        let traced = case.traced.as_ref().unwrap_or(&case.scene);
        let stem = format!("{index:02}");
        let (drawn, images) = drawn(&mut renderer, &video, &case.scene, traced, &stem);
        if SHOWN.contains(&case.name) {
            sheet.add_row(&images);
        }
        for ((method, outcome), expected) in PIXEL_METHODS.iter().zip(&drawn).zip(case.pixels) {
            check(
                case.name,
                method.name(),
                expected,
                outcome.kind(),
                &outcome.cell(),
            );
        }
        let cells: Vec<String> = drawn.iter().map(Drawn::cell).collect();
        pixels += &format!("| {} | {} |\n", case.name, cells.join(" | "));
    }
    let shown = SHOWN
        .iter()
        .enumerate()
        .map(|(i, name)| format!("{}. {name}\n", i + 1))
        .collect::<String>();
    (
        format!("{INTRO}{corners}\n{pixels}\n{SHEET_INTRO}{shown}"),
        mismatches,
        sheet,
    )
}

#[test]
fn every_case_has_its_stated_outcome_and_the_table_is_current() {
    let (table, mismatches, sheet) = tables();
    println!("{table}");
    assert!(
        mismatches.is_empty(),
        "outcomes differ:\n{}",
        mismatches.join("\n")
    );
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/failure-cases.md");
    if std::env::var_os("UPDATE_FAILURE_TABLE").is_some() {
        std::fs::write(&path, &table).unwrap();
        sheet.write_png(&path.with_extension("png"));
    } else {
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert_eq!(
            committed, table,
            "docs/failure-cases.md is stale: run `make failure-table`"
        );
    }
}
