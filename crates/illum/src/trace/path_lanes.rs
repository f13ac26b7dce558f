//! The path tracer eight paths at a time (RGB renders). It computes what
//! [`super::path::radiance`] computes, the same operations in the same
//! order, so every path gives the same bits; but at a Lambert surface the
//! arithmetic of the vertex — the shading frame, each light sample's term
//! f_r L cos θ w / p (and for an area light of triangles the sample
//! itself), the cosine-weighted BRDF sample and the throughput β — runs in
//! eight lanes ([`F8`], [`V3`]), one path per lane, with the formulas the
//! scalar code runs on one lane: the area light's [`triangle_point`] and
//! [`towards_point`], the local model's [`arrives`], [`power_heuristic`]
//! and [`sample_term`], Lambert's [`Lambert::eval_lanes`] and
//! [`Lambert::pdf_cosines`] (and the scalar formulas `Frame::from_normal`,
//! `cosine_hemisphere` lane by lane). Everything else is
//! done one path at a time: the rays and hit records, the emission found
//! and the vertices of other materials by the path tracer's own steps
//! (`path::arrive`, `path::scatter`), the samples of other lights by the
//! lights themselves, Russian roulette. A lane whose path ends takes the
//! next camera sample at once, and a path at another material goes on to
//! its next vertex, so that the lanes come to the loops full.

use std::hint::select_unpredictable;

use glam::{Vec2, Vec3};

use super::path::{self, arrive, scatter, survives_roulette};
use crate::brdf::lobe::{cosine_hemisphere, cosine_hemisphere_pdf};
use crate::brdf::{Lambert, Model};
use crate::geometry::{Frame, Ray, TriangleRef, offset_ray_origin};
use crate::lanes::{F8, Lane, M8, V3, WIDTH as N};
use crate::light::{AreaLight, Emitter, Light, Source, towards_point, triangle_point};
use crate::sampling::PixelSampler;
use crate::scene::{Interaction, Scene};
use crate::shade::{RayCount, SHADOW_END, Shading, arrives, black, power_heuristic, sample_term};
use crate::spectrum::Spectrum;

/// Whether the lanes help: when some material is Lambert. Without one every
/// vertex scatters one by one and the lanes add only their bookkeeping
/// (docs/benchmarks.md, "Paths in lanes"); [`render_jobs`] gives the same
/// bits either way.
pub fn help(scene: &Scene) -> bool {
    scene
        .materials
        .iter()
        .any(|m| matches!(m.model, Model::Lambert(_)))
}

/// Whether the lanes draw `light`'s samples themselves (an area light of
/// triangles); other lights draw their own, one lane at a time.
fn in_lanes(light: &Source) -> bool {
    match light {
        Source::Area(area) => matches!(*area.shape, Emitter::Triangles { .. }),
        _ => false,
    }
}

/// A path in flight in one lane: its camera sample, its state and the
/// number of its next segment.
struct PathLane {
    job: usize,
    path: path::Path,
    sampler: PixelSampler,
    depth: u32,
}

/// The Lambert vertex each live lane is at.
#[derive(Default)]
struct Vertices {
    live: [bool; N],
    p: V3<F8>,
    /// Normals turned towards the viewer (as `shade::Surface`).
    ng: V3<F8>,
    ns: V3<F8>,
    wo: V3<F8>,
    /// The bound on the error of p.
    p_error: V3<F8>,
    /// Where rays leave the vertex.
    origin: V3<F8>,
    /// The triangle the vertex is on, which its rays need not test.
    from: [TriangleRef; N],
    /// The Lambert reflectance ρ per channel.
    rho: [F8; 3],
}

