//! Image error metrics over a pixel mask: PSNR and SSIM (native and wasm), and NVIDIA FLIP
//! (native: the `nv-flip` crate wraps the reference C++ implementation). Images are sRGB
//! RGBA8, rows top first; the mask selects the pixels that count.

/// The mean absolute difference of the masked pixels' RGB channels, in sRGB levels (0-255):
/// the rendering tests' metric over a reflection. Panics on an empty mask, which would make
/// any bound pass.
pub fn mean_abs_difference(reference: &[u8], test: &[u8], mask: &[bool]) -> f64 {
    let (mut sum, mut count) = (0u64, 0u64);
    for ((a, b), _) in reference
        .chunks_exact(4)
        .zip(test.chunks_exact(4))
        .zip(mask)
        .filter(|(_, &m)| m)
    {
        sum += (0..3).map(|c| u64::from(a[c].abs_diff(b[c]))).sum::<u64>();
        count += 3;
    }
    assert!(count > 0, "the mask is empty");
    sum as f64 / count as f64
}

/// Peak signal-to-noise ratio over the masked pixels' RGB channels, in dB (infinite when equal).
pub fn psnr(reference: &[u8], test: &[u8], mask: &[bool]) -> f64 {
    let (mut sum, mut count) = (0.0f64, 0usize);
    for ((a, b), _) in reference
        .chunks_exact(4)
        .zip(test.chunks_exact(4))
        .zip(mask)
        .filter(|(_, &m)| m)
    {
        for c in 0..3 {
            let d = f64::from(a[c]) - f64::from(b[c]);
            sum += d * d;
        }
        count += 3;
    }
    if count == 0 || sum == 0.0 {
        return f64::INFINITY;
    }
    10.0 * (255.0f64 * 255.0 / (sum / count as f64)).log10()
}

fn luma(image: &[u8], (width, height): (u32, u32)) -> image_compare::prelude::GrayImage {
    let values = image
        .chunks_exact(4)
        .map(|p| {
            (0.2126 * f32::from(p[0]) + 0.7152 * f32::from(p[1]) + 0.0722 * f32::from(p[2])).round()
                as u8
        })
        .collect();
    image_compare::prelude::GrayImage::from_raw(width, height, values).expect("size matches")
}

/// Mean structural similarity (image-compare's windowed SSIM on luma) over the masked pixels:
/// 1 for identical images.
pub fn ssim(reference: &[u8], test: &[u8], size: (u32, u32), mask: &[bool]) -> f64 {
    let similarity = image_compare::gray_similarity_structure(
        &image_compare::Algorithm::MSSIMSimple,
        &luma(reference, size),
        &luma(test, size),
    )
    .expect("same size");
    // The per-pixel map, quantised to 1/255 and clamped to [0, 1] by image-compare.
    let map = similarity.image.to_color_map().into_luma8();
    let values: Vec<f64> = map
        .pixels()
        .zip(mask)
        .filter(|(_, &m)| m)
        .map(|(p, _)| f64::from(p[0]) / 255.0)
        .collect();
    if values.is_empty() {
        return 1.0;
    }
    values.iter().sum::<f64>() / values.len() as f64
}

/// FLIP's error per pixel (0 = identical, 1 = maximal), top row first, at FLIP's default
/// viewing condition (67 pixels per degree).
#[cfg(not(target_arch = "wasm32"))]
pub fn flip_map(reference: &[u8], test: &[u8], (width, height): (u32, u32)) -> Vec<f32> {
    let rgb = |image: &[u8]| -> Vec<u8> {
        image
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect()
    };
    nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(width, height, &rgb(reference)),
        nv_flip::FlipImageRgb8::with_data(width, height, &rgb(test)),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    )
    .to_vec()
}

