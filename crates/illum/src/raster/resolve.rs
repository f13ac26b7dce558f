//! Resolving a drawn bin into pixels: the colours written as the
//! triangles were drawn (flat, Gouraud), or for Phong shading the
//! positions and normals interpolated at each visible sample and shaded
//! there; the samples of a pixel averaged.

use super::binning::Bin;
use super::corners::{CornerCache, Corners, Planes};
use super::packet::{ShadePoint, SurfaceLanes};
use super::setup::ScreenTriangle;
use super::tile::TriangleId;
use super::{PixelFormat, Rasterizer, memory, setup, tile};
use crate::lanes::{F8, Lane, WIDTH};
use crate::scene::ShadingMode;
use crate::spectrum::Rgb;
use glam::Vec3;

/// Per-thread buffers of the resolve stage: the points the visible samples
/// show, their radiance, and the triangles set up for interpolating vertex
/// colours (Gouraud) or positions and normals (Phong).
#[derive(Default)]
pub(super) struct Scratch {
    points: Vec<ShadePoint>,
    radiance: Vec<Rgb>,
    surfaces: CornerCache<6>,
    lanes: SurfaceLanes,
    radiance_lanes: [Vec<f32>; 3],
}

impl Rasterizer<'_> {
    /// Writes the pixels of the tile (origin, size) into the band `rows`.
    pub(super) fn resolve<F: PixelFormat>(
        &self,
        raster: &tile::TileRaster,
        scratch: &mut Scratch,
        rows: &mut [F::Pixel],
        tile: ([u32; 2], [u32; 2]),
        background: F::Pixel,
        format: &F,
    ) {
        match (self.settings.shading, self.samples.len()) {
            (ShadingMode::Phong, 1) => {
                self.resolve_rows(raster, scratch, rows, tile, background, format)
            }
            (ShadingMode::Phong, _) => self.resolve_samples(raster, scratch, rows, tile, format),
            _ => self.resolve_colours(raster, rows, tile, format),
        }
    }

    /// [`Rasterizer::resolve`] for flat and Gouraud shading, whose samples
    /// hold their colour: eight pixels at a time with one sample per
    /// pixel, else each pixel the mean of its samples.
    #[inline(always)]
    pub(super) fn resolve_colours<F: PixelFormat>(
        &self,
        raster: &tile::TileRaster,
        rows: &mut [F::Pixel],
        ([x0, _], [tw, th]): ([u32; 2], [u32; 2]),
        format: &F,
    ) {
        let w = self.projection.width as usize;
        let spp = self.samples.len();
        let b = self.settings.background;
        let tw = tw as usize;
        for py in 0..th as usize {
            let row = &mut rows[py * w + x0 as usize..][..tw];
            let first = py * tw * spp;
            if spp == 1 {
                // Eight samples from any sample on are in the buffers.
                let (depth, colour) = raster.colours(first..first + tw + WIDTH);
                for (i, out) in row.chunks_mut(WIDTH).enumerate() {
                    let at = i * WIDTH;
                    let seen = F8::load(&depth[at..]).gt(F8::splat(0.0));
                    let lane = |k: usize, b: f32| {
                        F8::select(seen, F8::load(&colour[k][at..]), F8::splat(b))
                    };
                    format.pixels(&[lane(0, b.r), lane(1, b.g), lane(2, b.b)], out);
                }
                continue;
            }
            let (depth, colour) = raster.colours(first..first + tw * spp);
            for (px, pixel) in row.iter_mut().enumerate() {
                let mut sum = Rgb::BLACK;
                for s in px * spp..(px + 1) * spp {
                    sum += if depth[s] > 0.0 {
                        Rgb::new(colour[0][s], colour[1][s], colour[2][s])
                    } else {
                        b
                    };
                }
                *pixel = format.pixel(sum / spp as f32);
            }
        }
    }

    /// [`Rasterizer::resolve`] for Phong shading with several samples per
    /// pixel: every covered sample's point shaded, each pixel the mean.
    pub(super) fn resolve_samples<F: PixelFormat>(
        &self,
        raster: &tile::TileRaster,
        scratch: &mut Scratch,
        rows: &mut [F::Pixel],
        ([x0, y0], [tw, th]): ([u32; 2], [u32; 2]),
        format: &F,
    ) {
        scratch.points.clear();
        self.each_seen(raster, ([x0, y0], [tw, th]), |sx, sy, id| {
            let corners = self.corners_cached(&mut scratch.surfaces, id, |v| self.surface_of(v));
            let [px, py, pz, nx, ny, nz] = corners.at(sx, sy);
            scratch.points.push(ShadePoint {
                p: Vec3::new(px, py, pz),
                n: Vec3::new(nx, ny, nz),
                material: corners.tag,
            });
        });
        scratch.radiance.clear();
        scratch.radiance.resize(scratch.points.len(), Rgb::BLACK);
        self.shade_points(&scratch.points, &mut scratch.radiance);
        let mut shown = scratch.radiance.iter();
        let w = self.projection.width;
        let spp = self.samples.len();
        for py in 0..th {
            let row = &mut rows[(py * w + x0) as usize..(py * w + x0 + tw) as usize];
            let first = py as usize * tw as usize * spp;
            for (px, pixel) in row.iter_mut().enumerate() {
                let mut sum = Rgb::BLACK;
                for s in first + px * spp..first + (px + 1) * spp {
                    sum += if raster.seen(s).is_some() {
                        *shown.next().unwrap()
                    } else {
                        self.settings.background
                    };
                }
                *pixel = format.pixel(sum / spp as f32);
            }
        }
    }

    /// [`Rasterizer::resolve`] for Phong shading with one sample per
    /// pixel: each run of pixels of a row that sees one triangle is
    /// interpolated eight pixels at a time, then shaded eight at a time.
    #[inline(always)]
    pub(super) fn resolve_rows<F: PixelFormat>(
        &self,
        raster: &tile::TileRaster,
        scratch: &mut Scratch,
        rows: &mut [F::Pixel],
        ([x0, y0], [tw, th]): ([u32; 2], [u32; 2]),
        background: F::Pixel,
        format: &F,
    ) {
        let w = self.projection.width;
        let (ox, oy) = self.samples[0];
        scratch.lanes.clear((tw * th) as usize);
        for py in 0..th {
            let row = &mut rows[(py * w + x0) as usize..(py * w + x0 + tw) as usize];
            let ids = raster.ids((py * tw) as usize..((py + 1) * tw) as usize);
            let sy = (y0 + py) as i64 * setup::SUBPIXEL + oy;
            for (id, pixels) in tile::runs(ids) {
                if id == tile::NONE {
                    memory::fill(&mut row[pixels], background);
                    continue;
                }
                let sx = (x0 as usize + pixels.start) as i64 * setup::SUBPIXEL + ox;
                let c = self.corners_cached(&mut scratch.surfaces, id, |v| self.surface_of(v));
                let start = c.row_start(sx, sy);
                let run = pixels.len();
                for i in (0..run).step_by(WIDTH) {
                    let count = WIDTH.min(run - i);
                    scratch.lanes.push(c.row(&start, i), count, c.tag);
                }
            }
        }
        let lanes = &scratch.lanes;
        for c in &mut scratch.radiance_lanes {
            // Room for eight values from any point on.
            c.clear();
            c.resize(lanes.len.next_multiple_of(WIDTH) + WIDTH, 0.0);
        }
        let [r, g, b] = &mut scratch.radiance_lanes;
        self.shade_lanes(lanes.arrays(), &lanes.tags[..lanes.len], [r, g, b]);
        let l = &scratch.radiance_lanes;
        // The points are in pixel order: each run of covered pixels of a
        // row shows the next points.
        let mut next = 0;
        for py in 0..th {
            let row = &mut rows[(py * w + x0) as usize..(py * w + x0 + tw) as usize];
            let ids = raster.ids((py * tw) as usize..((py + 1) * tw) as usize);
            let mut x = 0;
            while x < ids.len() {
                let run = ids[x..].iter().take_while(|&&i| i != tile::NONE).count();
                for i in (0..run).step_by(WIDTH) {
                    let at = next + i;
                    let lane = |c: &[f32]| F8::load(&c[at..at + WIDTH]);
                    let lanes = [lane(&l[0]), lane(&l[1]), lane(&l[2])];
                    format.pixels(&lanes, &mut row[x + i..x + run.min(i + WIDTH)]);
                }
                next += run;
                x += run + 1;
            }
        }
    }

    /// Triangle `id` set up to interpolate the values `of` its vertices,
    /// from `cache` if it is there.
    #[inline(always)]
    pub(super) fn corners_cached<'c, const N: usize>(
        &self,
        cache: &'c mut CornerCache<N>,
        id: TriangleId,
        of: impl Fn(usize) -> [f32; N],
    ) -> &'c Corners<N> {
        cache.get(id, || self.corners(id, of))
    }

    /// The bin and the screen triangle of the id a tile keeps.
    #[inline]
    pub(super) fn screen_triangle(&self, id: TriangleId) -> (&Bin, &ScreenTriangle) {
        let bin = &self.bins[self.bins.partition_point(|b| b.base <= id) - 1];
        (bin, &bin.triangles[(id - bin.base) as usize])
    }

    /// The colours of screen triangle `t` (of `bin`, under `id`) as flat
    /// (its polygon's colour) or Gouraud shading (its vertex colours,
    /// interpolated) paints them.
    pub(super) fn planes(&self, bin: &Bin, t: &ScreenTriangle, id: TriangleId) -> Planes {
        if self.settings.shading == ShadingMode::Flat {
            let polygon = self.mesh.triangle_polygon[t.triangle as usize];
            Planes::constant(self.colours[polygon as usize].to_array())
        } else {
            self.corners_of(bin, t, id, |v| self.colour_of(v)).planes()
        }
    }

    /// Calls `f` with the fixed-point position and the triangle id of every
    /// covered sample of the tile, in sample order.
    pub(super) fn each_seen(
        &self,
        raster: &tile::TileRaster,
        ([x0, y0], [tw, th]): ([u32; 2], [u32; 2]),
        mut f: impl FnMut(i64, i64, TriangleId),
    ) {
        let mut s = 0;
        for py in 0..th as i64 {
            for px in 0..tw as i64 {
                let (x, y) = (
                    (x0 as i64 + px) * setup::SUBPIXEL,
                    (y0 as i64 + py) * setup::SUBPIXEL,
                );
                for &(ox, oy) in &self.samples {
                    if let Some(id) = raster.seen(s) {
                        f(x + ox, y + oy, id);
                    }
                    s += 1;
                }
            }
        }
    }

    /// The screen triangle of id `id` set up to interpolate the values
    /// `of` each vertex of its scene triangle, tagged with its material.
    #[inline]
    pub(super) fn corners<const N: usize>(
        &self,
        id: TriangleId,
        of: impl Fn(usize) -> [f32; N],
    ) -> Corners<N> {
        let (bin, t) = self.screen_triangle(id);
        self.corners_of(bin, t, id, of)
    }

    /// [`Rasterizer::corners`] of screen triangle `t` of `bin`.
    #[inline]
    pub(super) fn corners_of<const N: usize>(
        &self,
        bin: &Bin,
        t: &ScreenTriangle,
        id: TriangleId,
        of: impl Fn(usize) -> [f32; N],
    ) -> Corners<N> {
        let mesh = &self.mesh;
        let vertices = mesh.triangles[t.triangle as usize].map(|v| of(v as usize));
        let polygon = mesh.triangle_polygon[t.triangle as usize];
        let material = mesh.polygons[polygon as usize].material;
        let interpolation = self.settings.interpolation;
        Corners::new(id, t, &bin.table, interpolation, vertices, material)
    }
}
