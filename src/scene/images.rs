//! A scene's base colour images, as the renderer and the ground truth read them: every image
//! resampled to one square size, so that they are the layers of one texture array (one bind
//! group for all solids, whatever their material), layer 0 white for the untextured, each
//! with its mip levels. No GPU types: the renderer uploads what this makes, the lab's ray
//! tracer samples the same texels.

use glam::{Vec2, Vec3};

/// The largest side of a layer: a 1024 x 1024 image over a 4 m wall is a texel every 4 mm,
/// finer than a 1280-pixel view resolves from across the room.
pub const MAX_LAYER_SIDE: u32 = 1024;
/// The most bytes all layers' first levels may take together (the mips add a third): the
/// side is halved until they fit, so that a scene of many large images still loads on a
/// phone.
pub const MAX_LAYER_BYTES: usize = 64 << 20;
/// The most images a scene may draw: with the white layer, 256 layers, the least a WebGL2
/// device supports.
pub const MAX_IMAGES: usize = 255;

/// A decoded image: sRGB-encoded RGBA8, rows top first, tightly packed.
#[derive(Clone, PartialEq)]
pub struct Rgba8Image {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<u8>,
}

impl std::fmt::Debug for Rgba8Image {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Rgba8Image({}x{})", self.width, self.height)
    }
}

impl Rgba8Image {
    /// `None` unless `pixels` holds `width * height` RGBA texels and neither side is zero.
    pub fn new(width: u32, height: u32, pixels: Vec<u8>) -> Option<Self> {
        let needed = (width as usize)
            .checked_mul(height as usize)
            .and_then(|texels| texels.checked_mul(4));
        let fits = width > 0 && height > 0 && needed == Some(pixels.len());
        fits.then_some(Self {
            width,
            height,
            pixels,
        })
    }

    fn texel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = 4 * (y as usize * self.width as usize + x as usize);
        [
            self.pixels[i],
            self.pixels[i + 1],
            self.pixels[i + 2],
            self.pixels[i + 3],
        ]
    }
}

/// The layers of the base colour texture array: `side` x `side`, layer 0 white, layer
/// `i + 1` the scene's image `i`; `levels[l]` holds every layer's mip level `l`, layer
/// after layer.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseColourLayers {
    pub side: u32,
    pub layer_count: u32,
    pub levels: Vec<Vec<u8>>,
}

impl BaseColourLayers {
    /// The layers of `images` (at most [`MAX_IMAGES`]; the caller drops the rest).
    pub fn new(images: &[Rgba8Image]) -> Self {
        let images = &images[..images.len().min(MAX_IMAGES)];
        let layer_count = images.len() as u32 + 1;
        let largest = images
            .iter()
            .map(|i| i.width.max(i.height))
            .max()
            .unwrap_or(1);
        let mut side = largest.next_power_of_two().min(MAX_LAYER_SIDE);
        while side > 1 && layer_count as usize * (side * side) as usize * 4 > MAX_LAYER_BYTES {
            side /= 2;
        }
        let mut first = vec![255u8; 4 * (side * side) as usize];
        for image in images {
            first.extend(resample(image, side));
        }
        let mut levels = vec![first];
        let mut level_side = side;
        while level_side > 1 {
            let next = halve(levels.last().expect("level 0"), level_side, layer_count);
            levels.push(next);
            level_side /= 2;
        }
        Self {
            side,
            layer_count,
            levels,
        }
    }

    /// Linear RGB of `layer` at `uv` (glTF's: (0, 0) the image's top-left, repeating), from
    /// the first level filtered bilinearly: what the GPU samples where a texel covers at
    /// least a pixel.
    pub fn sample(&self, layer: u32, uv: Vec2) -> Vec3 {
        let side = self.side as usize;
        let layer_start = layer as usize * side * side * 4;
        let texel = |x: i64, y: i64| {
            let (x, y) = (x.rem_euclid(side as i64), y.rem_euclid(side as i64));
            let i = layer_start + 4 * (y as usize * side + x as usize);
            let t = &self.levels[0][i..i + 3];
            Vec3::new(
                srgb_to_linear(t[0]),
                srgb_to_linear(t[1]),
                srgb_to_linear(t[2]),
            )
        };
        // Repeating: only the fraction matters, and a large coordinate stays in range.
        let p = (uv - uv.floor()) * side as f32 - 0.5;
        let base = p.floor();
        let f = p - base;
        let (x, y) = (base.x as i64, base.y as i64);
        let top = texel(x, y).lerp(texel(x + 1, y), f.x);
        let bottom = texel(x, y + 1).lerp(texel(x + 1, y + 1), f.x);
        top.lerp(bottom, f.y)
    }
}

