//! A generated, animated test pattern that plays the role of the video natively and in tests:
//! deterministic, with its frame number encoded in the picture.
//!
//! Layout: a colour gradient whose hues drift with the frame number, a white grid every
//! eighth of the width and height (so a warped or misplaced reflection shows), and along the
//! top a band of [`FRAME_BITS`] cells, white for a 1 bit, black for a 0, most significant first.

/// Bits of the frame number shown in the top band.
pub const FRAME_BITS: u32 = 12;

/// Where the frame-number cells' centres are, as (u, v) texture coordinates.
pub fn frame_bit_centres() -> impl Iterator<Item = (f32, f32)> {
    (0..FRAME_BITS).map(|bit| ((bit as f32 + 0.5) / FRAME_BITS as f32, 1.0 / 32.0))
}

/// Frame `frame` as sRGB RGBA8, top row first.
pub fn frame_rgba(frame: u32, width: u32, height: u32) -> Vec<u8> {
    let mut pixels = Vec::with_capacity(4 * width as usize * height as usize);
    let drift = (frame % 256) as f32 / 256.0;
    for y in 0..height {
        let v = (y as f32 + 0.5) / height as f32;
        for x in 0..width {
            let u = (x as f32 + 0.5) / width as f32;
            let rgb = if v < 1.0 / 16.0 {
                let bit = ((u * FRAME_BITS as f32) as u32).min(FRAME_BITS - 1);
                let set = (frame >> (FRAME_BITS - 1 - bit)) & 1 == 1;
                if set {
                    [255, 255, 255]
                } else {
                    [0, 0, 0]
                }
            } else if on_grid(x, width) || on_grid(y, height) {
                [235, 235, 235]
            } else {
                let channel =
                    |t: f32| (255.0 * (0.5 + 0.45 * (std::f32::consts::TAU * t).sin())) as u8;
                [
                    channel(u + drift),
                    channel(v + 0.33 + drift),
                    channel(u * 0.5 + v * 0.5 + 0.66),
                ]
            };
            pixels.extend_from_slice(&[rgb[0], rgb[1], rgb[2], 255]);
        }
    }
    pixels
}

/// Grid lines two pixels wide (at least), every eighth of the extent.
fn on_grid(position: u32, extent: u32) -> bool {
    let cell = (extent / 8).max(1);
    let width = (extent / 160).max(2);
    position % cell < width
}

/// Reads the frame number back from sRGB samples at [`frame_bit_centres`].
pub fn decode_frame_number(samples: impl IntoIterator<Item = [u8; 3]>) -> u32 {
    samples.into_iter().fold(0, |number, [r, g, b]| {
        let bright = u32::from(r) + u32::from(g) + u32::from(b) > 3 * 128;
        (number << 1) | u32::from(bright)
    })
}
