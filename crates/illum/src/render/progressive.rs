//! The ray tracers' progressive driver: tiles in passes of samples, taken
//! by the threads in order.

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex};
use std::time::Instant;

use super::{Progressive, RenderStats, Renderer, tile};
use crate::film::{Film, TILE};
use crate::sampling::Strata;
use crate::scene::Scene;

/// [`super::render_progressive`] by a ray tracer (`renderer` is not the
/// rasterizer).
///
/// The threads take the tiles' passes in order, pass 0 of every tile,
/// then pass 1, …, one at a time; a tile's pass waits for its previous
/// one. So no thread waits for the others at the end of a pass: it goes
/// on with the next pass's first tiles.
pub(super) fn render_tiles(
    scene: &Scene,
    renderer: Renderer,
    options: &Progressive,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> (Film, RenderStats) {
    let (part, stop) = (options.part, options.stop);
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
            let pass = tile::Pass {
                strata,
                origin: [x0, y0],
                samples,
                film: &mut state.film,
            };
            let (r, n) = tile::render(scene, renderer, pass);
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
