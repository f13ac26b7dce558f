//! Rasterizing the triangles of one tile into a visibility buffer: edge
//! functions on fixed-point coordinates, the top-left fill rule, a z-buffer
//! of 1/w per sample, and per sample the id of the triangle it sees.
//!
//! With the vertices ordered so that the signed area A is positive, the
//! edge function of edge a → b at p is E(p) = (b_x − a_x)(p_y − a_y) −
//! (b_y − a_y)(p_x − a_x), positive inside. A sample exactly on an edge
//! belongs to the triangle only if the edge is a top edge (horizontal,
//! b_x > a_x) or a left edge (b_y < a_y): of two triangles sharing the
//! edge, exactly one draws it. Depth is the interpolated 1/w (affine on
//! the screen), the larger nearer, ties kept by the first drawn.
//! Attributes are interpolated afterwards, only at the samples that stay
//! visible ([`super::corners`]).

use super::setup::{SUBPIXEL, ScreenTriangle};

pub struct TileRaster {
    /// Samples per pixel.
    spp: usize,
    /// Where pixel p samples: p·256 + o for these offsets o, and their
    /// least and greatest x and y.
    offsets: Vec<(i64, i64)>,
    offset_box: SampleBox,
    width: u32,
    height: u32,
    /// Per sample: 1/w of the nearest triangle (0: none yet).
    depth: Vec<f32>,
    /// Per sample: the id of the nearest triangle ([`NONE`]: none).
    seen: Vec<u64>,
}

/// No triangle.
pub const NONE: u64 = u64::MAX;

/// The runs of equal ids along `ids` (a row of samples): each id and the
/// range it covers, in order.
pub fn runs(ids: &[u64]) -> impl Iterator<Item = (u64, std::ops::Range<usize>)> + '_ {
    let mut x = 0;
    std::iter::from_fn(move || {
        let id = *ids.get(x)?;
        let run = ids[x..].iter().take_while(|&&i| i == id).count();
        x += run;
        Some((id, x - run..x))
    })
}

/// The least and greatest offsets of the samples within a pixel, x then y
/// (in 1/256 pixel).
#[derive(Clone, Copy, Debug)]
pub struct SampleBox([[i64; 2]; 2]);

impl SampleBox {
    pub fn of(offsets: &[(i64, i64)]) -> Self {
        let range = |v: &dyn Fn(&(i64, i64)) -> i64| {
            let values = offsets.iter().map(v);
            [values.clone().min().unwrap(), values.max().unwrap()]
        };
        Self([range(&|o| o.0), range(&|o| o.1)])
    }

    /// The first and last pixel, in x and in y, of the pixels with a
    /// sample position in the bounding box of `t`: outside them no sample
    /// can be inside `t` (if first > last, none is).
    #[inline(always)]
    pub fn pixels(&self, t: &ScreenTriangle) -> [(i64, i64); 2] {
        let range = |v: [i32; 3], [o_min, o_max]: [i64; 2]| {
            let (lo, hi) = (
                v[0].min(v[1]).min(v[2]) as i64,
                v[0].max(v[1]).max(v[2]) as i64,
            );
            (
                (lo - o_max + SUBPIXEL - 1).div_euclid(SUBPIXEL),
                (hi - o_min).div_euclid(SUBPIXEL),
            )
        };
        [range(t.x, self.0[0]), range(t.y, self.0[1])]
    }
}

impl TileRaster {
    /// A tile of at most `side × side` pixels, each sampled at `offsets`
    /// (in 1/256 pixel).
    pub fn new(side: u32, offsets: &[(i64, i64)]) -> Self {
        let spp = offsets.len();
        let n = (side * side) as usize * spp;
        Self {
            spp,
            offsets: offsets.to_vec(),
            offset_box: SampleBox::of(offsets),
            width: side,
            height: side,
            depth: vec![0.0; n],
            seen: vec![NONE; n],
        }
    }

    /// Starts a tile of `width × height` pixels.
    pub fn clear(&mut self, width: u32, height: u32) {
        self.width = width;
        self.height = height;
        let n = (width * height) as usize * self.spp;
        self.depth[..n].fill(0.0);
        self.seen[..n].fill(NONE);
    }

