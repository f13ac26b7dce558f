//! Per-vertex values interpolated at the samples a screen triangle covers,
//! set up once per triangle:
//!
//! v(p) = Σ_k f_k(p) v_k / Σ_k f_k(p),  f_k(p) = E_k(p) · q_k,
//!
//! with E_k the edge function opposite screen vertex k (exact, in the
//! fixed-point screen coordinates), q_k = 1/w_k for perspective-correct
//! interpolation or 1 for screen-linear (then Σ E_k = A and f_k / Σ f = the
//! screen barycentrics), and v_k the value at screen vertex k: for a
//! triangle cut by clipping, the scene triangle's values blended with the
//! corner's weights.

use super::setup::{IDENTITY, SUBPIXEL, SWAPPED, ScreenTriangle};
use super::tile::{NONE, TriangleId};
use crate::scene::Interpolation;
use glam::Vec3;

use crate::lanes::{F8, Lane};

/// A screen triangle ready to interpolate N values per vertex.
#[derive(Clone, Copy, Debug)]
pub struct Corners<const N: usize> {
    id: TriangleId,
    /// E_k(p) = a p_x + b p_y + c, as (a, b, c).
    edges: [[i64; 3]; 3],
    q: [f32; 3],
    values: [[f32; N]; 3],
    /// What all the triangle's samples share (the material).
    pub tag: u32,
}

impl<const N: usize> Corners<N> {
    /// Sets up screen triangle `t` (with id `id`; `table` holds the
    /// weights of clipped triangles) for the scene triangle's vertex values
    /// `scene`.
    #[inline]
    pub fn new(
        id: TriangleId,
        t: &ScreenTriangle,
        table: &[[Vec3; 3]],
        interpolation: Interpolation,
        scene: [[f32; N]; 3],
        tag: u32,
    ) -> Self {
        let edges = t.edges();
        let q = match interpolation {
            Interpolation::Perspective => t.inv_w,
            Interpolation::Screen => [1.0; 3],
        };
        let values = match t.weights {
            IDENTITY => scene,
            SWAPPED => [scene[0], scene[2], scene[1]],
            // A clipped corner: the scene values blended with its weights.
            i => table[i as usize].map(|w| {
                let mut v = [0.0; N];
                for (j, v) in v.iter_mut().enumerate() {
                    *v = w.x * scene[0][j] + w.y * scene[1][j] + w.z * scene[2][j];
                }
                v
            }),
        };
        Self {
            id,
            edges,
            q,
            values,
            tag,
        }
    }

    /// The values at the fixed-point sample position (sx, sy).
    #[inline]
    pub fn at(&self, sx: i64, sy: i64) -> [f32; N] {
        let f: [f32; 3] = [0, 1, 2].map(|k| {
            (self.edges[k][0] * sx + self.edges[k][1] * sy + self.edges[k][2]) as f32 * self.q[k]
        });
        let inv = 1.0 / (f[0] + f[1] + f[2]);
        let mut out = [0.0; N];
        for (j, o) in out.iter_mut().enumerate() {
            *o = (f[0] * self.values[0][j] + f[1] * self.values[1][j] + f[2] * self.values[2][j])
                * inv;
        }
        out
    }

    /// The start of a row at the sample (sx, sy): each f_k there and its
    /// step from one pixel to the next, for [`Corners::row`].
    #[inline(always)]
    pub fn row_start(&self, sx: i64, sy: i64) -> [[f32; 2]; 3] {
        let mut start = [[0.0; 2]; 3];
        for (k, s) in start.iter_mut().enumerate() {
            let [a, b, c] = self.edges[k];
            let e = a * sx + b * sy + c;
            *s = [e as f32 * self.q[k], (a * SUBPIXEL) as f32 * self.q[k]];
        }
        start
    }

    /// The values at the eight pixels i, i + 1, …, i + 7 of the row that
    /// `start` ([`Corners::row_start`]) begins, in lanes (the edge weights
    /// stepped in f32, where [`Corners::at`] computes each exactly).
    #[inline(always)]
    pub fn row(&self, start: &[[f32; 2]; 3], i: usize) -> [F8; N] {
        // i + k exactly (pixel offsets are far below 2^24), with one
        // integer conversion for the eight lanes.
        let lane = F8::splat(i as f32) + F8::from_fn(|k| k as f32);
        let mut f = [F8::splat(0.0); 3];
        for (f, [f0, step]) in f.iter_mut().zip(*start) {
            *f = F8::splat(f0) + lane * F8::splat(step);
        }
        let inv = F8::splat(1.0) / (f[0] + f[1] + f[2]);
        let v = &self.values;
        let mut out = [F8::splat(0.0); N];
        for (j, o) in out.iter_mut().enumerate() {
            *o =
                (f[0] * F8::splat(v[0][j]) + f[1] * F8::splat(v[1][j]) + f[2] * F8::splat(v[2][j]))
                    * inv;
        }
        out
    }
}

