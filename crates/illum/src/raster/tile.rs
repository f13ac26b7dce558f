//! Rasterizing the triangles of one tile: edge functions on fixed-point
//! coordinates, the top-left fill rule, a z-buffer of 1/w per sample, and
//! per sample what the nearest triangle leaves ([`Paint`]): its id (a
//! visibility buffer, for Phong shading) or its colour (flat and Gouraud,
//! shaded as drawn). Small triangles' rows go eight pixels at a time with
//! the inside test in exact 32-bit lanes; large ones row by row, each
//! row's inside span found by exact integer division.
//!
//! With the vertices ordered so that the signed area A is positive, the
//! edge function of edge a → b at p is E(p) = (b_x − a_x)(p_y − a_y) −
//! (b_y − a_y)(p_x − a_x), positive inside. A sample exactly on an edge
//! belongs to the triangle only if the edge is a top edge (horizontal,
//! b_x > a_x) or a left edge (b_y < a_y): of two triangles sharing the
//! edge, exactly one draws it. Depth is the interpolated 1/w (affine on
//! the screen), the larger nearer, ties kept by the first drawn; a
//! triangle of a few samples that lies behind all of them is skipped
//! before it is set up (an early depth test). Phong's
//! attributes are interpolated afterwards, only at the samples that stay
//! visible ([`super::corners`]).

use super::corners::Planes;
use super::setup::{SUBPIXEL, ScreenTriangle};
use crate::lanes::{F8, I8, Lane, WIDTH as LANES};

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
    seen: Vec<TriangleId>,
    /// Per sample: the red, green and blue of the nearest triangle drawn
    /// with [`Paint::Colour`] (where the depth is not 0).
    colour: [Vec<f32>; 3],
}

/// The most samples a triangle's box may hold for the early depth test
/// ([`TileRaster::hidden`]), which reads each row's samples as one group
/// of [`LANES`]: a row of the box fits in it.
const EARLY_Z: usize = LANES;

/// The number under which a tile keeps a triangle.
pub type TriangleId = u32;

/// No triangle.
pub const NONE: TriangleId = TriangleId::MAX;