    /// The depth (1/w, 0 where nothing was drawn) of every sample.
    pub fn depths(self) -> Vec<f32> {
        let n = (self.width * self.height) as usize * self.spp;
        let mut d = self.depth;
        d.truncate(n);
        d
    }

    /// The id of the triangle sample `s` of the tile sees (samples of a
    /// pixel are consecutive, pixels row by row), if any.
    #[inline]
    pub fn seen(&self, s: usize) -> Option<u64> {
        let id = self.seen[s];
        (id != NONE).then_some(id)
    }

    /// The ids of the triangles the samples `range` see ([`NONE`]: none).
    #[inline]
    pub fn ids(&self, range: std::ops::Range<usize>) -> &[u64] {
        &self.seen[range]
    }

    /// Draws triangle `t` under the id `id` into the tile whose top-left
    /// pixel is (x0, y0).
    pub fn draw(&mut self, t: &ScreenTriangle, id: u64, x0: i64, y0: i64) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2, checked above.
            return unsafe { self.draw_wide(t, id, x0, y0) };
        }
        self.draw_in(t, id, x0, y0)
    }

    /// [`TileRaster::draw`] compiled for AVX2: the depth test of a row in
    /// eight lanes (the same bits: no fused or approximate instructions).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn draw_wide(&mut self, t: &ScreenTriangle, id: u64, x0: i64, y0: i64) {
        self.draw_in(t, id, x0, y0)
    }

    #[inline(always)]
    fn draw_in(&mut self, t: &ScreenTriangle, id: u64, x0: i64, y0: i64) {
        let (x, y) = (t.x.map(|v| v as i64), t.y.map(|v| v as i64));
        // The pixels with a sample position inside the box, within the tile.
        let [px, py] = self.offset_box.pixels(t);
        let (px0, px1) = ((px.0 - x0).max(0), (px.1 - x0).min(self.width as i64 - 1));
        let (py0, py1) = ((py.0 - y0).max(0), (py.1 - y0).min(self.height as i64 - 1));
        if px0 > px1 || py0 > py1 {
            return;
        }
        let area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
        debug_assert!(area > 0);
        // The edge functions (a, b, c) = (−dy, dx, …) and the tie-breaking
        // bias: a top (dy = 0, dx > 0) or left (dy < 0) edge keeps its
        // samples, the others lose them.
        let e = t.edges().map(|[a, b, c]| {
            let top_left = (a == 0 && b > 0) || a > 0;
            (a, b, c, if top_left { 0 } else { -1 })
        });
        // 1/w = Σ_k E_k(p) (1/w_k) / A is affine on the screen, d_x p_x +
        // d_y p_y + d_c, in f64 (the inside test stays exact in integers).
        let inv_area = 1.0 / area as f64;
        let plane = |f: fn(&(i64, i64, i64, i64)) -> i64| {
            (0..3)
                .map(|k| f(&e[k]) as f64 * t.inv_w[k] as f64)
                .sum::<f64>()
                * inv_area
        };
        let (d_x, d_y, d_c) = (plane(|e| e.0), plane(|e| e.1), plane(|e| e.2));
        let step = e.map(|(a, ..)| a * SUBPIXEL);
        let width = (px1 - px0 + 1) as usize;
        for s in 0..self.spp {
            let (ox, oy) = self.offsets[s];
            for py in py0..=py1 {
                let (sx, sy) = ((x0 + px0) * SUBPIXEL + ox, (y0 + py) * SUBPIXEL + oy);
                // Biased edge values at the row's first sample: all ≥ 0 inside.
                let w = e.map(|(a, b, c, bias)| a * sx + b * sy + c + bias);
                let Some((first, last)) = span(w, step, width) else {
                    continue;
                };
                let row = (py as usize * self.width as usize + px0 as usize) * self.spp + s;
                let depth0 = d_x * sx as f64 + d_y * sy as f64 + d_c;
                let depth_step = d_x * SUBPIXEL as f64;
                if self.spp == 1 {
                    self.test(id, row, 1, first, last, depth0, depth_step);
                } else {
                    self.test(id, row, self.spp, first, last, depth0, depth_step);
                }
            }
        }
    }

    /// The depth test of the samples `row + i·stride`, i ∈ [first, last],
    /// of depth depth0 + i·step.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn test(
        &mut self,
        id: u64,
        row: usize,
        stride: usize,
        first: usize,
        last: usize,
        depth0: f64,
        step: f64,
    ) {
        let start = depth0 + first as f64 * step;
        if stride == 1 {
            // Contiguous samples: without branches, so that it vectorizes,
            // and along the row in f32 (the row's start is exact to f32).
            let (start, step) = (start as f32, step as f32);
            let range = row + first..row + last + 1;
            let samples = self.depth[range.clone()]
                .iter_mut()
                .zip(&mut self.seen[range]);
            for (k, (d, s)) in samples.enumerate() {
                let depth = start + k as i32 as f32 * step;
                let nearer = depth > *d;
                *d = if nearer { depth } else { *d };
                *s = if nearer { id } else { *s };
            }
            return;
        }
        for k in 0..=last - first {
            let slot = row + (first + k) * stride;
            let depth = (start + k as i32 as f64 * step) as f32;
            if depth > self.depth[slot] {
                self.depth[slot] = depth;
                self.seen[slot] = id;
            }
        }
    }
}

