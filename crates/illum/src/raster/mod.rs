//! The software rasterizer (`renderer = "raster"`): the course's three ways
//! of shading a polygon.
//!
//! - flat: the lighting model once per polygon, at its centroid with its
//!   face normal, in world space; the polygon is filled with that colour;
//! - Gouraud: the model at every vertex with its vertex normal; the colours
//!   are interpolated across the triangle;
//! - Phong: world position and normal interpolated, the normal normalized
//!   per pixel, the model evaluated per pixel.
//!
//! All three use the local model of [`crate::shade`] with every lighting
//! model and light (area lights as the same stratified points everywhere;
//! shadows by shadow maps if asked for, else V = 1), eight points at a time
//! where the model and the lights have a form over lanes (`packet`). The
//! pipeline: vertices to clip space ([`setup::Projection`]), clipping at
//! the near plane and a guard band, fixed-point screen coordinates, binning
//! into 64-pixel tiles, then per tile (in parallel) edge functions with a
//! top-left fill rule and a z-buffer of 1/w (`tile`). Flat and Gouraud
//! colours are written as the triangles are drawn (the vertex colours
//! interpolated perspective-correctly or, for the classic artifact,
//! screen-linearly; `corners`); Phong shading keeps the id of the triangle
//! each sample sees and interpolates and shades the visible samples only.
//! The image is the same for any number of threads.

mod corners;
mod memory;
pub mod mesh;
mod packet;
mod pixel;
pub mod setup;
mod shadow;
mod tile;

pub use pixel::{PixelFormat, Rgba8};
pub use shadow::{ShadowMap, ShadowMaps};

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use corners::{CornerCache, Corners, Planes};
pub use mesh::{Polygon, RasterMesh, uv_sphere};
use packet::{Packets, ShadePoint, SurfaceLanes};
use setup::{Projection, ScreenTriangle, ScreenVertex};
use tile::{Paint, TriangleId};

use crate::film::Film;
use crate::geometry::TriangleRef;
use crate::lanes::{F8, Lane, WIDTH};
use crate::sampling::{PixelSampler, Strata, multi_jitter};
use crate::scene::{Interaction, RasterSettings, Scene, ShadingMode};
use crate::shade::{RayCount, Shading, Unshadowed, local_illumination};
use crate::spectrum::Rgb;

/// Side in pixels of the square bins the screen is cut into: each bin is
/// drawn by one thread, with the triangles sorted into it.
pub const BIN: u32 = 64;

/// A scene prepared for drawing frames: its triangles, and per frame the
/// buffers of each stage.
pub struct Rasterizer<'a> {
    scene: &'a Scene,
    shading: Shading<'a>,
    pub mesh: RasterMesh,
    pub settings: RasterSettings,
    projection: Projection,
    /// Fixed sample positions within a pixel, in 1/256 pixel.
    samples: Vec<(i64, i64)>,
    /// The material of each vertex (for Gouraud's vertex lighting).
    vertex_material: Vec<u32>,
    /// Each light's shadow map, if shadows are on and the light has one.
    maps: Vec<Option<ShadowMap>>,
    /// The eight-lane local model, if the lights allow it (no shadows).
    packets: Option<Packets<'a>>,
    // Buffers kept from frame to frame.
    vertices: Vec<ScreenVertex>,
    colours: Vec<Rgb>,
    bins: Vec<Bin>,
    /// The points flat or Gouraud shading lights each frame, for that mode.
    lit: Option<(ShadingMode, SurfaceLanes)>,
}

/// Triangles set up in one chunk of the scene, sorted by tile.
#[derive(Default)]
struct Bin {
    /// The id of its first triangle: the bins' triangles are numbered in
    /// draw order.
    base: TriangleId,
    triangles: Vec<ScreenTriangle>,
    /// The weights of clipped triangles.
    table: Vec<[Vec3; 3]>,
    /// Each triangle's range of tiles (x0, x1, y0, y1), if on screen.
    ranges: Vec<Option<[u32; 4]>>,
    /// Indices into `triangles`, grouped by tile in tile order.
    order: Vec<u32>,
    /// For tile k, `order[start[k]..start[k + 1]]`.
    start: Vec<u32>,
}

