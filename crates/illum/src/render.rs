//! Running a renderer over the image: the film is cut into square tiles that
//! rayon renders in parallel. Every sample's random numbers are a pure
//! function of (pixel, sample, dimension, seed) and every pixel sums its own
//! samples in order, so the image is bit-identical for any number of threads.

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex};
use std::time::{Duration, Instant};

use glam::Vec2;

use crate::film::Film;
use crate::sampling::{PixelSampler, Strata};
use crate::scene::{RendererKind, Scene};
use crate::shade::{RayCount, Shading};
use crate::spectral::SpectralScene;
use crate::spectrum::{SampledWavelengths, estimate};
use crate::trace::{direct, path_lanes};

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

/// When to end a render before all its samples are taken.
#[derive(Clone, Copy)]
pub struct Stop<'a> {
    /// Start no more work once this much time has passed.
    pub time_limit: Option<Duration>,
    /// Start no more work once this returns true (e.g. after Ctrl-C).
    pub interrupted: &'a (dyn Fn() -> bool + Sync),
}

impl Stop<'_> {
    pub const NEVER: Stop<'static> = Stop {
        time_limit: None,
        interrupted: &|| false,
    };

    fn now(&self, start: Instant) -> bool {
        (self.interrupted)() || self.time_limit.is_some_and(|t| start.elapsed() >= t)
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
    let options = Progressive {
        part,
        ..Progressive::default()
    };
    render_progressive(scene, &options, progress)
}

/// How a progressive render runs.
#[derive(Clone, Copy)]
pub struct Progressive<'a> {
    pub part: Part,
    pub stop: Stop<'a>,
    /// Continue this accumulation (from a checkpoint of the same scene,
    /// spp and seed): each pixel goes on from the samples it has taken.
    pub resume: Option<&'a Film>,
    /// Called with the accumulation so far after a pass, at most once per
    /// interval (for checkpoints).
    pub checkpoint: Option<(Duration, &'a Save<'a>)>,
}

/// What receives a checkpoint's film.
pub type Save<'a> = dyn Fn(&Film) + Sync + 'a;

impl Default for Progressive<'_> {
    fn default() -> Self {
        Self {
            part: Part::WHOLE,
            stop: Stop::NEVER,
            resume: None,
            checkpoint: None,
        }
    }
}