/// The runs of equal ids along `ids` (a row of samples): each id and the
/// range it covers, in order.
pub fn runs(ids: &[TriangleId]) -> impl Iterator<Item = (TriangleId, std::ops::Range<usize>)> + '_ {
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
        // Room for a group of eight samples from any sample on.
        let n = (side * side) as usize * spp + LANES;
        Self {
            spp,
            offsets: offsets.to_vec(),
            offset_box: SampleBox::of(offsets),
            width: side,
            height: side,
            depth: vec![0.0; n],
            seen: vec![NONE; n],
            colour: [0; 3].map(|_| vec![0.0; n]),
        }
    }

    /// Starts a tile of `width × height` pixels; its ids are kept (for
    /// [`Paint::Id`]) if `ids`, else only its depths and colours.
    pub fn clear(&mut self, width: u32, height: u32, ids: bool) {
        self.width = width;
        self.height = height;
        let n = (width * height) as usize * self.spp;
        self.depth[..n].fill(0.0);
        if ids {
            self.seen[..n].fill(NONE);
        }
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
    pub fn seen(&self, s: usize) -> Option<TriangleId> {
        let id = self.seen[s];
        (id != NONE).then_some(id)
    }

    /// The depths (0: nothing drawn) and the colours of the samples
    /// `range`.
    #[inline]
    pub fn colours(&self, range: std::ops::Range<usize>) -> (&[f32], [&[f32]; 3]) {
        let c = |k: usize| &self.colour[k][range.clone()];
        (&self.depth[range.clone()], [c(0), c(1), c(2)])
    }

    /// The ids of the triangles the samples `range` see ([`NONE`]: none).
    #[inline]
    pub fn ids(&self, range: std::ops::Range<usize>) -> &[TriangleId] {
        &self.seen[range]
    }

    /// Draws triangle `t` into the tile whose top-left pixel is (x0, y0):
    /// the samples it wins keep its depth and what `paint` says. Inlined
    /// where it is called, so that a triangle with no sample in the tile
    /// or behind all of its samples (most of a fine mesh) costs no call.
    #[inline(always)]
    pub fn draw(&mut self, t: &ScreenTriangle, paint: Paint, x0: i64, y0: i64) {
        let Some(pixels) = self.candidates(t, x0, y0) else {
            return;
        };
        self.draw_in(t, paint, pixels)
    }

    /// The pixels of the tile at (x0, y0) where `t` may win a sample: those
    /// with a sample position inside its box; none if there are none or
    /// if `t` is [`TileRaster::hidden`] there.
    #[inline(always)]
    fn candidates(&self, t: &ScreenTriangle, x0: i64, y0: i64) -> Option<Pixels> {
        let [px, py] = self.offset_box.pixels(t);
        let (px0, px1) = ((px.0 - x0).max(0), (px.1 - x0).min(self.width as i64 - 1));
        let (py0, py1) = ((py.0 - y0).max(0), (py.1 - y0).min(self.height as i64 - 1));
        let empty = px0 > px1 || py0 > py1;
        (!empty && !self.hidden(t, [px0, px1], [py0, py1])).then_some(Pixels {
            x: [px0, px1],
            y: [py0, py1],
            origin: [x0, y0],
        })
    }

    /// The drawing of `t` in its `pixels` of the tile (not inlined: the
    /// test in [`TileRaster::draw`] is, and rejects most triangles).
    #[inline(never)]
    fn draw_in(&mut self, t: &ScreenTriangle, paint: Paint, pixels: Pixels) {
        let Pixels {
            x: [px0, px1],
            y: [py0, py1],
            origin: [x0, y0],
        } = pixels;
        let (x, y) = (t.x.map(|v| v as i64), t.y.map(|v| v as i64));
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
        let mut brush = Brush {
            paint,
            planes: None,
        };
        if self.spp == 1 && width > 4 {
            let (ox, oy) = self.offsets[0];
            let origin = [(x0 + px0) * SUBPIXEL + ox, (y0 + py0) * SUBPIXEL + oy];
            let size = [width, (py1 - py0 + 1) as usize];
            let first = py0 as usize * self.width as usize + px0 as usize;
            if self.draw_lanes(&mut brush, &e, origin, size, first, [d_x, d_y, d_c]) {
                return;
            }
        }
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
                let depth = [depth0, d_x * SUBPIXEL as f64];
                let samples = Samples {
                    row,
                    stride: self.spp,
                    first,
                    last,
                    origin: [sx, sy],
                };
                if self.spp == 1 {
                    self.test(
                        &mut brush,
                        Samples {
                            stride: 1,
                            ..samples
                        },
                        depth,
                    );
                } else {
                    self.test(&mut brush, samples, depth);
                }
            }
        }
    }

    /// Whether every sample of the pixels [x0, x1] × [y0, y1] (at most
    /// [`EARLY_Z`] samples; false for more) already holds a surface nearer
    /// than any point of `t` can be: its 1/w, interpolated between the
    /// vertices', is at most the greatest of theirs, so that `t` would win
    /// no depth test there. The margin of 2⁻¹⁶ lies far above the rounding
    /// of the interpolation except on needle-thin triangles (an area of a
    /// few 1/256² pixel, whose f32 depth steps can err by more); there the
    /// test follows the exact depth. Most triangles of a fine mesh are
    /// that small, and without culling the far half of a closed mesh is
    /// drawn too.
    #[inline(always)]
    fn hidden(&self, t: &ScreenTriangle, [x0, x1]: [i64; 2], [y0, y1]: [i64; 2]) -> bool {
        let (w, h) = ((x1 - x0 + 1) as usize, (y1 - y0 + 1) as usize);
        if w * h * self.spp > EARLY_Z {
            return false;
        }
        // (The 1/w of a screen vertex is finite and positive: no NaN case.)
        let max = |a: f32, b: f32| if a > b { a } else { b };
        let near = max(max(t.inv_w[0], t.inv_w[1]), t.inv_w[2]);
        let bound = near + near * (1.0 / 65536.0);
        // Each row's samples as the first of eight read from its start (the
        // buffers have room for eight from any sample), without branches.
        let samples = w * self.spp;
        let mut hidden = true;
        for y in y0 as usize..y0 as usize + h {
            let row = (y * self.width as usize + x0 as usize) * self.spp;
            let depths: &[f32; LANES] = self.depth[row..row + LANES].try_into().unwrap();
            for (k, d) in depths.iter().enumerate() {
                hidden &= k >= samples || *d > bound;
            }
        }
        hidden
    }

    /// [`TileRaster::draw_in`] for one sample per pixel in the box of
    /// `size` pixels whose first sample is at `origin` (fixed point) and in
    /// the buffers at `first`: eight pixels of a row at a time, the inside
    /// test exact in 32-bit lanes (no division per row), if every biased
    /// edge value in the box fits in 32 bits; false (nothing drawn) if not.
    #[inline(always)]
    fn draw_lanes(
        &mut self,
        brush: &mut Brush,
        e: &[(i64, i64, i64, i64); 3],
        [sx0, sy0]: [i64; 2],
        [width, height]: [usize; 2],
        first: usize,
        [d_x, d_y, d_c]: [f64; 3],
    ) -> bool {
        let groups = width.div_ceil(LANES);
        let (span_x, span_y) = (((groups * LANES - 1) as i64), (height - 1) as i64);
        let mut w0 = [0i64; 3];
        for (w0, &(a, b, c, bias)) in w0.iter_mut().zip(e) {
            *w0 = a * sx0 + b * sy0 + c + bias;
            // E is affine: its extremes over the box (padded to whole
            // groups) are at the corners.
            let (dx, dy) = (a * SUBPIXEL * span_x, b * SUBPIXEL * span_y);
            let low = *w0 + dx.min(0) + dy.min(0);
            let high = *w0 + dx.max(0) + dy.max(0);
            if low < i32::MIN as i64 || high > i32::MAX as i64 {
                return false;
            }
        }
        // Lane k of group g is pixel 8g + k. The 32-bit sums wrap exactly
        // where i64 ones would (the true values fit, checked above).
        let step_x = e.map(|(a, ..)| (a * SUBPIXEL) as i32);
        let lane_x = step_x.map(|s| I8::from_fn(|k| (k as i32).wrapping_mul(s)));
        let group_x = step_x.map(|s| I8::splat(s.wrapping_mul(LANES as i32)));
        let lane = I8::from_fn(|k| k as i32);
        let in_box = |g: usize| lane.less_than(I8::splat((width - g * LANES) as i32));
        let depth_x = (d_x * SUBPIXEL as f64) as f32;
        let lane_f = F8::from_fn(|k| k as f32);
        let lane_depth = lane_f * F8::splat(depth_x);
        let row_len = self.width as usize;
        // The lanes of a row's first group, stepped from row to row (the
        // same wrapping 32-bit sums).
        let row_y = e.map(|(_, b, ..)| I8::splat((b * SUBPIXEL) as i32));
        let mut row_w = [0, 1, 2].map(|k| I8::splat(w0[k] as i32).wrapping_add(lane_x[k]));
        for j in 0..height {
            let sy = sy0 + j as i64 * SUBPIXEL;
            let mut w = row_w;
            for k in 0..3 {
                row_w[k] = row_w[k].wrapping_add(row_y[k]);
            }
            let depth_row = (d_x * sx0 as f64 + d_y * sy as f64 + d_c) as f32;
            let at = first + j * row_len;
            // The row's colour planes, once a sample needs them.
            let mut colour_row = None;
            for g in 0..groups {
                // Inside: no edge value negative (sign bit of the or clear).
                let inside = w[0].or(w[1]).or(w[2]).non_negative().and(in_box(g));
                for k in 0..3 {
                    w[k] = w[k].wrapping_add(group_x[k]);
                }
                if inside.none() {
                    continue;
                }
                let slot = at + g * LANES;
                let depth = F8::splat(depth_row + (g * LANES) as f32 * depth_x) + lane_depth;
                let stored: &mut [f32; LANES] =
                    (&mut self.depth[slot..slot + LANES]).try_into().unwrap();
                let old = F8(*stored);
                let nearer = I8(depth.gt(old)).and(inside);
                if nearer.none() {
                    continue;
                }
                *stored = F8::select(nearer.0, depth, old).0;
                match &mut brush.paint {
                    Paint::Id(id) => {
                        let seen: &mut [TriangleId; LANES] =
                            (&mut self.seen[slot..slot + LANES]).try_into().unwrap();
                        let old = I8::from_fn(|k| seen[k] as i32);
                        let ids = I8::select(nearer, I8::splat(*id as i32), old);
                        for (s, v) in seen.iter_mut().zip(ids.0) {
                            *s = v as TriangleId;
                        }
                    }
                    Paint::Colour(make) => {
                        let planes = brush.planes.get_or_insert_with(make);
                        let row = colour_row.get_or_insert_with(|| planes.row(sx0, sy));
                        let i = F8::splat((g * LANES) as f32) + lane_f;
                        let c = Planes::lanes(row, i);
                        for (plane, c) in self.colour.iter_mut().zip(c) {
                            let stored: &mut [f32; LANES] =
                                (&mut plane[slot..slot + LANES]).try_into().unwrap();
                            *stored = F8::select(nearer.0, c, F8(*stored)).0;
                        }
                    }
                }
            }
        }
        true
    }

    /// The depth test of `samples`, of depth depth0 + i·step at sample i.
    #[inline(always)]
    fn test(&mut self, brush: &mut Brush, samples: Samples, [depth0, step]: [f64; 2]) {
        let Samples {
            row,
            stride,
            first,
            last,
            origin: [sx, sy],
        } = samples;
        let start = depth0 + first as f64 * step;
        if let (1, Paint::Id(id)) = (stride, &brush.paint) {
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
                *s = if nearer { *id } else { *s };
            }
            return;
        }
        for k in 0..=last - first {
            let slot = row + (first + k) * stride;
            let depth = (start + k as i32 as f64 * step) as f32;
            if depth > self.depth[slot] {
                self.depth[slot] = depth;
                match &mut brush.paint {
                    Paint::Id(id) => self.seen[slot] = *id,
                    Paint::Colour(make) => {
                        let planes = brush.planes.get_or_insert_with(make);
                        let c = planes.at(sx + (first + k) as i64 * SUBPIXEL, sy);
                        for (plane, c) in self.colour.iter_mut().zip(c) {
                            plane[slot] = c;
                        }
                    }
                }
            }
        }
    }
}