/// Renders camera samples `0..jobs` (`start(job)` gives a sample's camera
/// ray and sampler) and hands each radiance to `done(job, L)` when its path
/// ends; `shading` is the scene's own (RGB).
pub fn render_jobs(
    scene: &Scene,
    shading: &Shading,
    jobs: usize,
    mut start: impl FnMut(usize) -> (Ray, PixelSampler),
    mut done: impl FnMut(usize, Spectrum),
    rays: &mut RayCount,
) {
    if scene.settings.trace.max_depth == 0 {
        // No segment: path::radiance traces nothing either.
        (0..jobs).for_each(|job| done(job, Spectrum::BLACK));
        return;
    }
    let mut lanes: [Option<PathLane>; N] = std::array::from_fn(|_| None);
    // The camera samples not yet taken, in order.
    let mut samples = (0..jobs).map(|job| {
        let (ray, sampler) = start(job);
        (job, ray, sampler)
    });
    // Reused from one step to the next (an empty lane keeps the finite
    // values of its last vertex, which the loops compute on and discard).
    let mut v = Vertices::default();
    loop {
        arrive_all(
            scene,
            shading,
            &mut lanes,
            &mut samples,
            &mut done,
            rays,
            &mut v,
        );
        if !v.live.iter().any(|&l| l) {
            break; // every lane empty and no camera sample left
        }
        let frame = frames(&v);
        // Next-event estimation at the Lambert vertices, light by light.
        let mut direct = [Spectrum::BLACK; N];
        for light in shading.lights {
            let samples = match light {
                Source::Area(area) if in_lanes(light) => triangle_samples(area, &v, &mut lanes),
                _ => other_samples(light, &v, &mut lanes),
            };
            add_terms(
                scene,
                &v,
                &frame,
                &samples,
                !light.is_delta(),
                &mut direct,
                rays,
            );
        }
        for i in 0..N {
            if let (true, Some(lane)) = (v.live[i], &mut lanes[i]) {
                lane.path.l += lane.path.beta * direct[i];
            }
        }
        brdf_sample(scene, &v, &frame, &mut lanes, &mut done);
    }
}

/// Hands in lane `slot`'s radiance and frees it.
fn finish(slot: &mut Option<PathLane>, done: &mut impl FnMut(usize, Spectrum)) {
    let lane = slot.take().expect("a live lane");
    done(lane.job, lane.path.l);
}

/// Brings each lane to its next Lambert vertex ([`advance`]) and puts the
/// vertices in `v`; a lane stays empty only when no camera sample is left.
fn arrive_all(
    scene: &Scene,
    shading: &Shading,
    lanes: &mut [Option<PathLane>; N],
    samples: &mut impl Iterator<Item = (usize, Ray, PixelSampler)>,
    done: &mut impl FnMut(usize, Spectrum),
    rays: &mut RayCount,
    v: &mut Vertices,
) {
    v.live = [false; N];
    for (i, slot) in lanes.iter_mut().enumerate() {
        let Some((it, wo, lambert)) = advance(scene, shading, slot, samples, done, rays) else {
            continue;
        };
        // As shade::Surface: both normals towards the viewer (a select, not
        // a branch: which side a path meets is random).
        let behind = it.ng.dot(wo) < 0.0;
        let (ng, ns) = select_unpredictable(behind, (-it.ng, -it.ns), (it.ng, it.ns));
        let rho = lambert.reflectance;
        v.live[i] = true;
        v.p.set_lane(i, it.p);
        v.ng.set_lane(i, ng);
        v.ns.set_lane(i, ns);
        v.wo.set_lane(i, wo);
        v.p_error.set_lane(i, it.p_error);
        v.from[i] = it.triangle;
        for (c, rho) in [rho.r, rho.g, rho.b].into_iter().enumerate() {
            v.rho[c].0[i] = rho;
        }
    }
    // In a loop of its own, so that it runs in vector lanes (idle lanes
    // hold zeros or the finite values of their last vertex).
    for i in 0..N {
        let o = offset_ray_origin(v.p.lane(i), v.p_error.lane(i), v.ng.lane(i));
        v.origin.set_lane(i, o);
    }
}

/// Takes the path in `slot` to its next Lambert vertex: traces its next
/// segment and adds what it finds (`path::arrive`); at a surface other
/// than Lambert the path is scattered at once (`path::scatter`) and goes
/// on; a path that ends is handed in and the slot takes the next camera
/// sample (from `samples`) at once, so that the lanes come to the loops full (and
/// their branches are predictable). None: no camera sample is left.
fn advance<'a>(
    scene: &Scene,
    shading: &'a Shading,
    slot: &mut Option<PathLane>,
    samples: &mut impl Iterator<Item = (usize, Ray, PixelSampler)>,
    done: &mut impl FnMut(usize, Spectrum),
    rays: &mut RayCount,
) -> Option<(Interaction, Vec3, &'a Lambert)> {
    loop {
        let lane = match slot {
            Some(lane) => lane,
            None => {
                let (job, ray, sampler) = samples.next()?;
                slot.insert(PathLane {
                    job,
                    path: path::Path::new(ray),
                    sampler,
                    depth: 1,
                })
            }
        };
        let Some((it, wo)) = arrive(scene, shading, &mut lane.path, lane.depth, rays) else {
            finish(slot, done);
            continue;
        };
        let material = &shading.materials[it.material as usize];
        let Model::Lambert(lambert) = &material.model else {
            let (path, sampler) = (&mut lane.path, &mut lane.sampler);
            if scatter(scene, shading, path, &it, wo, lane.depth, sampler, rays) {
                lane.depth += 1;
            } else {
                finish(slot, done);
            }
            continue;
        };
        return Some((it, wo, lambert));
    }
}