/// Renders the rows of `part` in passes of samples (every pixel's samples
/// 0..k, then k..2k, …, each pixel adding its samples in order, so a
/// complete render has the bits of a single pass), until all `spp` are
/// taken or `stop` says so; a tile already started is finished. The
/// stats count the samples taken. `progress(done, total)` counts samples.
///
/// The threads take the tiles' passes in order, pass 0 of every tile,
/// then pass 1, …, one at a time; a tile's pass waits for its previous
/// one. So no thread waits for the others at the end of a pass: it goes
/// on with the next pass's first tiles.
pub fn render_progressive(
    scene: &Scene,
    options: &Progressive,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> (Film, RenderStats) {
    let (part, stop) = (options.part, options.stop);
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
    let spp = scene.settings.spp;
    let total = w as u64 * (y1 - y0) as u64 * spp as u64;
    let states: Vec<(Mutex<TileState>, Condvar)> = tiles
        .iter()
        .map(|&(x0, y0)| {
            let (tw, th) = (TILE.min(w - x0), TILE.min(h - y0));
            let film = match options.resume {
                Some(r) => r.crop(x0, y0, tw, th),
                None => Film::new(tw, th),
            };
            let state = TileState {
                film,
                rays: 0,
                passes: 0,
            };
            (Mutex::new(state), Condvar::new())
        })
        .collect();
    let lock = |t: usize| states[t].0.lock().expect("a tile's lock");
    let taken = || -> u64 { (0..tiles.len()).map(|t| lock(t).film.taken_total()).sum() };
    let done = AtomicU64::new(taken());
    let assemble = || {
        let mut film = Film::new(w, h);
        for (t, &(x0, y0)) in tiles.iter().enumerate() {
            film.merge_tile(x0, y0, &lock(t).film);
        }
        film
    };
    // Passes of at most 16 samples per pixel: a stop waits at most for the
    // tiles in progress.
    let pass = spp.div_ceil(16).clamp(1, 16);
    let strata = Strata::new(spp);
    let passes = spp.div_ceil(pass) as usize;
    let jobs = passes * tiles.len();
    let next = AtomicUsize::new(0);
    // Per pass, its tiles done (a checkpoint is taken after a whole pass).
    let finished: Vec<AtomicUsize> = (0..passes).map(|_| AtomicUsize::new(0)).collect();
    let last_checkpoint = Mutex::new(Instant::now());
    let work = || {
        while !stop.now(start) {
            let job = next.fetch_add(1, Ordering::Relaxed);
            if job >= jobs {
                return;
            }
            let (k, t) = (job / tiles.len(), job % tiles.len());
            let (x0, y0) = tiles[t];
            let (_, turn) = &states[t];
            let mut state = lock(t);
            while state.passes < k {
                state = turn.wait(state).expect("a tile's lock");
            }
            let s0 = k as u32 * pass;
            let samples = s0..(s0 + pass).min(spp);
            let (r, n) = render_tile(scene, strata, x0, y0, samples, &mut state.film);
            state.rays += r;
            state.passes += 1;
            drop(state);
            turn.notify_all();
            progress(done.fetch_add(n, Ordering::Relaxed) + n, total);
            if let Some((interval, save)) = options.checkpoint
                && finished[k].fetch_add(1, Ordering::AcqRel) + 1 == tiles.len()
                && k + 1 < passes
            {
                let mut last = last_checkpoint.lock().expect("the checkpoint's lock");
                if last.elapsed() >= interval {
                    save(&assemble());
                    *last = Instant::now();
                }
            }
        }
    };
    rayon::scope(|s| {
        for _ in 0..rayon::current_num_threads() {
            s.spawn(|_| work());
        }
    });
    let film = assemble();
    let rays = (0..tiles.len()).map(|t| lock(t).rays).sum();
    let samples = taken();
    (
        film,
        RenderStats {
            rays,
            samples,
            elapsed: start.elapsed(),
        },
    )
}

/// A tile's accumulation, the rays traced for it and its passes done.
struct TileState {
    film: Film,
    rays: u64,
    passes: usize,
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

/// Renders samples `samples` of the pixels of one tile (each pixel from the
/// samples it has already taken on; `strata`: the pixels' stratification of
/// the scene's spp); returns the rays traced and the samples taken.
fn render_tile(
    scene: &Scene,
    strata: Strata,
    x0: u32,
    y0: u32,
    samples: std::ops::Range<u32>,
    tile: &mut Film,
) -> (u64, u64) {
    let path = scene.settings.renderer == RendererKind::Path;
    if path && !scene.settings.spectral && path_lanes::help(scene) {
        return render_tile_in_lanes(scene, strata, x0, y0, samples, tile);
    }
    render_tile_one_by_one(scene, strata, x0, y0, samples, tile)
}

/// The pixels of a tile, each with the samples of `samples` it still has to
/// take, in the order they are added to it: (x, y) in the tile and the
/// samples' numbers.
fn tile_pixels(
    tile: &Film,
    samples: std::ops::Range<u32>,
) -> impl Iterator<Item = (u32, u32, std::ops::Range<u32>)> + '_ {
    (0..tile.height).flat_map(move |ty| {
        let samples = samples.clone();
        (0..tile.width).map(move |tx| (tx, ty, samples.start.max(tile.taken(tx, ty))..samples.end))
    })
}

/// Camera sample `s` of pixel (x, y), whose samples are stratified in
/// `strata`: its camera ray and its sampler.
#[inline(always)]
fn camera_sample(
    scene: &Scene,
    strata: Strata,
    x: u32,
    y: u32,
    s: u32,
) -> (crate::geometry::Ray, PixelSampler) {
    let pixel = y as u64 * scene.camera.width as u64 + x as u64;
    let sampler = PixelSampler::in_strata(scene.settings.seed, pixel, s, strata)
        .with_kind(scene.settings.sampler);
    let film_point = Vec2::new(x as f32, y as f32) + sampler.pixel_offset();
    (scene.camera.ray(film_point), sampler)
}

/// [`render_tile`] one camera sample after the other.
fn render_tile_one_by_one(
    scene: &Scene,
    strata: Strata,
    x0: u32,
    y0: u32,
    samples: std::ops::Range<u32>,
    tile: &mut Film,
) -> (u64, u64) {
    let mut rays = RayCount::default();
    let rgb = Shading::of(scene);
    let mut spectral = SpectralScene::default();
    let mut taken = 0;
    let pixels: Vec<_> = tile_pixels(tile, samples).collect();
    for (tx, ty, samples) in pixels {
        taken += samples.len() as u64;
        for s in samples {
            let (ray, mut sampler) = camera_sample(scene, strata, x0 + tx, y0 + ty, s);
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
    (rays.0, taken)
}

/// [`render_tile`] by the path tracer in lanes (which computes each camera
/// sample's radiance as the path tracer one by one does): the same samples,
/// drawn and added to the film in the same order, so the same bits.
fn render_tile_in_lanes(
    scene: &Scene,
    strata: Strata,
    x0: u32,
    y0: u32,
    samples: std::ops::Range<u32>,
    tile: &mut Film,
) -> (u64, u64) {
    // (A plain loop into a vector of the right size: collecting the
    // flattened iterator grew it step by step.)
    let mut jobs = Vec::with_capacity(tile.width as usize * tile.height as usize * samples.len());
    for (tx, ty, samples) in tile_pixels(tile, samples) {
        jobs.extend(samples.map(|s| (tx, ty, s)));
    }
    let start = |job: usize| {
        let (tx, ty, s) = jobs[job];
        camera_sample(scene, strata, x0 + tx, y0 + ty, s)
    };
    let mut l = vec![crate::spectrum::Spectrum::BLACK; jobs.len()];
    let mut rays = RayCount::default();
    let shading = Shading::of(scene);
    path_lanes::render_jobs(
        scene,
        &shading,
        jobs.len(),
        start,
        |job, v| l[job] = v,
        &mut rays,
    );
    for (&(tx, ty, _), l) in jobs.iter().zip(l) {
        tile.add_sample(tx, ty, l);
    }
    (rays.0, jobs.len() as u64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SamplerKind;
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
    fn the_path_tracer_in_lanes_fills_a_tile_with_the_bits_of_the_one_by_one_path_tracer() {
        let mut scene = crate::scene::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/cornell-box.toml"
        )))
        .unwrap();
        scene.settings.renderer = RendererKind::Path;
        scene.camera = scene.camera.with_resolution(40, 40).unwrap();
        scene.settings.spp = 3;
        // Russian roulette from the second segment on, to end paths early
        // and often; and both samplers.
        scene.settings.rr_depth = 2;
        for kind in [SamplerKind::Independent, SamplerKind::Sobol] {
            scene.settings.sampler = kind;
            let (mut lanes, mut one) = (Film::new(24, 16), Film::new(24, 16));
            // Two passes, the second over a tile that has samples already.
            for samples in [0..1, 0..3] {
                let strata = Strata::new(scene.settings.spp);
                let a = render_tile_in_lanes(&scene, strata, 8, 16, samples.clone(), &mut lanes);
                let b = render_tile_one_by_one(&scene, strata, 8, 16, samples, &mut one);
                assert_eq!(a, b, "rays and samples");
            }
            let bits = |f: &Film| {
                f.pixels()
                    .iter()
                    .flat_map(|p| p.to_array().map(f32::to_bits))
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&lanes), bits(&one), "{kind:?}");
            assert_eq!(lanes.sample_count(), 24 * 16 * 3);
        }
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
    fn a_stopped_render_keeps_the_samples_taken_and_a_full_one_all() {
        let mut scene = default_scene().unwrap();
        scene.camera = scene.camera.with_resolution(64, 32).unwrap();
        scene.settings.spp = 40; // passes of 3 samples
        let (full, stats) = render(&scene, &|_, _| {});
        assert_eq!(stats.samples, 64 * 32 * 40);
        // Stop after a few tiles: fewer samples, every pixel still finite.
        let calls = AtomicU64::new(0);
        let stop = Stop {
            time_limit: None,
            interrupted: &|| calls.fetch_add(1, Ordering::Relaxed) > 5,
        };
        let options = Progressive {
            stop,
            ..Progressive::default()
        };
        let (part, stats) = render_progressive(&scene, &options, &|_, _| {});
        assert!(
            stats.samples > 0 && stats.samples < 64 * 32 * 40,
            "{}",
            stats.samples
        );
        assert_eq!(part.sample_count(), stats.samples);
        assert!(part.pixels().iter().all(|p| p.is_finite()));
        assert_ne!(part.pixels(), full.pixels());
        // Stopped before anything: no samples at all.
        let never = Stop {
            time_limit: Some(Duration::ZERO),
            interrupted: &|| false,
        };
        let options = Progressive {
            stop: never,
            ..Progressive::default()
        };
        assert_eq!(
            render_progressive(&scene, &options, &|_, _| {}).1.samples,
            0
        );
        // Resumed from the stopped render: the bits of the uninterrupted one.
        let resumed = Progressive {
            resume: Some(&part),
            ..Progressive::default()
        };
        let (done, stats) = render_progressive(&scene, &resumed, &|_, _| {});
        assert_eq!(stats.samples, 64 * 32 * 40);
        assert_eq!(done, full, "resumed = uninterrupted, bit for bit");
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
