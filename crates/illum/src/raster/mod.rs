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
//!
//! The stages, one file each: [`setup`] (projection, clipping, fixed-point
//! triangles), `binning` (triangles into 64-pixel bins), `tile` (edge
//! functions and depth test in a bin), `resolve` (a drawn bin into
//! pixels), `lighting` (flat and Gouraud's per-frame lighting of polygons
//! and vertices), `shading` (the local model at the rasterizer's points)
//! with `packet` (its eight-lane form), `corners` (attribute
//! interpolation), `shadow` (shadow maps), `pixel` (output formats) and
//! `memory` (streaming stores); this file holds the [`Rasterizer`] and its
//! frame loop.

mod binning;
mod corners;
mod lighting;
mod memory;
pub mod mesh;
mod packet;
mod pixel;
mod resolve;
pub mod setup;
mod shading;
mod shadow;
mod tile;

pub use pixel::{PixelFormat, Rgba8};
pub use shadow::{ShadowMap, ShadowMaps};

use glam::Vec2;
use rayon::prelude::*;

use binning::Bin;
pub use mesh::{Polygon, RasterMesh, uv_sphere};
use packet::{Packets, SurfaceLanes};
use resolve::Scratch;
use setup::{Projection, ScreenVertex};
use tile::Paint;

use crate::film::Film;
use crate::sampling::{Strata, multi_jitter};
use crate::scene::{RasterSettings, Scene, ShadingMode};
use crate::shade::Shading;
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

/// How many triangles ahead a tile's drawing loop prefetches.
const PREFETCH: usize = 8;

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
