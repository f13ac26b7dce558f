//! Binning: the scene's triangles set up for the screen in parallel
//! chunks (each chunk's triangles numbered in draw order), then sorted
//! into the bins they touch.

use super::setup::ScreenTriangle;
use super::tile::TriangleId;
use super::{BIN, Rasterizer, setup, tile};
use glam::Vec3;
use rayon::prelude::*;

/// Triangles set up in one chunk of the scene, sorted by tile.
#[derive(Default)]
pub(super) struct Bin {
    /// The id of its first triangle: the bins' triangles are numbered in
    /// draw order.
    pub(super) base: TriangleId,
    pub(super) triangles: Vec<ScreenTriangle>,
    /// The weights of clipped triangles.
    pub(super) table: Vec<[Vec3; 3]>,
    /// Each triangle's range of tiles (x0, x1, y0, y1), if on screen.
    pub(super) ranges: Vec<Option<[u32; 4]>>,
    /// Indices into `triangles`, grouped by tile in tile order.
    pub(super) order: Vec<u32>,
    /// For tile k, `order[start[k]..start[k + 1]]`.
    pub(super) start: Vec<u32>,
}

/// Triangles per chunk of the setup stage: a few chunks per thread, within
/// these bounds (the image does not depend on it: draw order is kept).
const CHUNK: [usize; 2] = [512, 8192];

impl Rasterizer<'_> {
    /// Vertex transform, clipping, setup and binning, in parallel chunks of
    /// triangles kept in draw order.
    pub(super) fn bin(&mut self) {
        let proj = self.projection;
        // Clip space is kept for no vertex: the few triangles that need
        // clipping transform theirs again.
        proj.vertices(&self.mesh.positions, &mut self.vertices);
        let (w, h) = (proj.width as i64, proj.height as i64);
        let tiles_x = proj.width.div_ceil(BIN) as i64;
        let tiles_y = proj.height.div_ceil(BIN) as i64;
        let samples = tile::SampleBox::of(&self.samples);
        let n = self.mesh.triangles.len();
        let chunk = n
            .div_ceil(4 * rayon::current_num_threads())
            .clamp(CHUNK[0], CHUNK[1]);
        let chunks = n.div_ceil(chunk);
        self.bins.resize_with(chunks, Bin::default);
        let (positions, vertices) = (&self.mesh.positions, &self.vertices);
        let cull = self.settings.cull_backfaces;
        self.bins
            .par_iter_mut()
            .zip(self.mesh.triangles.par_chunks(chunk))
            .enumerate()
            .for_each(|(index, (bin, tris))| {
                bin.triangles.clear();
                bin.table.clear();
                for (k, t) in tris.iter().enumerate() {
                    let id = (index * chunk + k) as u32;
                    let v = t.map(|i| vertices[i as usize]);
                    let c = || t.map(|i| proj.clip(positions[i as usize]));
                    setup::setup(&proj, v, c, id, cull, &mut bin.triangles, &mut bin.table);
                }
                // The tiles each triangle's box touches, counted, then the
                // triangles grouped by tile (counting sort, order kept).
                bin.ranges.clear();
                // A triangle with no sample position in its box on the
                // screen (most of the million) is drawn nowhere.
                bin.ranges.extend(bin.triangles.iter().map(|t| {
                    let [(px0, px1), (py0, py1)] = samples.pixels(t);
                    let (px0, px1) = (px0.max(0), px1.min(w - 1));
                    let (py0, py1) = (py0.max(0), py1.min(h - 1));
                    let tile = |p: i64| (p / BIN as i64) as u32;
                    (px0 <= px1 && py0 <= py1).then(|| [tile(px0), tile(px1), tile(py0), tile(py1)])
                }));
                bin.start.clear();
                bin.start.resize((tiles_x * tiles_y) as usize + 1, 0);
                for [x0, x1, y0, y1] in bin.ranges.iter().flatten() {
                    for ty in *y0..=*y1 {
                        for tx in *x0..=*x1 {
                            bin.start[(ty as i64 * tiles_x + tx as i64) as usize + 1] += 1;
                        }
                    }
                }
                for k in 1..bin.start.len() {
                    bin.start[k] += bin.start[k - 1];
                }
                let total = *bin.start.last().unwrap() as usize;
                bin.order.resize(total, 0);
                let mut next = bin.start.clone();
                for (i, r) in bin.ranges.iter().enumerate() {
                    if let Some([x0, x1, y0, y1]) = r {
                        for ty in *y0..=*y1 {
                            for tx in *x0..=*x1 {
                                let slot = &mut next[(ty as i64 * tiles_x + tx as i64) as usize];
                                bin.order[*slot as usize] = i as u32;
                                *slot += 1;
                            }
                        }
                    }
                }
            });
        // Number the triangles in draw order.
        let mut next: u64 = 0;
        for bin in &mut self.bins {
            bin.base = next as TriangleId;
            next += bin.triangles.len() as u64;
        }
        assert!(
            next < tile::NONE as u64,
            "a frame of at most 2^32 − 2 screen triangles"
        );
    }
}