/// Triangles per chunk of the setup stage: a few chunks per thread, within
/// these bounds (the image does not depend on it: draw order is kept).
const CHUNK: [usize; 2] = [512, 8192];

/// How many triangles ahead a tile's drawing loop prefetches.
const PREFETCH: usize = 8;

/// Polygons or vertices per parallel chunk of flat and Gouraud lighting.
const LIGHT_CHUNK: usize = 1024;
const _: () = assert!(LIGHT_CHUNK.is_multiple_of(WIDTH));

/// Per-thread buffers of the resolve stage: the points the visible samples
/// show, their radiance, and the triangles set up for interpolating vertex
/// colours (Gouraud) or positions and normals (Phong).
#[derive(Default)]
struct Scratch {
    points: Vec<ShadePoint>,
    radiance: Vec<Rgb>,
    surfaces: CornerCache<6>,
    lanes: SurfaceLanes,
    radiance_lanes: [Vec<f32>; 3],
}

impl<'a> Rasterizer<'a> {
    /// Prepares `scene`: spheres tessellated into `rings` × `segments`.
    pub fn new(scene: &'a Scene, settings: RasterSettings, rings: u32, segments: u32) -> Self {
        let mesh = RasterMesh::of_scene(scene, rings, segments);
        Self::with_mesh(scene, settings, mesh)
    }

    /// Draws `mesh` instead of the scene's objects (with its materials,
    /// lights and camera).
    pub fn with_mesh(scene: &'a Scene, settings: RasterSettings, mesh: RasterMesh) -> Self {
        let spp = scene.settings.spp.max(1);
        let strata = Strata::new(spp);
        let samples = (0..spp)
            .map(|s| {
                let p = if spp == 1 {
                    Vec2::splat(0.5)
                } else {
                    multi_jitter(s, strata, 0x5EED)
                };
                let q = |v: f32| ((v * 256.0) as i64).clamp(0, 255);
                (q(p.x), q(p.y))
            })
            .collect();
        // The near plane: a small fraction of the scene's size.
        let b = scene.bvh.bounds();
        let size = if b.is_empty() {
            1.0
        } else {
            b.extent().length().max(1e-6)
        };
        let mut vertex_material = vec![0u32; mesh.positions.len()];
        for (t, tri) in mesh.triangles.iter().enumerate() {
            for &v in tri {
                vertex_material[v as usize] =
                    mesh.polygons[mesh.triangle_polygon[t] as usize].material;
            }
        }
        let maps = if settings.shadows {
            let centre = b.centroid();
            let radius = 0.5 * b.extent().length();
            scene
                .lights
                .par_iter()
                .map(|l| ShadowMap::new(l, &mesh, centre, radius, settings.shadow_map_size))
                .collect()
        } else {
            Vec::new()
        };
        let packets = if maps.is_empty() {
            Packets::new(
                scene.camera.eye,
                &scene.materials,
                &scene.lights,
                &scene.ambient,
            )
        } else {
            None
        };
        Self {
            scene,
            packets,
            shading: Shading::of(scene),
            maps,
            mesh,
            settings,
            projection: Projection::new(&scene.camera, 1e-5 * size),
            samples,
            vertex_material,
            vertices: Vec::new(),
            colours: Vec::new(),
            bins: Vec::new(),
            lit: None,
        }
    }

    /// The lighting model at world point `p` with unit normal `n`, seen
    /// from the eye, plus the emission of a front side.
    fn shade(&self, p: Vec3, n: Vec3, material: u32) -> Rgb {
        let wo = (self.scene.camera.eye - p).normalize_or_zero();
        let it = Interaction {
            p,
            p_error: Vec3::ZERO,
            ng: n,
            ns: n,
            material,
            object: u32::MAX,
            triangle: TriangleRef::NONE,
            t: 0.0,
        };
        // The same light sample points for every shaded point: area lights
        // act as fixed stratified point lights, without noise.
        let mut sampler = PixelSampler::new(self.scene.settings.seed, 0, 0, 1);
        let rays = &mut RayCount::default();
        let mut l = if self.maps.is_empty() {
            local_illumination(
                self.scene,
                &self.shading,
                &Unshadowed,
                &it,
                wo,
                &mut sampler,
                rays,
            )
        } else {
            let maps = ShadowMaps(&self.maps);
            local_illumination(
                self.scene,
                &self.shading,
                &maps,
                &it,
                wo,
                &mut sampler,
                rays,
            )
        };
        if n.dot(wo) > 0.0 {
            l += self.shading.materials[material as usize].emission;
        }
        l
    }