/// Mean FLIP error (0 = identical, 1 = maximal) over the masked pixels, at FLIP's default
/// viewing condition (67 pixels per degree).
#[cfg(not(target_arch = "wasm32"))]
pub fn flip(reference: &[u8], test: &[u8], size: (u32, u32), mask: &[bool]) -> f64 {
    let values: Vec<f64> = flip_map(reference, test, size)
        .iter()
        .zip(mask)
        .filter(|(_, &m)| m)
        .map(|(&e, _)| f64::from(e))
        .collect();
    if values.is_empty() {
        return 0.0;
    }
    values.iter().sum::<f64>() / values.len() as f64
}

/// Mean FLIP error over the masked pixels of `test`, judged on their own: outside the mask
/// `test` is given `reference`'s pixels first. FLIP's spatial filters spread each pixel's
/// error over its neighbours, so [`flip`] over a region also scores the errors just outside
/// it (for `geometric`, the floor around the reflected screen, where it mirrors no walls).
#[cfg(not(target_arch = "wasm32"))]
pub fn flip_of_region(reference: &[u8], test: &[u8], size: (u32, u32), mask: &[bool]) -> f64 {
    let region_only: Vec<u8> = test
        .chunks_exact(4)
        .zip(reference.chunks_exact(4))
        .zip(mask)
        .flat_map(|((t, r), &inside)| if inside { t } else { r })
        .copied()
        .collect();
    flip(reference, &region_only, size, mask)
}

/// Each row's mean linear green (the sRGB decoded) over `image` (`size` pixels, RGBA), or
/// `None` for a row not wholly inside `mask`: the brightness profile down a thin vertical
/// slice of a picture, for [`edge_widths`].
pub fn row_profile(image: &[u8], (width, height): (u32, u32), mask: &[bool]) -> Vec<Option<f32>> {
    let width = width as usize;
    (0..height as usize)
        .map(|y| {
            let row = y * width..(y + 1) * width;
            mask[row.clone()].iter().all(|&inside| inside).then(|| {
                row.map(|i| crate::reference::srgb_to_linear(image[4 * i + 1]))
                    .sum::<f32>()
                    / width as f32
            })
        })
        .collect()
}

/// The 20%-80% widths, in rows, of the two edges of the bright band in `profile` (one value
/// per row, top first, `None` off the floor): the upper edge first (in the image: the
/// reflection of the screen's bottom, nearest the floor), then the lower.
pub fn edge_widths(profile: &[Option<f32>]) -> (f32, f32) {
    let peak = profile.iter().flatten().fold(0.0f32, |a, &b| a.max(b));
    // Where, walking the rows in `order`, the profile first rises through `level` (in rows,
    // interpolated between the two rows it lies between).
    let crossing = |order: &mut dyn Iterator<Item = usize>, level: f32| -> f32 {
        let mut previous: Option<(usize, f32)> = None;
        for row in order {
            let Some(value) = profile[row] else { continue };
            if value >= level * peak {
                return match previous {
                    Some((p, before)) => {
                        let t = (level * peak - before) / (value - before);
                        p as f32 + t * (row as f32 - p as f32)
                    }
                    None => row as f32,
                };
            }
            previous = Some((row, value));
        }
        panic!("the profile never reaches {level} of its peak");
    };
    let rows = profile.len();
    let upper = crossing(&mut (0..rows), 0.8) - crossing(&mut (0..rows), 0.2);
    let lower = crossing(&mut (0..rows).rev(), 0.2) - crossing(&mut (0..rows).rev(), 0.8);
    (upper, lower)
}

/// The pixels of `mask` (rows top first) at least `edge` pixels from any pixel outside it and
/// from the image's border: a square of side `2 edge + 1` around each lies inside it, where a
/// ray through a pixel centre and a rasterised edge cannot disagree.
pub fn eroded(mask: &[bool], (width, height): (u32, u32), edge: usize) -> Vec<bool> {
    let (w, h) = (width as usize, height as usize);
    (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            x >= edge
                && y >= edge
                && x + edge < w
                && y + edge < h
                && (y - edge..=y + edge).all(|yy| (x - edge..=x + edge).all(|xx| mask[yy * w + xx]))
        })
        .collect()
}