/// Each lane's shading frame (`Frame::from_normal` of ns: s, t, ns) and
/// the z component of wo in it, cos θ_o (all a Lambert vertex needs of wo).
struct Frames {
    s: V3<F8>,
    t: V3<F8>,
    wo_z: F8,
}

fn frames(v: &Vertices) -> Frames {
    let (mut s, mut t) = (V3::default(), V3::default());
    for i in 0..N {
        let frame = Frame::from_normal(v.ns.lane(i));
        s.set_lane(i, frame.s);
        t.set_lane(i, frame.t);
    }
    Frames {
        s,
        t,
        wo_z: v.wo.dot(v.ns),
    }
}

/// One light sample at each live vertex: the direction wi, the distance to
/// the light, the value L (or E) and its density, where the light gave one.
#[derive(Default)]
struct LightSamples {
    /// −1 in the lanes where the light gave a sample.
    sampled: M8,
    wi: V3<F8>,
    distance: F8,
    value: [F8; 3],
    pdf: F8,
}

/// A sample of the area light of triangles `light` at each live vertex, as
/// `AreaLight::sample_li` draws it: the triangle one lane at a time, the
/// point on it and the direction in lanes.
#[inline(always)]
fn triangle_samples(
    light: &AreaLight,
    v: &Vertices,
    lanes: &mut [Option<PathLane>; N],
) -> LightSamples {
    let Emitter::Triangles {
        triangles,
        normals,
        by_area,
        area,
    } = &*light.shape
    else {
        unreachable!("triangle_samples takes lights made of triangles")
    };
    let (mut p0, mut e1, mut e2, mut n) =
        (V3::default(), V3::default(), V3::default(), V3::default());
    let (mut ux, mut uy) = (F8::default(), F8::default());
    for (i, slot) in lanes.iter_mut().enumerate() {
        let (true, Some(lane)) = (v.live[i], slot) else {
            continue;
        };
        let u: Vec2 = lane.sampler.stratified_2d(1).next().expect("one point");
        let (k, _, rest) = by_area.sample_discrete(u.x);
        let [a, b, c] = triangles[k];
        p0.set_lane(i, a);
        e1.set_lane(i, b - a);
        e2.set_lane(i, c - a);
        n.set_lane(i, normals[k]);
        (ux.0[i], uy.0[i]) = (rest, u.y);
    }
    let seen = towards_point(triangle_point([p0, e1, e2], ux, uy), n, v.p);
    let value = light.radiance;
    LightSamples {
        sampled: seen.valid,
        wi: seen.wi,
        distance: seen.distance,
        value: [value.r, value.g, value.b].map(F8::splat),
        pdf: F8::splat(1.0 / area) * seen.jacobian,
    }
}

/// A sample of any other light at each live vertex, drawn one lane at a
/// time by the light itself (`Light::sample_li`, as `shade::direct_lighting`
/// draws it).
fn other_samples(light: &Source, v: &Vertices, lanes: &mut [Option<PathLane>; N]) -> LightSamples {
    let mut s = LightSamples::default();
    for (i, slot) in lanes.iter_mut().enumerate() {
        let (true, Some(lane)) = (v.live[i], slot) else {
            continue;
        };
        let u = if light.is_delta() {
            Vec2::ZERO // one direction, no random numbers
        } else {
            lane.sampler.stratified_2d(1).next().expect("one point")
        };
        if let Some(ls) = light.sample_li(v.p.lane(i), u) {
            s.sampled[i] = -1;
            s.wi.set_lane(i, ls.wi);
            s.distance.0[i] = ls.distance;
            let value = [ls.value.r, ls.value.g, ls.value.b];
            for (c, value) in value.into_iter().enumerate() {
                s.value[c].0[i] = value;
            }
            s.pdf.0[i] = ls.pdf;
        }
    }
    s
}

