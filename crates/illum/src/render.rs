//! Running a renderer over the image: the film is cut into square tiles that
//! rayon renders in parallel. Every sample's random numbers are a pure
//! function of (pixel, sample, dimension, seed) and every pixel sums its own
//! samples in order, so the image is bit-identical for any number of threads.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use glam::Vec2;
use rayon::prelude::*;

use crate::film::Film;
use crate::sampling::PixelSampler;
use crate::scene::{RendererKind, Scene};
use crate::shade::{RayCount, Shading};
use crate::spectral::SpectralScene;
use crate::spectrum::{SampledWavelengths, estimate};
use crate::trace::direct;

/// Tile side in pixels.
pub const TILE: u32 = 32;

/// What a render did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderStats {
    /// Rays traced: camera rays and shadow rays.
    pub rays: u64,
    /// Camera samples taken.
    pub samples: u64,
    pub elapsed: Duration,
}

impl RenderStats {
    pub fn rays_per_second(&self) -> f64 {
        self.rays as f64 / self.elapsed.as_secs_f64().max(1e-9)
    }
}

/// Renders the scene with the renderer and sample count of its settings.
/// `progress(done, total)` is called from worker threads as tiles finish,
/// counting pixels.
pub fn render(scene: &Scene, progress: &(dyn Fn(u64, u64) + Sync)) -> (Film, RenderStats) {
    render_part(scene, Part::WHOLE, progress)
}

/// Part `index` of `count` of an image: a band of whole rows of tiles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Part {
    pub index: u32,
    pub count: u32,
}

impl Part {
    pub const WHOLE: Self = Self { index: 0, count: 1 };

    /// The rows [y0, y1) of an image of `height` rows this part renders:
    /// tile rows ⌊i R / N⌋ .. ⌊(i + 1) R / N⌋ of the R = ⌈height / TILE⌉.
    pub fn rows(&self, height: u32) -> (u32, u32) {
        let r = height.div_ceil(TILE) as u64;
        let band = |i: u64| ((i * r / self.count as u64) as u32 * TILE).min(height);
        (band(self.index as u64), band(self.index as u64 + 1))
    }
}