/// What a triangle leaves in the samples where it is nearest, besides its
/// depth.
pub enum Paint<'p> {
    /// Its id (a visibility buffer, shaded afterwards).
    Id(TriangleId),
    /// Its colour (shaded as drawn), from the planes this makes the first
    /// time a sample needs them.
    Colour(&'p mut dyn FnMut() -> Planes),
}

/// A [`Paint`] and the planes it has made.
struct Brush<'p> {
    paint: Paint<'p>,
    planes: Option<Planes>,
}

/// The pixels [x0, x1] × [y0, y1] of a tile whose top-left pixel is at
/// `origin` on the screen, where a triangle may win samples.
#[derive(Clone, Copy)]
struct Pixels {
    x: [i64; 2],
    y: [i64; 2],
    origin: [i64; 2],
}

/// The samples `row + i·stride`, i ∈ [first, last], of a row whose sample
/// i = 0 is at `origin` (fixed point).
#[derive(Clone, Copy)]
struct Samples {
    row: usize,
    stride: usize,
    first: usize,
    last: usize,
    origin: [i64; 2],
}

/// The pixels i ∈ [0, width) of a row where every edge value w_k + i·step_k
/// is ≥ 0, as the first and last i, found exactly in integers: no pixel
/// outside the triangle is visited.
#[inline(always)]
fn span(w: [i64; 3], step: [i64; 3], width: usize) -> Option<(usize, usize)> {
    if width <= 4 {
        // Few pixels (small triangles): test each, no division needed,
        // without branches (inside: no edge value negative, the sign bit
        // of their or clear).
        let mut inside = 0u32;
        for i in 0..4 {
            let v = |k: usize| w[k] + i as i64 * step[k];
            let hit = (i < width) & ((v(0) | v(1) | v(2)) >= 0);
            inside |= (hit as u32) << i;
        }
        return (inside != 0).then(|| {
            let first = inside.trailing_zeros() as usize;
            (first, (31 - inside.leading_zeros()) as usize)
        });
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
    use super::*;
    use crate::test_support::Rng;

    #[test]
    fn the_early_depth_test_skips_only_triangles_behind_every_sample() {
        let mut r = TileRaster::new(64, &[(128, 128)]);
        r.clear(64, 64, true);
        let triangle = |x: [i32; 3], y: [i32; 3], inv_w: f32| ScreenTriangle {
            x,
            y,
            inv_w: [inv_w; 3],
            triangle: 0,
            weights: crate::raster::setup::IDENTITY,
        };
        // The whole tile at 1/w = 0.5 (w = 2).
        let wall = triangle([0, 32768, 0], [0, 0, 32768], 0.5);
        r.draw(&wall, Paint::Id(1), 0, 0);
        // A triangle of a few hundredths of a pixel around the centre of
        // pixel (10, 10), its box that one pixel.
        let speck = |inv_w| triangle([2600, 2800, 2600], [2600, 2600, 2800], inv_w);
        let s = 10 * 64 + 10;
        assert_eq!(r.offset_box.pixels(&speck(0.5))[0], (10, 10));
        // Farther than the wall: skipped, and it could win nothing.
        assert!(r.hidden(&speck(0.4), [10, 10], [10, 10]));
        assert!(r.hidden(&speck(0.49), [9, 11], [10, 11]));
        r.draw(&speck(0.4), Paint::Id(2), 0, 0);
        assert_eq!(r.seen(s), Some(1));
        // As near as the wall (a tie, which the first drawn keeps) or the
        // least bit nearer: drawn, and the nearer one wins its sample.
        for (inv_w, id, winner) in [(0.5, 3, 1), (0.5f32.next_up(), 4, 4)] {
            assert!(!r.hidden(&speck(inv_w), [10, 10], [10, 10]));
            r.draw(&speck(inv_w), Paint::Id(id), 0, 0);
            assert_eq!(r.seen(s), Some(winner), "1/w = {inv_w}");
        }
        // A box of more samples than the test reads is never skipped.
        assert!(!r.hidden(&speck(0.1), [0, 3], [0, 2]));
    }

    #[test]
    fn a_triangle_covers_exactly_the_samples_its_edge_functions_hold() {
        // The definition, sample by sample in i64: inside where every edge
        // value is positive, or zero on a top or left edge. Small triangles
        // take the eight-lane path, huge ones (edge values beyond 32 bits
        // in the tile) the per-row one; both must give this coverage, in
        // tiles anywhere on the screen.
        // Half the triangles have their corners on sample positions, so
        // that samples lie exactly on edges.
        let mut rng = Rng::new(11);
        let mut r = TileRaster::new(64, &[(128, 128)]);
        let mut checked = [0usize; 2];
        for id in 0..400 {
            // Edges of about 2, 10, 600 and 4000 pixels.
            let size = [2.0, 10.0, 600.0, 4000.0][id % 4];
            let on_samples = id % 8 < 4;
            let (cx, cy) = (rng.range(0.0, 4000.0), rng.range(0.0, 4000.0));
            let corner = |rng: &mut Rng| {
                let v = |c: f32, rng: &mut Rng| {
                    let p = c + size * rng.range(-1.0, 1.0);
                    if on_samples {
                        p.floor() as i32 * SUBPIXEL as i32 + 128
                    } else {
                        (p * SUBPIXEL as f32) as i32
                    }
                };
                (v(cx, rng), v(cy, rng))
            };
            let mut v = [corner(&mut rng), corner(&mut rng), corner(&mut rng)];
            let area = |v: &[(i32, i32); 3]| {
                let d = |i: usize| (v[i].0 as i64 - v[0].0 as i64, v[i].1 as i64 - v[0].1 as i64);
                d(1).0 * d(2).1 - d(1).1 * d(2).0
            };
            if area(&v) < 0 {
                v.swap(1, 2);
            }
            if area(&v) == 0 {
                continue;
            }
            let t = ScreenTriangle {
                x: v.map(|p| p.0),
                y: v.map(|p| p.1),
                inv_w: [1.0; 3],
                triangle: 0,
                weights: crate::raster::setup::IDENTITY,
            };
            // The tile around the first corner, in pixels.
            let tile = |c: i32| (c as i64).div_euclid(SUBPIXEL * 64) * 64;
            let (x0, y0) = (tile(t.x[0]), tile(t.y[0]));
            r.clear(64, 64, true);
            r.draw(&t, Paint::Id(id as TriangleId), x0, y0);
            let e = t.edges();
            let mut on_edge = false;
            for py in 0..64 {
                for px in 0..64 {
                    let (sx, sy) = ((x0 + px) * SUBPIXEL + 128, (y0 + py) * SUBPIXEL + 128);
                    let values = e.map(|[a, b, c]| a * sx + b * sy + c);
                    on_edge |= values.contains(&0);
                    let inside = e
                        .iter()
                        .zip(values)
                        .all(|(&[a, b, _], v)| v > 0 || (v == 0 && ((a == 0 && b > 0) || a > 0)));
                    let seen = r.seen((py * 64 + px) as usize).is_some();
                    assert_eq!(
                        seen, inside,
                        "triangle {id}: pixel ({px}, {py}) of tile ({x0}, {y0})"
                    );
                }
            }
            checked[(size > 100.0) as usize] += on_edge as usize;
        }
        // Both paths met samples exactly on edges.
        assert!(checked[0] > 50 && checked[1] > 50, "{checked:?}");
    }
}
