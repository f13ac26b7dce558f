//! One tile's samples: the camera samples of its pixels, one by one or in
//! lanes, added to the tile's film in order.

use std::ops::Range;

use glam::Vec2;

use super::Renderer;
use crate::film::Film;
use crate::geometry::Ray;
use crate::sampling::{PixelSampler, Strata};
use crate::scene::Scene;
use crate::shade::{RayCount, Shading};
use crate::spectral::SpectralScene;
use crate::spectrum::{SampledWavelengths, Spectrum, estimate};
use crate::trace::{direct, path, path_lanes};

/// One pass over one tile: samples `samples` of its pixels (each pixel
/// from the samples it has already taken on), stratified in `strata` (the
/// pixels' stratification of the scene's spp), added to `film`, the tile's
/// accumulation, whose top-left pixel is `origin` in the image.
pub(super) struct Pass<'a> {
    pub strata: Strata,
    pub origin: [u32; 2],
    pub samples: Range<u32>,
    pub film: &'a mut Film,
}

/// Renders a pass over a tile by `renderer`; returns the rays traced and
/// the samples taken.
pub(super) fn render(scene: &Scene, renderer: Renderer, pass: Pass) -> (u64, u64) {
    match renderer {
        Renderer::Direct => one_by_one(scene, direct::radiance, pass),
        Renderer::Path => one_by_one(scene, path::radiance, pass),
        Renderer::PathInLanes => in_lanes(scene, pass),
        Renderer::Raster => unreachable!("the rasterizer renders no tiles"),
    }
}

/// The pixels of a tile, each with the samples of `samples` it still has to
/// take, in the order they are added to it: (x, y) in the tile and the
/// samples' numbers.
fn tile_pixels(
    tile: &Film,
    samples: Range<u32>,
) -> impl Iterator<Item = (u32, u32, Range<u32>)> + '_ {
    (0..tile.height).flat_map(move |ty| {
        let samples = samples.clone();
        (0..tile.width).map(move |tx| (tx, ty, samples.start.max(tile.taken(tx, ty))..samples.end))
    })
}

/// Camera sample `s` of the pass's pixel (tx, ty) of the tile: its camera
/// ray and its sampler.
#[inline(always)]
fn camera_sample(scene: &Scene, pass: &Pass, tx: u32, ty: u32, s: u32) -> (Ray, PixelSampler) {
    let (x, y, strata) = (pass.origin[0] + tx, pass.origin[1] + ty, pass.strata);
    let pixel = y as u64 * scene.camera.width as u64 + x as u64;
    let sampler = PixelSampler::in_strata(scene.settings.seed, pixel, s, strata)
        .with_kind(scene.settings.sampler);
    let film_point = Vec2::new(x as f32, y as f32) + sampler.pixel_offset();
    (scene.camera.ray(film_point), sampler)
}

/// [`render`] one camera sample after the other, each by `radiance` (a
/// ray tracer's estimate of the radiance L along a camera ray).
pub(super) fn one_by_one(
    scene: &Scene,
    radiance: impl Fn(&Scene, &Shading, &Ray, &mut PixelSampler, &mut RayCount) -> Spectrum,
    pass: Pass,
) -> (u64, u64) {
    let mut rays = RayCount::default();
    let rgb = Shading::of(scene);
    let mut spectral = SpectralScene::default();
    let mut taken = 0;
    let pixels: Vec<_> = tile_pixels(pass.film, pass.samples.clone()).collect();
    for (tx, ty, samples) in pixels {
        taken += samples.len() as u64;
        for s in samples {
            let (ray, mut sampler) = camera_sample(scene, &pass, tx, ty, s);
            let l = if scene.settings.spectral {
                let w = SampledWavelengths::visible(sampler.next_1d() as f64);
                spectral.update(scene, &w);
                let v = radiance(scene, &spectral.shading(), &ray, &mut sampler, &mut rays);
                estimate::to_rgb([v.r as f64, v.g as f64, v.b as f64], &w)
            } else {
                radiance(scene, &rgb, &ray, &mut sampler, &mut rays)
            };
            pass.film.add_sample(tx, ty, l);
        }
    }
    (rays.0, taken)
}

/// [`render`] by the path tracer in lanes (which computes each camera
/// sample's radiance as the path tracer one by one does): the same samples,
/// drawn and added to the film in the same order, so the same bits.
pub(super) fn in_lanes(scene: &Scene, pass: Pass) -> (u64, u64) {
    // (A plain loop into a vector of the right size: collecting the
    // flattened iterator grew it step by step.)
    let film = &*pass.film;
    let size = film.width as usize * film.height as usize * pass.samples.len();
    let mut jobs = Vec::with_capacity(size);
    for (tx, ty, samples) in tile_pixels(film, pass.samples.clone()) {
        jobs.extend(samples.map(|s| (tx, ty, s)));
    }
    let start = |job: usize| {
        let (tx, ty, s) = jobs[job];
        camera_sample(scene, &pass, tx, ty, s)
    };
    let mut l = vec![Spectrum::BLACK; jobs.len()];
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
        pass.film.add_sample(tx, ty, l);
    }
    (rays.0, jobs.len() as u64)
}