/// Renders only the rows of `part` (the others stay black, with no
/// samples); every pixel gets the same bits as in the whole render, since
/// its samples do not depend on which tiles are rendered.
pub fn render_part(
    scene: &Scene,
    part: Part,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> (Film, RenderStats) {
    if scene.settings.renderer == RendererKind::Raster {
        return crate::raster::render(scene);
    }
    let start = Instant::now();
    let cam = &scene.camera;
    let (w, h) = (cam.width, cam.height);
    let (y0, y1) = part.rows(h);
    let tiles: Vec<(u32, u32)> = (y0 / TILE..y1.div_ceil(TILE))
        .flat_map(|ty| (0..w.div_ceil(TILE)).map(move |tx| (tx * TILE, ty * TILE)))
        .collect();
    let total = w as u64 * (y1 - y0) as u64;
    let done = AtomicU64::new(0);
    let results: Vec<(Film, u64)> = tiles
        .par_iter()
        .map(|&(x0, y0)| {
            let (tw, th) = (TILE.min(w - x0), TILE.min(h - y0));
            let mut tile = Film::new(tw, th);
            let rays = render_tile(scene, x0, y0, &mut tile);
            let n =
                done.fetch_add(tw as u64 * th as u64, Ordering::Relaxed) + tw as u64 * th as u64;
            progress(n, total);
            (tile, rays)
        })
        .collect();
    let mut film = Film::new(w, h);
    let mut rays = 0;
    for (&(x0, y0), (tile, r)) in tiles.iter().zip(&results) {
        film.merge_tile(x0, y0, tile);
        rays += r;
    }
    let samples = total * scene.settings.spp as u64;
    (
        film,
        RenderStats {
            rays,
            samples,
            elapsed: start.elapsed(),
        },
    )
}

/// The radiance of one camera sample with the scene's renderer.
fn radiance(
    scene: &Scene,
    shading: &Shading,
    ray: &crate::geometry::Ray,
    sampler: &mut PixelSampler,
    rays: &mut RayCount,
) -> crate::spectrum::Spectrum {
    match scene.settings.renderer {
        RendererKind::Direct => direct::radiance(scene, shading, ray, sampler, rays),
        RendererKind::Path => crate::trace::path::radiance(scene, shading, ray, sampler, rays),
        RendererKind::Raster => unreachable!("the rasterizer does not trace camera rays"),
    }
}

/// Renders all samples of the pixels of one tile; returns the rays traced.
fn render_tile(scene: &Scene, x0: u32, y0: u32, tile: &mut Film) -> u64 {
    let spp = scene.settings.spp;
    let seed = scene.settings.seed;
    let width = scene.camera.width as u64;
    let mut rays = RayCount::default();
    let rgb = Shading::of(scene);
    let mut spectral = SpectralScene::default();
    for ty in 0..tile.height {
        for tx in 0..tile.width {
            let (x, y) = (x0 + tx, y0 + ty);
            let pixel = y as u64 * width + x as u64;
            for s in 0..spp {
                let mut sampler =
                    PixelSampler::new(seed, pixel, s, spp).with_kind(scene.settings.sampler);
                let film_point = Vec2::new(x as f32, y as f32) + sampler.pixel_offset();
                let ray = scene.camera.ray(film_point);
                let l = if scene.settings.spectral {
                    let w = SampledWavelengths::visible(sampler.next_1d() as f64);
                    spectral.update(scene, &w);
                    let v = radiance(scene, &spectral.shading(), &ray, &mut sampler, &mut rays);
                    estimate::to_rgb([v.r as f64, v.g as f64, v.b as f64], &w)
                } else {
                    radiance(scene, &rgb, &ray, &mut sampler, &mut rays)
                };
                tile.add_sample(tx, ty, l);
            }
        }
    }
    rays.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::default_scene;

    fn render_with_threads(scene: &Scene, threads: usize) -> Film {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| render(scene, &|_, _| {}).0)
    }

    #[test]
    fn same_bits_for_any_thread_count_and_no_non_finite_pixel() {
        let mut scene = default_scene().unwrap();
        scene.camera = scene.camera.with_resolution(64, 40).unwrap();
        scene.settings.spp = 3;
        let one = render_with_threads(&scene, 1);
        let two = render_with_threads(&scene, 2);
        let three = render_with_threads(&scene, 3);
        let bits = |f: &Film| {
            f.pixels()
                .iter()
                .flat_map(|p| p.to_array().map(f32::to_bits))
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&one), bits(&two));
        assert_eq!(bits(&one), bits(&three));
        assert!(one.pixels().iter().all(|p| p.is_finite()));
        assert_eq!(one.rejected, 0);
        assert_eq!(one.sample_count(), 64 * 40 * 3);
        // The image is not empty: the lit scene has bright and dark pixels.
        let max = one
            .pixels()
            .iter()
            .map(|p| p.max_component())
            .fold(0.0, f32::max);
        assert!(max > 0.2, "{max}");
    }

    #[test]
    fn spectral_renders_are_deterministic_finite_and_close_to_rgb() {
        let mut scene = crate::scene::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/models.toml"
        )))
        .unwrap();
        scene.camera = scene.camera.with_resolution(48, 16).unwrap();
        scene.settings.spp = 8;
        let rgb = render_with_threads(&scene, 2);
        scene.settings.spectral = true;
        let one = render_with_threads(&scene, 1);
        let two = render_with_threads(&scene, 2);
        assert_eq!(one, two);
        assert!(one.pixels().iter().all(|p| p.is_finite()) && one.rejected == 0);
        // Same scene, same mean brightness within a few percent.
        let mean = |f: &Film| f.pixels().iter().map(|p| p.luminance() as f64).sum::<f64>();
        assert!(
            (mean(&one) / mean(&rgb) - 1.0).abs() < 0.05,
            "{} vs {}",
            mean(&one),
            mean(&rgb)
        );
    }

    #[test]
    fn a_different_seed_changes_the_noise_only() {
        let mut scene = default_scene().unwrap();
        scene.camera = scene.camera.with_resolution(32, 20).unwrap();
        scene.settings.spp = 4;
        let a = render_with_threads(&scene, 2);
        scene.settings.seed = 1;
        let b = render_with_threads(&scene, 2);
        assert_ne!(a.pixels(), b.pixels());
        let mean = |f: &Film| f.pixels().iter().map(|p| p.luminance() as f64).sum::<f64>() / 640.0;
        assert!((mean(&a) - mean(&b)).abs() < 0.02 * mean(&a));
    }
}