impl Corners<3> {
    /// The three values as ratios of affine functions of the position, for
    /// stepping along rows in the tile raster.
    #[inline]
    pub fn planes(&self) -> Planes {
        let mut planes = [[0.0; 3]; 4];
        for (j, plane) in planes.iter_mut().enumerate() {
            for (k, [a, b, c]) in self.edges.iter().enumerate() {
                // D's "value" at every corner is 1.
                let v = self.q[k] as f64 * self.values[k].get(j).map_or(1.0, |&v| v as f64);
                plane[0] += *a as f64 * v;
                plane[1] += *b as f64 * v;
                plane[2] += *c as f64 * v;
            }
        }
        Planes(planes)
    }
}

/// Three values over a triangle as v_j(p) = P_j(p) / D(p), with the affine
/// functions P_j(p) = Σ_k E_k(p) q_k v_kj and D(p) = Σ_k E_k(p) q_k of the
/// fixed-point position (the interpolation of [`Corners::at`], in a form
/// that steps along a row): the (a, b, c) of P_0, P_1, P_2 and D, each
/// F(p) = a p_x + b p_y + c.
#[derive(Clone, Copy, Debug)]
pub struct Planes([[f64; 3]; 4]);

impl Planes {
    /// The same values everywhere (a flat-shaded polygon): D = 1, so that
    /// every sample gets them exactly.
    pub fn constant(v: [f32; 3]) -> Self {
        let c = |x: f32| [0.0, 0.0, x as f64];
        Self([c(v[0]), c(v[1]), c(v[2]), c(1.0)])
    }

    /// Each function at (sx, sy) and its step from one pixel to the next,
    /// in f32, for [`Planes::lanes`].
    #[inline(always)]
    pub fn row(&self, sx: i64, sy: i64) -> [[f32; 2]; 4] {
        self.0.map(|[a, b, c]| {
            [
                (a * sx as f64 + b * sy as f64 + c) as f32,
                (a * SUBPIXEL as f64) as f32,
            ]
        })
    }

    /// The values at pixels `i` (i + 0, …, i + 7, as f32) of the row that
    /// `row` ([`Planes::row`]) begins.
    #[inline(always)]
    pub fn lanes(row: &[[f32; 2]; 4], i: F8) -> [F8; 3] {
        let f = |[v, step]: [f32; 2]| F8::splat(v) + i * F8::splat(step);
        let inv = F8::splat(1.0) / f(row[3]);
        [f(row[0]) * inv, f(row[1]) * inv, f(row[2]) * inv]
    }

    /// The values at the fixed-point sample position (sx, sy).
    #[inline]
    pub fn at(&self, sx: i64, sy: i64) -> [f32; 3] {
        let f = |[a, b, c]: [f64; 3]| a * sx as f64 + b * sy as f64 + c;
        let d = f(self.0[3]);
        [0, 1, 2].map(|j| (f(self.0[j]) / d) as f32)
    }
}

/// Set-up triangles by id, direct-mapped: a tile's samples come back to the
/// same few triangles row after row.
pub struct CornerCache<const N: usize> {
    slots: Vec<Corners<N>>,
}

const SLOTS: usize = 64;

impl<const N: usize> Default for CornerCache<N> {
    fn default() -> Self {
        let empty = Corners {
            id: NONE,
            edges: [[0; 3]; 3],
            q: [0.0; 3],
            values: [[0.0; N]; 3],
            tag: 0,
        };
        Self {
            slots: vec![empty; SLOTS],
        }
    }
}

impl<const N: usize> CornerCache<N> {
    /// The triangle `id`, set up by `make` unless it is in the cache.
    #[inline]
    pub fn get(&mut self, id: TriangleId, make: impl FnOnce() -> Corners<N>) -> &Corners<N> {
        let slot = &mut self.slots[id as usize % SLOTS];
        if slot.id != id {
            *slot = make();
        }
        slot
    }
}