/// sRGB's decoding of one 8-bit value.
pub fn srgb_to_linear(value: u8) -> f32 {
    let c = f32::from(value) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// sRGB's encoding of a linear value, clamped to [0, 1], rounded to 8 bits.
pub fn linear_to_srgb(linear: f32) -> u8 {
    let c = linear.clamp(0.0, 1.0);
    let encoded = if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (encoded * 255.0).round() as u8
}

/// `image` at `side` x `side`: each texel the mean of the image's texels it covers where it
/// shrinks (no aliasing), the bilinear blend of the nearest four where it grows; in linear
/// light, as the GPU filters an sRGB texture.
fn resample(image: &Rgba8Image, side: u32) -> Vec<u8> {
    let table: Vec<f32> = (0..=255).map(srgb_to_linear).collect();
    let linear = |t: [u8; 4]| {
        [
            table[t[0] as usize],
            table[t[1] as usize],
            table[t[2] as usize],
            t[3] as f32 / 255.0,
        ]
    };
    let (w, h) = (image.width, image.height);
    let span = |target: u32, source: u32| {
        let scale = source as f32 / side as f32;
        let start = target as f32 * scale;
        (start, scale)
    };
    let mut out = Vec::with_capacity(4 * (side * side) as usize);
    for y in 0..side {
        let (y0, sy) = span(y, h);
        for x in 0..side {
            let (x0, sx) = span(x, w);
            let mut sum = [0.0f32; 4];
            let mut weight = 0.0;
            if sx > 1.0 || sy > 1.0 {
                let xs = x0 as u32..((x0 + sx).ceil() as u32).clamp(x0 as u32 + 1, w);
                let ys = y0 as u32..((y0 + sy).ceil() as u32).clamp(y0 as u32 + 1, h);
                for ty in ys {
                    for tx in xs.clone() {
                        let t = linear(image.texel(tx, ty));
                        for (s, v) in sum.iter_mut().zip(t) {
                            *s += v;
                        }
                        weight += 1.0;
                    }
                }
            } else {
                // The target texel's centre among the image's texel centres, repeating.
                let px = x0 + 0.5 * sx - 0.5;
                let py = y0 + 0.5 * sy - 0.5;
                let (bx, by) = (px.floor(), py.floor());
                let (fx, fy) = (px - bx, py - by);
                let wrap = |v: f32, n: u32| (v as i64).rem_euclid(n as i64) as u32;
                for (dx, dy, k) in [
                    (0.0, 0.0, (1.0 - fx) * (1.0 - fy)),
                    (1.0, 0.0, fx * (1.0 - fy)),
                    (0.0, 1.0, (1.0 - fx) * fy),
                    (1.0, 1.0, fx * fy),
                ] {
                    let t = linear(image.texel(wrap(bx + dx, w), wrap(by + dy, h)));
                    for (s, v) in sum.iter_mut().zip(t) {
                        *s += k * v;
                    }
                }
                weight = 1.0;
            }
            let [r, g, b, a] = sum.map(|s| s / weight);
            out.extend([
                linear_to_srgb(r),
                linear_to_srgb(g),
                linear_to_srgb(b),
                (a * 255.0 + 0.5) as u8,
            ]);
        }
    }
    out
}

/// The next mip level of every layer of `level` (`side` x `side`): each texel the mean of
/// four, in linear light.
fn halve(level: &[u8], side: u32, layers: u32) -> Vec<u8> {
    let table: Vec<f32> = (0..=255).map(srgb_to_linear).collect();
    let (side, half) = (side as usize, (side / 2) as usize);
    let mut out = Vec::with_capacity(4 * half * half * layers as usize);
    for layer in level.chunks_exact(4 * side * side) {
        for y in 0..half {
            for x in 0..half {
                let mut sum = [0.0f32; 4];
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let i = 4 * ((2 * y + dy) * side + 2 * x + dx);
                    for c in 0..3 {
                        sum[c] += table[layer[i + c] as usize];
                    }
                    sum[3] += layer[i + 3] as f32;
                }
                out.extend([
                    linear_to_srgb(sum[0] / 4.0),
                    linear_to_srgb(sum[1] / 4.0),
                    linear_to_srgb(sum[2] / 4.0),
                    (sum[3] / 4.0 + 0.5) as u8,
                ]);
            }
        }
    }
    out
}
