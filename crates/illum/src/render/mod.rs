//! Rendering a scene: the one place that picks the method a scene's
//! renderer kind runs ([`Renderer`]) and drives it over the image.
//!
//! The ray tracers render the film in square tiles ([`crate::film::TILE`])
//! that rayon renders in parallel, in passes of samples (`progressive`).
//! Every sample's random numbers are a pure function of (pixel, sample,
//! dimension, seed) and every pixel sums its own samples in order, so the
//! image is bit-identical for any number of threads. The rasterizer draws
//! the whole frame at once.

mod progressive;
mod tile;

use std::time::{Duration, Instant};

use crate::error::{Error, Result};
use crate::film::{Film, Part};
use crate::scene::{Geometry, RendererKind, Scene};
use crate::trace::path_lanes;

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

/// The method a render runs, picked once from the scene's settings.
#[derive(Clone, Copy)]
pub enum Renderer {
    /// The direct renderer, camera sample after camera sample.
    Direct,
    /// The path tracer, camera sample after camera sample.
    Path,
    /// The path tracer, eight camera samples at a time (the same bits as
    /// one by one; used where a Lambert surface lets the lanes help).
    PathInLanes,
    /// The rasterizer: the whole frame at once, in RGB.
    Raster,
}

impl Renderer {
    /// The method for `scene`'s renderer kind and colour mode.
    pub fn of(scene: &Scene) -> Self {
        let s = &scene.settings;
        match s.renderer {
            RendererKind::Direct => Self::Direct,
            RendererKind::Path if !s.spectral && path_lanes::help(scene) => Self::PathInLanes,
            RendererKind::Path => Self::Path,
            RendererKind::Raster => Self::Raster,
        }
    }
}

/// Renders the scene with the renderer and sample count of its settings.
/// `progress(done, total)` is called from worker threads as tiles finish,
/// counting samples.
pub fn render(scene: &Scene, progress: &(dyn Fn(u64, u64) + Sync)) -> Result<(Film, RenderStats)> {
    render_part(scene, Part::WHOLE, progress)
}

/// The memory a render of `scene` takes beyond the scene itself, about
/// [bytes]: per pixel, the films of the tiles and of the whole image and the
/// image written; for the rasterizer also its triangles (every mesh, and
/// spheres and disks tessellated). Measured peaks: 64 B per pixel for the
/// ray tracers, 48 B for the rasterizer (default scene, 2048² and 4096²
/// pixels), 123 B per rasterized triangle (a sphere of 4096 × 4096); with
/// a margin, 80 B, 64 B and 128 B.
pub fn memory_estimate(scene: &Scene) -> u64 {
    let pixels = scene.camera.width as u64 * scene.camera.height as u64;
    match Renderer::of(scene) {
        Renderer::Raster => {
            let [rings, segments] = scene.settings.raster.tessellation.map(u64::from);
            let triangles: u64 = scene
                .objects
                .iter()
                .map(|o| match &o.geometry {
                    Geometry::Mesh(m) => m.triangle_count() as u64,
                    Geometry::Sphere(_) | Geometry::Disk(_) => 2 * rings * segments,
                })
                .sum();
            pixels * 64 + triangles * 128
        }
        _ => pixels * 80,
    }
}