/// The pixels i ∈ [0, width) of a row where every edge value w_k + i·step_k
/// is ≥ 0, as the first and last i, found exactly in integers: no pixel
/// outside the triangle is visited.
#[inline(always)]
fn span(w: [i64; 3], step: [i64; 3], width: usize) -> Option<(usize, usize)> {
    if width <= 4 {
        // Few pixels (small triangles): test each, no division needed.
        let inside = |i: usize| (0..3).all(|k| w[k] + i as i64 * step[k] >= 0);
        let first = (0..width).find(|&i| inside(i))?;
        let last = (first..width).rev().find(|&i| inside(i))?;
        return Some((first, last));
    }
    let (mut first, mut last) = (0i64, width as i64 - 1);
    for k in 0..3 {
        let (w, s) = (w[k], step[k]);
        match s.signum() {
            0 if w < 0 => return None,
            0 => {}
            // w + i s ≥ 0 ⇔ i ≥ ⌈−w / s⌉.
            1 => first = first.max((-w).div_euclid(s) + ((-w).rem_euclid(s) != 0) as i64),
            // w + i s ≥ 0 ⇔ i ≤ ⌊w / −s⌋.
            _ => last = last.min(w.div_euclid(-s)),
        }
    }
    (first <= last).then_some((first as usize, last as usize))
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::raster::setup::{Projection, setup};
    use crate::scene::Camera;
    use crate::test_support::Rng;

    #[test]
    fn the_wide_and_the_baseline_instructions_draw_the_same_bits() {
        // `draw` runs the AVX2 build where the processor has it; it must
        // agree with the baseline build bit for bit, depths and ids, for
        // overlapping triangles of all sizes, with one and two samples.
        let cam = Camera::new(Vec3::ZERO, -Vec3::Z, Vec3::Y, 90.0, 64, 64).unwrap();
        let proj = Projection::new(&cam, 1e-3);
        let mut rng = Rng::new(3);
        let (mut tris, mut table) = (Vec::new(), Vec::new());
        for id in 0..400 {
            let centre = rng.vec3(-1.0, 1.0) - 3.0 * Vec3::Z;
            let size = if id % 4 == 0 { 1.0 } else { 0.1 };
            let p = [0; 3].map(|_| centre + size * rng.vec3(-1.0, 1.0));
            let clip = p.map(|v| proj.clip(v));
            let vertices = clip.map(|c| proj.vertex(c));
            setup(&proj, vertices, || clip, id, false, &mut tris, &mut table);
        }
        assert!(tris.len() > 300);
        for offsets in [vec![(128, 128)], vec![(64, 64), (192, 192)]] {
            let mut wide = TileRaster::new(64, &offsets);
            let mut baseline = TileRaster::new(64, &offsets);
            wide.clear(64, 64);
            baseline.clear(64, 64);
            for (i, t) in tris.iter().enumerate() {
                wide.draw(t, i as u64, 0, 0);
                baseline.draw_in(t, i as u64, 0, 0);
            }
            let covered = wide.seen.iter().filter(|&&s| s != NONE).count();
            assert!(covered > 1000, "{covered} samples covered");
            assert_eq!(wide.seen, baseline.seen);
            let bits = |r: TileRaster| r.depths().iter().map(|d| d.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(wide), bits(baseline));
        }
    }
}
