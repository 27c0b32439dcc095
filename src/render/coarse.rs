//! A rough floor's reflection at a pixel per [`COARSE_SCALE`]² block, for the pixels where the
//! lobe blurs it over many pixels. Over most of a rough floor the estimate changes slowly
//! across the image, and computing it at every pixel is most of a frame's cost on a
//! rasteriser that pays per pixel. So both glossy methods first draw their estimate into a
//! target of their own at this scale (a pass with no depth, cleared to nothing), and the
//! frame's floor reads it back where the blur is wide and computes its own only where the blur
//! is narrow, near where things meet the floor. The shaders' side is `full_share` in
//! `shaders/ggx.wgsl`.

use super::pipeline::{texture_sampler_group, PipelineSpec};
use super::{begin_colour_pass, Frame, OwnedTarget};

/// The coarse pass draws a pixel per this many each way: a 16th of the lookups where it is
/// used.
pub(crate) const COARSE_SCALE: u32 = 4;

/// Premultiplied linear colour and the floor's share in alpha, as the estimate's passes write
/// it; 8-bit sRGB renders and filters on WebGPU and WebGL2 alike, and keeps the darks fine.
pub(crate) const COARSE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// The coarse target of one drawing size, and the bind group that reads it (a texture and a
/// sampler: the video's layout).
pub(crate) struct CoarseEstimate {
    target: OwnedTarget,
    bind_group: wgpu::BindGroup,
}

impl CoarseEstimate {
    /// `current` if it was made for `drawing`, else a new one in its place.
    pub fn fit<'a>(
        current: &'a mut Option<Self>,
        device: &wgpu::Device,
        drawing: (u32, u32),
        layout: &wgpu::BindGroupLayout,
        sampler: &wgpu::Sampler,
    ) -> &'a Self {
        let size = (
            drawing.0.div_ceil(COARSE_SCALE),
            drawing.1.div_ceil(COARSE_SCALE),
        );
        if current.as_ref().is_some_and(|c| c.target.size() == size) {
            return current.as_ref().expect("just checked");
        }
        // The old one first: on WebGPU its memory is freed when it is dropped (OwnedTarget).
        *current = None;
        let target = OwnedTarget::new(
            device,
            "coarse rough reflection",
            size,
            COARSE_FORMAT,
            wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let bind_group = texture_sampler_group(
            device,
            "coarse rough reflection",
            layout,
            target.view(),
            sampler,
        );
        current.insert(Self { target, bind_group })
    }

    /// The coarse pass, its target cleared to nothing, the real view and the video bound as
    /// in the frame's main pass (groups 0 and 1).
    pub fn begin_pass<'e>(
        &self,
        frame: &Frame<'_>,
        encoder: &'e mut wgpu::CommandEncoder,
        label: &str,
    ) -> wgpu::RenderPass<'e> {
        let mut pass = begin_colour_pass(
            encoder,
            label,
            self.target.view(),
            wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
        );
        pass.set_bind_group(0, frame.draw.real_view, &[]);
        pass.set_bind_group(1, frame.video.bind_group(), &[]);
        pass
    }

    /// Reads the estimate in the frame's pass (each glossy method's group 3).
    pub fn bind_group(&self) -> &wgpu::BindGroup {
        &self.bind_group
    }
}

/// `spec` (a method's glossy stage, its fragment entry the coarse one) as the coarse pass draws
/// it: the estimate written as it is, alpha (the floor's share) too, with no blending and no
/// depth, into [`COARSE_FORMAT`].
pub(crate) fn coarse_pipeline(
    device: &wgpu::Device,
    mut spec: PipelineSpec<'_>,
    layout: &wgpu::PipelineLayout,
) -> wgpu::RenderPipeline {
    spec.blend = None;
    spec.color_writes = wgpu::ColorWrites::ALL;
    spec.depth_attachment = false;
    spec.build(device, layout, COARSE_FORMAT)
}

/// What the shaders' `full_share` needs, as a uniform: xy, one over the drawing's size in
/// pixels (a fragment's position to its place in the coarse target); zw, drawing pixels per
/// coarse pixel each way (a coarse fragment's position to the drawing's), or 0 when the
/// coarse estimate is not used and every pixel computes its own.
pub(crate) fn coarse_uniform(drawing: (u32, u32), used: bool) -> [f32; 4] {
    let per_coarse = |pixels: u32| {
        if used {
            pixels as f32 / pixels.div_ceil(COARSE_SCALE) as f32
        } else {
            0.0
        }
    };
    [
        1.0 / drawing.0 as f32,
        1.0 / drawing.1 as f32,
        per_coarse(drawing.0),
        per_coarse(drawing.1),
    ]
}

/// The lobe's spread across the plane of incidence, which decides where the coarse estimate
/// is read, over GGX alpha and the viewing cosine: `SPREAD_ACROSS` in `shaders/ggx.wgsl`.
/// Within 5% of the lobe table's up to roughness 0.3 at viewing cosines from 0.3 (the
/// reflection's spread across is the facets' slope spread, doubled, foreshortened by the
/// viewing cosine); nearer grazing, and at roughness 0.5, the lobe is wider than this, where taking it narrower only has more pixels compute
/// their own estimate. Checked against the table below.
#[cfg(test)]
const SPREAD_ACROSS: f32 = 1.75;

#[cfg(test)]
mod tests {
    use super::SPREAD_ACROSS;
    use crate::glossy::{GlossyMaterial, LobeTable, LOBE_BINS};

    #[test]
    fn the_shaders_spread_across_follows_the_lobe_table_and_never_exceeds_it() {
        let shader = include_str!("../../shaders/ggx.wgsl");
        assert!(
            shader.contains(&format!("const SPREAD_ACROSS: f32 = {SPREAD_ACROSS};")),
            "ggx.wgsl's SPREAD_ACROSS is this one"
        );
        for roughness in [0.05, 0.15, 0.3, 0.5] {
            let material = GlossyMaterial {
                roughness,
                fresnel_f0: None,
            };
            let alpha = material.ggx().alpha;
            let table = LobeTable::new(&material, 1.0);
            for (i, lobe) in table.bins.iter().enumerate() {
                let mu = (i as f32 + 0.5) / LOBE_BINS as f32;
                let model = SPREAD_ACROSS * alpha * mu;
                assert!(
                    model <= 1.05 * lobe.spread_across,
                    "roughness {roughness}, cosine {mu}: {model} over the table's {}",
                    lobe.spread_across
                );
                if roughness <= 0.3 && mu >= 0.3 {
                    assert!(
                        model >= 0.95 * lobe.spread_across,
                        "roughness {roughness}, cosine {mu}: {model} under the table's {}",
                        lobe.spread_across
                    );
                }
            }
        }
    }
}