/// An error if a render of `scene` would take more than `available` bytes
/// ([`memory_estimate`]): it is refused before it starts rather than
/// killed by the system halfway.
pub fn check_memory(scene: &Scene, available: u64) -> Result<()> {
    let need = memory_estimate(scene);
    if need > available {
        let gib = |b: u64| b as f64 / (1u64 << 30) as f64;
        return Err(Error::invalid(
            "memory",
            format!(
                "this render ({}x{}, {}) takes about {:.1} GiB, more than the {:.1} GiB of memory available",
                scene.camera.width,
                scene.camera.height,
                <&str>::from(scene.settings.renderer),
                gib(need),
                gib(available)
            ),
        ));
    }
    Ok(())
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
) -> Result<(Film, RenderStats)> {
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
/// The rasterizer draws the whole frame in one pass: it renders no part
/// of an image and resumes no render (an error says so), and it checks
/// `stop` once, before the frame; a frame is its only pass, so there is
/// no checkpoint between passes. It renders in RGB only.
pub fn render_progressive(
    scene: &Scene,
    options: &Progressive,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<(Film, RenderStats)> {
    if let Some(film) = options.resume {
        let (w, h) = (scene.camera.width, scene.camera.height);
        if (film.width, film.height) != (w, h) {
            return Err(Error::invalid(
                "resume",
                format!(
                    "the film is {}x{}, the image {w}x{h}",
                    film.width, film.height
                ),
            ));
        }
        if film.taken_max() > scene.settings.spp {
            return Err(Error::invalid(
                "resume",
                format!(
                    "the film has more samples in a pixel than the {} spp",
                    scene.settings.spp
                ),
            ));
        }
    }
    match Renderer::of(scene) {
        Renderer::Raster => render_frame(scene, options, progress),
        renderer => Ok(progressive::render_tiles(
            scene, renderer, options, progress,
        )),
    }
}

/// [`render_progressive`] by the rasterizer.
fn render_frame(
    scene: &Scene,
    options: &Progressive,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<(Film, RenderStats)> {
    let unable = |field: &str, what: &str| {
        Err(Error::invalid(
            field,
            format!("the rasterizer draws whole frames at once: it {what}"),
        ))
    };
    if options.part != Part::WHOLE {
        return unable("part", "renders no part of an image");
    }
    if options.resume.is_some() {
        return unable("resume", "resumes no render");
    }
    if scene.settings.spectral {
        return unable("spectral", "renders in RGB only");
    }
    let start = Instant::now();
    let (w, h) = (scene.camera.width, scene.camera.height);
    if options.stop.now(start) {
        let stats = RenderStats {
            rays: 0,
            samples: 0,
            elapsed: start.elapsed(),
        };
        return Ok((Film::new(w, h), stats));
    }
    let film = crate::raster::render(scene);
    let samples = w as u64 * h as u64 * scene.settings.spp as u64;
    progress(samples, samples);
    let stats = RenderStats {
        rays: 0,
        samples,
        elapsed: start.elapsed(),
    };
    Ok((film, stats))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SamplerKind;
    use crate::sampling::Strata;
    use crate::scene::default_scene;
    use std::sync::atomic::{AtomicU64, Ordering};

    fn render_with_threads(scene: &Scene, threads: usize) -> Film {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| render(scene, &|_, _| {}).unwrap().0)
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
        scene.settings.trace.rr_depth = 2;
        for kind in [SamplerKind::Independent, SamplerKind::Sobol] {
            scene.settings.sampler = kind;
            let (mut lanes, mut one) = (Film::new(24, 16), Film::new(24, 16));
            // Two passes, the second over a tile that has samples already.
            for samples in [0..1, 0..3] {
                let pass = |film| tile::Pass {
                    strata: Strata::new(scene.settings.spp),
                    origin: [8, 16],
                    samples: samples.clone(),
                    film,
                };
                let a = tile::in_lanes(&scene, pass(&mut lanes));
                let b = tile::one_by_one(&scene, crate::trace::path::radiance, pass(&mut one));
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
    fn a_render_larger_than_the_memory_available_is_refused() {
        let mut scene = default_scene().unwrap();
        scene.camera = scene.camera.with_resolution(8192, 8192).unwrap();
        // 8192² pixels of 80 B: 5 GiB.
        let e = check_memory(&scene, 4 << 30).unwrap_err().to_string();
        assert!(
            e.contains("takes about 5.0 GiB, more than the 4.0 GiB"),
            "{e}"
        );
        assert!(check_memory(&scene, 6 << 30).is_ok());
        // The rasterizer: 8192² pixels of 64 B and the spheres (the meshes
        // dropped) of 2 · 4096 · 4096 triangles of 128 B: 4 GiB each.
        scene.settings.renderer = RendererKind::Raster;
        scene.settings.raster.tessellation = [4096, 4096];
        scene
            .objects
            .retain(|o| matches!(o.geometry, Geometry::Sphere(_)));
        let spheres = scene.objects.len() as u64;
        assert!(spheres > 0);
        assert_eq!(memory_estimate(&scene), (4 << 30) * (1 + spheres));
    }

    #[test]
    fn a_resumed_film_must_fit_the_image_and_its_spp() {
        let mut scene = default_scene().unwrap();
        scene.camera = scene.camera.with_resolution(8, 4).unwrap();
        scene.settings.spp = 2;
        let resume = |film: &Film| {
            let options = Progressive {
                resume: Some(film),
                ..Progressive::default()
            };
            render_progressive(&scene, &options, &|_, _| {}).map(|_| ())
        };
        // A smaller film was cropped out of its bounds.
        let e = resume(&Film::new(4, 4)).unwrap_err().to_string();
        assert!(e.contains("the film is 4x4, the image 8x4"), "{e}");
        let (three, _) = {
            let mut s = scene.clone();
            s.settings.spp = 3;
            render(&s, &|_, _| {}).unwrap()
        };
        let e = resume(&three).unwrap_err().to_string();
        assert!(e.contains("more samples in a pixel than the 2 spp"), "{e}");
        let (one, _) = {
            let mut s = scene.clone();
            s.settings.spp = 1;
            render(&s, &|_, _| {}).unwrap()
        };
        assert!(resume(&one).is_ok());
    }

    #[test]
    fn a_stopped_render_keeps_the_samples_taken_and_a_full_one_all() {
        let mut scene = default_scene().unwrap();
        scene.camera = scene.camera.with_resolution(64, 32).unwrap();
        scene.settings.spp = 40; // passes of 3 samples
        let (full, stats) = render(&scene, &|_, _| {}).unwrap();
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
        let (part, stats) = render_progressive(&scene, &options, &|_, _| {}).unwrap();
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
            render_progressive(&scene, &options, &|_, _| {})
                .unwrap()
                .1
                .samples,
            0
        );
        // Resumed from the stopped render: the bits of the uninterrupted one.
        let resumed = Progressive {
            resume: Some(&part),
            ..Progressive::default()
        };
        let (done, stats) = render_progressive(&scene, &resumed, &|_, _| {}).unwrap();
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

    #[test]
    fn the_rasterizer_refuses_what_it_cannot_do_and_honours_a_stop() {
        let mut scene = default_scene().unwrap();
        scene.camera = scene.camera.with_resolution(32, 20).unwrap();
        scene.settings.renderer = RendererKind::Raster;
        let refused = |options: &Progressive, scene: &Scene| match render_progressive(
            scene,
            options,
            &|_, _| {},
        ) {
            Err(Error::Invalid { field, .. }) => field,
            other => panic!("{:?}", other.map(|(_, s)| s)),
        };
        let part = Progressive {
            part: Part { index: 1, count: 3 },
            ..Progressive::default()
        };
        assert_eq!(refused(&part, &scene), "part");
        let film = Film::new(32, 20);
        let resume = Progressive {
            resume: Some(&film),
            ..Progressive::default()
        };
        assert_eq!(refused(&resume, &scene), "resume");
        let mut spectral = scene.clone();
        spectral.settings.spectral = true;
        assert_eq!(refused(&Progressive::default(), &spectral), "spectral");
        // Stopped before the frame: no samples; else every pixel's.
        let stopped = Progressive {
            stop: Stop {
                time_limit: Some(Duration::ZERO),
                interrupted: &|| false,
            },
            ..Progressive::default()
        };
        let (film, stats) = render_progressive(&scene, &stopped, &|_, _| {}).unwrap();
        assert_eq!((stats.samples, film.sample_count()), (0, 0));
        let (film, stats) = render(&scene, &|_, _| {}).unwrap();
        assert_eq!(stats.samples, 32 * 20 * scene.settings.spp as u64);
        assert_eq!(film.sample_count(), 32 * 20);
    }
}