/// Adds each lane's light sample term f_r L cos θ w / p (as
/// `shade::light_term`: w the power heuristic against the BRDF's density
/// if `weighted`, else 1) to `direct`, if its shadow ray is clear.
#[inline(always)]
fn add_terms(
    scene: &Scene,
    v: &Vertices,
    frame: &Frames,
    s: &LightSamples,
    weighted: bool,
    direct: &mut [Spectrum; N],
    rays: &mut RayCount,
) {
    // wi's z in the shading frame is the same cos θ (the same products in
    // the same order).
    let cos = v.ns.dot(s.wi);
    let (wi_z, wo_z) = (cos, frame.wo_z);
    let f = Lambert::eval_lanes(v.rho, wi_z, wo_z);
    let w = if weighted {
        power_heuristic(s.pdf, Lambert::pdf_cosines(wi_z, wo_z))
    } else {
        F8::splat(1.0)
    };
    let term = sample_term(f, s.value, cos, w, s.pdf, 1.0);
    let ok = F8::and(
        F8::and(s.sampled, arrives(cos, v.ng.dot(s.wi), s.value)),
        F8::not(black(f)),
    );
    // The lanes that need a shadow ray, one after the other (a loop over
    // their bits: one branch per ray rather than one per lane).
    let ok = |i: usize| v.live[i] & F8::lane(ok, i);
    let mut todo = (0..N).fold(0u32, |m, i| m | (ok(i) as u32) << i);
    while todo != 0 {
        let i = todo.trailing_zeros() as usize;
        todo &= todo - 1;
        rays.0 += 1;
        let shadow = Ray::leaving(v.origin.lane(i), s.wi.lane(i), v.from[i]);
        if !scene.occluded(&shadow, s.distance.0[i] * SHADOW_END) {
            direct[i] += Spectrum::new(term[0].0[i], term[1].0[i], term[2].0[i]);
        }
    }
}

/// Continues the path at each Lambert vertex by a cosine-weighted sample
/// of its BRDF (as `Lambert::sample` and `path::scatter`), then Russian
/// roulette; hands in the paths that end.
fn brdf_sample(
    scene: &Scene,
    v: &Vertices,
    frame: &Frames,
    lanes: &mut [Option<PathLane>; N],
    done: &mut impl FnMut(usize, Spectrum),
) {
    let mut u = [Vec2::ZERO; N];
    for i in 0..N {
        if let (true, Some(lane)) = (v.live[i], &mut lanes[i]) {
            u[i] = lane.sampler.next_2d();
        }
    }
    // The direction in the shading frame and its density, by the scalar
    // formulas lane by lane; then to world space.
    let (mut next, mut z, mut pdf) = (V3::default(), F8::default(), F8::default());
    for (i, &u) in u.iter().enumerate() {
        let w = cosine_hemisphere(u);
        (z.0[i], pdf.0[i]) = (w.z, cosine_hemisphere_pdf(w));
        let to_world = Frame {
            s: frame.s.lane(i),
            t: frame.t.lane(i),
            n: v.ns.lane(i),
        };
        next.set_lane(i, to_world.to_world(w));
    }
    let f = Lambert::eval_lanes(v.rho, z, frame.wo_z);
    let k = z / pdf;
    let scale = f.map(|f| f * k);
    // (Conditions as the scalar code writes them, so that NaN decides alike.)
    let zero = F8::splat(0.0);
    let below = next.dot(v.ng).le(zero);
    let go = F8::and(
        F8::and(
            F8::not(frame.wo_z.le(zero)),
            F8::and(z.gt(zero), pdf.gt(zero)),
        ),
        F8::not(F8::or(below, black(f))),
    );
    for (i, slot) in lanes.iter_mut().enumerate() {
        if !v.live[i] {
            continue;
        }
        let lane = slot.as_mut().expect("a live lane");
        let goes_on = F8::lane(go, i) && {
            let path = &mut lane.path;
            path.beta *= Spectrum::new(scale[0].0[i], scale[1].0[i], scale[2].0[i]);
            path.previous = Some((v.p.lane(i), pdf.0[i]));
            survives_roulette(scene, path, lane.depth, &mut lane.sampler)
        };
        if goes_on {
            lane.path.ray = Ray::leaving(v.origin.lane(i), next.lane(i), v.from[i]);
            lane.depth += 1;
        } else {
            finish(slot, done);
        }
    }
}