    /// [`Rasterizer::shade`] for every point, eight at a time where the
    /// lights and the material allow it.
    fn shade_points(&self, points: &[ShadePoint], out: &mut [Rgb]) {
        debug_assert_eq!(points.len(), out.len());
        let mut i = 0;
        while i < points.len() {
            let material = points[i].material;
            let run = points[i..]
                .iter()
                .take_while(|q| q.material == material)
                .count();
            let (group, colours) = (&points[i..i + run], &mut out[i..i + run]);
            match &self.packets {
                Some(packets) if packets.supports(material) => packets.shade(group, colours),
                _ => {
                    for (q, c) in group.iter().zip(colours) {
                        *c = self.shade(q.p, q.n.normalize_or_zero(), q.material);
                    }
                }
            }
            i += run;
        }
    }

    /// Draws one frame into `out` (row-major, `width × height`), each pixel
    /// the mean radiance of its samples in `format`.
    pub fn frame<F: PixelFormat>(&mut self, out: &mut [F::Pixel], format: F) {
        let (w, h) = (self.projection.width, self.projection.height);
        assert_eq!(out.len(), (w * h) as usize);
        self.light();
        self.bin();
        let this = &*self;
        let background = format.pixel(this.settings.background);
        let tiles_x = w.div_ceil(BIN);
        // Flat and Gouraud colours are made as the triangles are drawn;
        // Phong shading waits for the samples that stay visible.
        let phong = this.settings.shading == ShadingMode::Phong;
        out.par_chunks_mut((w * BIN) as usize)
            .enumerate()
            .for_each(|(band, rows)| {
                let mut raster = tile::TileRaster::new(BIN, &this.samples);
                let mut scratch = Scratch::default();
                for tx in 0..tiles_x {
                    let k = (band as u32 * tiles_x + tx) as usize;
                    let (x0, y0) = (tx * BIN, band as u32 * BIN);
                    let (tw, th) = (BIN.min(w - x0), BIN.min(h - y0));
                    if this.bins.iter().all(|b| b.start[k] == b.start[k + 1]) {
                        // Nothing drawn here: the background.
                        for py in 0..th {
                            memory::fill(
                                &mut rows[(py * w + x0) as usize..(py * w + x0 + tw) as usize],
                                background,
                            );
                        }
                        continue;
                    }
                    raster.clear(tw, th, phong);
                    let origin = (x0 as i64, y0 as i64);
                    for bin in &this.bins {
                        let order = &bin.order[bin.start[k] as usize..bin.start[k + 1] as usize];
                        for (j, &i) in order.iter().enumerate() {
                            // A tile's triangles lie scattered in memory.
                            if let Some(&ahead) = order.get(j + PREFETCH) {
                                memory::prefetch(&bin.triangles[ahead as usize]);
                            }
                            let t = &bin.triangles[i as usize];
                            let id = bin.base + i;
                            let (x0, y0) = origin;
                            if phong {
                                raster.draw(t, Paint::Id(id), x0, y0);
                            } else {
                                let mut planes = || this.planes(bin, t, id);
                                raster.draw(t, Paint::Colour(&mut planes), x0, y0);
                            }
                        }
                    }
                    let tile = ([x0, y0], [tw, th]);
                    this.resolve(&raster, &mut scratch, rows, tile, background, &format);
                }
                memory::fence();
            });
    }

    /// Writes the pixels of the tile (origin, size) into the band `rows`.
    fn resolve<F: PixelFormat>(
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
    fn resolve_colours<F: PixelFormat>(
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
    fn resolve_samples<F: PixelFormat>(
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
    fn resolve_rows<F: PixelFormat>(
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

    /// L_o (into red, green and blue arrays) of the points given as the
    /// arrays of the x, y, z of their positions and of their normals,
    /// with materials `tags`: runs of eight-point groups of one material
    /// that has a form over lanes in lanes, the other groups through
    /// [`Rasterizer::shade_points`]. All arrays hold at least `tags.len()`
    /// rounded up to a multiple of eight values.
    fn shade_lanes(&self, values: [&[f32]; 6], tags: &[u32], out: [&mut [f32]; 3]) {
        let groups = tags.len().div_ceil(WIDTH);
        // The material of group g, if all its points share one that has a
        // form over lanes.
        let lane_material = |g: usize| {
            let tags = &tags[g * WIDTH..tags.len().min((g + 1) * WIDTH)];
            let m = tags[0];
            let packets = self.packets.as_ref()?;
            (packets.supports(m) && tags.iter().all(|&t| t == m)).then_some(m)
        };
        let [r, gr, b] = out;
        let mut g = 0;
        while g < groups {
            if let (Some(material), Some(packets)) = (lane_material(g), &self.packets) {
                let end = (g + 1..groups)
                    .find(|&h| lane_material(h) != Some(material))
                    .unwrap_or(groups);
                let range = g * WIDTH..end * WIDTH;
                let arrays = |k: usize| &values[k][range.clone()];
                packets.shade_arrays(
                    material,
                    [arrays(0), arrays(1), arrays(2)],
                    [arrays(3), arrays(4), arrays(5)],
                    [
                        &mut r[range.clone()],
                        &mut gr[range.clone()],
                        &mut b[range.clone()],
                    ],
                );
                g = end;
                continue;
            }
            let (i, count) = (g * WIDTH, WIDTH.min(tags.len() - g * WIDTH));
            let point = |k: usize| {
                let v = |j: usize| values[j][i + k];
                ShadePoint {
                    p: Vec3::new(v(0), v(1), v(2)),
                    n: Vec3::new(v(3), v(4), v(5)),
                    material: tags[i + k],
                }
            };
            let points: [ShadePoint; WIDTH] = std::array::from_fn(|k| point(k.min(count - 1)));
            let mut l = [Rgb::BLACK; WIDTH];
            self.shade_points(&points[..count], &mut l[..count]);
            for (k, l) in l[..count].iter().enumerate() {
                [r[i + k], gr[i + k], b[i + k]] = [l.r, l.g, l.b];
            }
            g += 1;
        }
    }

    /// Triangle `id` set up to interpolate the values `of` its vertices,
    /// from `cache` if it is there.
    #[inline(always)]
    fn corners_cached<'c, const N: usize>(
        &self,
        cache: &'c mut CornerCache<N>,
        id: TriangleId,
        of: impl Fn(usize) -> [f32; N],
    ) -> &'c Corners<N> {
        cache.get(id, || self.corners(id, of))
    }

    /// Vertex `v`'s colour, as Gouraud shading interpolates it.
    #[inline(always)]
    fn colour_of(&self, v: usize) -> [f32; 3] {
        self.colours[v].to_array()
    }

    /// Vertex `v`'s position and normal, as Phong shading interpolates them.
    #[inline(always)]
    fn surface_of(&self, v: usize) -> [f32; 6] {
        let (p, n) = (self.mesh.positions[v], self.mesh.normals[v]);
        [p.x, p.y, p.z, n.x, n.y, n.z]
    }

    /// The per-frame lighting of flat polygons or Gouraud vertices.
    fn light(&mut self) {
        let shading = self.settings.shading;
        if shading == ShadingMode::Phong {
            return;
        }
        if self.lit.as_ref().is_none_or(|(mode, _)| *mode != shading) {
            self.lit = Some((shading, self.lit_points(shading)));
        }
        let mut colours = std::mem::take(&mut self.colours);
        let lit = &self.lit.as_ref().unwrap().1;
        let clamp = shading == ShadingMode::Gouraud && self.settings.clamp_vertex_colours;
        // Every colour is written below: resized, not cleared.
        colours.resize(lit.len, Rgb::BLACK);
        colours
            .par_chunks_mut(LIGHT_CHUNK)
            .enumerate()
            .for_each(|(chunk, out)| {
                let points = chunk * LIGHT_CHUNK..chunk * LIGHT_CHUNK + out.len();
                let lanes = points.start..points.end.next_multiple_of(WIDTH);
                let values = lit.arrays().map(|v| &v[lanes.clone()]);
                let mut l = [[0.0; LIGHT_CHUNK]; 3];
                let [r, g, b] = &mut l;
                self.shade_lanes(values, &lit.tags[points], [r, g, b]);
                for (k, c) in out.iter_mut().enumerate() {
                    *c = Rgb::new(l[0][k], l[1][k], l[2][k]);
                    if clamp {
                        *c = c.map(|x| x.clamp(0.0, 1.0));
                    }
                }
            });
        self.colours = colours;
    }

    /// The points flat shading (polygon centroids with face normals) or
    /// Gouraud shading (vertices with vertex normals) lights.
    fn lit_points(&self, shading: ShadingMode) -> SurfaceLanes {
        let mesh = &self.mesh;
        if shading == ShadingMode::Flat {
            SurfaceLanes::of(mesh.polygons.len(), |k| {
                let p = &mesh.polygons[k];
                ShadePoint {
                    p: p.centroid,
                    n: p.normal,
                    material: p.material,
                }
            })
        } else {
            SurfaceLanes::of(mesh.positions.len(), |k| ShadePoint {
                p: mesh.positions[k],
                n: mesh.normals[k],
                material: self.vertex_material[k],
            })
        }
    }

    /// The bin and the screen triangle of the id a tile keeps.
    #[inline]
    fn screen_triangle(&self, id: TriangleId) -> (&Bin, &ScreenTriangle) {
        let bin = &self.bins[self.bins.partition_point(|b| b.base <= id) - 1];
        (bin, &bin.triangles[(id - bin.base) as usize])
    }

    /// The colours of screen triangle `t` (of `bin`, under `id`) as flat
    /// (its polygon's colour) or Gouraud shading (its vertex colours,
    /// interpolated) paints them.
    fn planes(&self, bin: &Bin, t: &ScreenTriangle, id: TriangleId) -> Planes {
        if self.settings.shading == ShadingMode::Flat {
            let polygon = self.mesh.triangle_polygon[t.triangle as usize];
            Planes::constant(self.colours[polygon as usize].to_array())
        } else {
            self.corners_of(bin, t, id, |v| self.colour_of(v)).planes()
        }
    }

    /// Calls `f` with the fixed-point position and the triangle id of every
    /// covered sample of the tile, in sample order.
    fn each_seen(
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
    fn corners<const N: usize>(
        &self,
        id: TriangleId,
        of: impl Fn(usize) -> [f32; N],
    ) -> Corners<N> {
        let (bin, t) = self.screen_triangle(id);
        self.corners_of(bin, t, id, of)
    }

    /// [`Rasterizer::corners`] of screen triangle `t` of `bin`.
    #[inline]
    fn corners_of<const N: usize>(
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

    /// Vertex transform, clipping, setup and binning, in parallel chunks of
    /// triangles kept in draw order.
    fn bin(&mut self) {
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

/// Renders the scene with the rasterizer and its `[render]` settings.
pub fn render(scene: &Scene) -> Film {
    let s = &scene.settings;
    let [rings, segments] = s.raster.tessellation;
    let mut r = Rasterizer::new(scene, s.raster, rings, segments);
    let (w, h) = (scene.camera.width, scene.camera.height);
    let mut image = vec![Rgb::BLACK; (w * h) as usize];
    r.frame(&mut image, |l| l);
    let mut film = Film::new(w, h);
    for (i, l) in image.iter().enumerate() {
        film.add_sample(i as u32 % w, i as u32 / w, *l);
    }
    film
}

#[cfg(test)]
mod tests;
