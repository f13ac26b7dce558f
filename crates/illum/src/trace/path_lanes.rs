//! The path tracer eight paths at a time (RGB renders). It computes what
//! [`super::path::radiance`] computes, the same operations in the same
//! order, so every path gives the same bits; but at a Lambert surface the
//! arithmetic of the vertex — the shading frame, each light sample's term
//! f_r L cos θ w / p (and for an area light of triangles the sample
//! itself), the cosine-weighted BRDF sample and the throughput β — runs in
//! eight-lane loops, one path per lane, which the compiler turns into
//! vector instructions (calling the scalar formulas, `Frame::from_normal`,
//! `cosine_hemisphere`, lane by lane where they exist). Everything else is
//! done one path at a time: the rays and hit records, the emission found
//! and the vertices of other materials by the path tracer's own steps
//! (`path::arrive`, `path::scatter`), the samples of other lights by the
//! lights themselves, Russian roulette. A lane whose path ends takes the
//! next camera sample at once, and a path at another material goes on to
//! its next vertex, so that the lanes come to the loops full.

use std::f32::consts::FRAC_1_PI;
use std::hint::select_unpredictable;

use glam::{Vec2, Vec3};

use super::path::{self, arrive, scatter, survives_roulette};
use crate::brdf::lobe::{cosine_hemisphere, cosine_hemisphere_pdf};
use crate::brdf::{Lambert, Model};
use crate::geometry::{Frame, Ray, TriangleRef, offset_ray_origin};
use crate::light::{AreaLight, Emitter, Light, Source};
use crate::sampling::PixelSampler;
use crate::scene::{Interaction, Scene};
use crate::shade::{RayCount, SHADOW_END, Shading, power_heuristic};
use crate::spectrum::Spectrum;

/// Paths in flight.
const N: usize = 8;

type Lanes = [f32; N];

/// Vectors in lanes.
#[derive(Clone, Copy, Default)]
struct V3 {
    x: Lanes,
    y: Lanes,
    z: Lanes,
}

impl V3 {
    fn set(&mut self, i: usize, v: Vec3) {
        (self.x[i], self.y[i], self.z[i]) = (v.x, v.y, v.z);
    }

    fn get(&self, i: usize) -> Vec3 {
        Vec3::new(self.x[i], self.y[i], self.z[i])
    }
}

/// a · b in lane i, in glam's order.
#[inline(always)]
fn dot(a: &V3, b: &V3, i: usize) -> f32 {
    a.x[i] * b.x[i] + a.y[i] * b.y[i] + a.z[i] * b.z[i]
}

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
struct Lane {
    job: usize,
    path: path::Path,
    sampler: PixelSampler,
    depth: u32,
}

/// The Lambert vertex each live lane is at.
#[derive(Default)]
struct Vertices {
    live: [bool; N],
    p: V3,
    /// Normals turned towards the viewer (as `shade::Surface`).
    ng: V3,
    ns: V3,
    wo: V3,
    /// The bound on the error of p.
    p_error: V3,
    /// Where rays leave the vertex.
    origin: V3,
    /// The triangle the vertex is on, which its rays need not test.
    from: [TriangleRef; N],
    /// The Lambert reflectance ρ / π per channel.
    f: [Lanes; 3],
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
    let mut lanes: [Option<Lane>; N] = std::array::from_fn(|_| None);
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
fn finish(slot: &mut Option<Lane>, done: &mut impl FnMut(usize, Spectrum)) {
    let lane = slot.take().expect("a live lane");
    done(lane.job, lane.path.l);
}

/// Brings each lane to its next Lambert vertex ([`advance`]) and puts the
/// vertices in `v`; a lane stays empty only when no camera sample is left.
fn arrive_all(
    scene: &Scene,
    shading: &Shading,
    lanes: &mut [Option<Lane>; N],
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
        v.p.set(i, it.p);
        v.ng.set(i, ng);
        v.ns.set(i, ns);
        v.wo.set(i, wo);
        v.p_error.set(i, it.p_error);
        v.from[i] = it.triangle;
        for (c, rho) in [rho.r, rho.g, rho.b].into_iter().enumerate() {
            v.f[c][i] = rho * FRAC_1_PI;
        }
    }
    // In a loop of its own, so that it runs in vector lanes (idle lanes
    // hold zeros or the finite values of their last vertex).
    for i in 0..N {
        let o = offset_ray_origin(v.p.get(i), v.p_error.get(i), v.ng.get(i));
        v.origin.set(i, o);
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
    slot: &mut Option<Lane>,
    samples: &mut impl Iterator<Item = (usize, Ray, PixelSampler)>,
    done: &mut impl FnMut(usize, Spectrum),
    rays: &mut RayCount,
) -> Option<(Interaction, Vec3, &'a Lambert)> {
    loop {
        let lane = match slot {
            Some(lane) => lane,
            None => {
                let (job, ray, sampler) = samples.next()?;
                slot.insert(Lane {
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
    s: V3,
    t: V3,
    wo_z: Lanes,
}

fn frames(v: &Vertices) -> Frames {
    let mut f = Frames {
        s: V3::default(),
        t: V3::default(),
        wo_z: [0.0; N],
    };
    for i in 0..N {
        let frame = Frame::from_normal(v.ns.get(i));
        f.s.set(i, frame.s);
        f.t.set(i, frame.t);
        f.wo_z[i] = dot(&v.wo, &v.ns, i);
    }
    f
}

/// One light sample at each live vertex: the direction wi, the distance to
/// the light, the value L (or E) and its density, where the light gave one.
#[derive(Default)]
struct LightSamples {
    sampled: [bool; N],
    wi: V3,
    distance: Lanes,
    value: [Lanes; 3],
    pdf: Lanes,
}

/// A sample of the area light of triangles `light` at each live vertex, as
/// `AreaLight::sample_li` draws it: the triangle one lane at a time, the
/// point on it and the direction in lanes.
#[inline(always)]
fn triangle_samples(
    light: &AreaLight,
    v: &Vertices,
    lanes: &mut [Option<Lane>; N],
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
    let (mut ux, mut uy) = ([0.0; N], [0.0; N]);
    for i in 0..N {
        let (true, Some(lane)) = (v.live[i], &mut lanes[i]) else {
            continue;
        };
        let u: Vec2 = lane.sampler.stratified_2d(1).next().expect("one point");
        let (k, _, rest) = by_area.sample_discrete(u.x);
        let [a, b, c] = triangles[k];
        p0.set(i, a);
        e1.set(i, b - a);
        e2.set(i, c - a);
        n.set(i, normals[k]);
        (ux[i], uy[i]) = (rest, u.y);
    }
    let pdf_area = 1.0 / area;
    let mut s = LightSamples::default();
    for i in 0..N {
        // y uniform on the triangle, and wi, r, cos θ' towards it.
        let sq = ux[i].sqrt();
        let (a, b) = (sq * (1.0 - uy[i]), sq * uy[i]);
        let to = [
            p0.x[i] + a * e1.x[i] + b * e2.x[i] - v.p.x[i],
            p0.y[i] + a * e1.y[i] + b * e2.y[i] - v.p.y[i],
            p0.z[i] + a * e1.z[i] + b * e2.z[i] - v.p.z[i],
        ];
        let d2 = to[0] * to[0] + to[1] * to[1] + to[2] * to[2];
        let d = d2.sqrt();
        (s.wi.x[i], s.wi.y[i], s.wi.z[i]) = (to[0] / d, to[1] / d, to[2] / d);
        s.distance[i] = d;
        let cos_light = -dot(&s.wi, &n, i);
        let jacobian = d2 / cos_light.abs();
        s.pdf[i] = pdf_area * jacobian;
        s.sampled[i] =
            !(cos_light <= 0.0 || cos_light.is_nan()) & (d2 > 0.0) & jacobian.is_finite();
    }
    let value = light.radiance;
    s.value = [[value.r; N], [value.g; N], [value.b; N]];
    s
}

/// A sample of any other light at each live vertex, drawn one lane at a
/// time by the light itself (`Light::sample_li`, as `shade::direct_lighting`
/// draws it).
fn other_samples(light: &Source, v: &Vertices, lanes: &mut [Option<Lane>; N]) -> LightSamples {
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
        if let Some(ls) = light.sample_li(v.p.get(i), u) {
            s.sampled[i] = true;
            s.wi.set(i, ls.wi);
            s.distance[i] = ls.distance;
            (s.value[0][i], s.value[1][i], s.value[2][i]) = (ls.value.r, ls.value.g, ls.value.b);
            s.pdf[i] = ls.pdf;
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
    let (mut term, mut ok) = ([[0.0; N]; 3], [false; N]);
    for i in 0..N {
        let cos = dot(&v.ns, &s.wi, i);
        let cos_g = dot(&v.ng, &s.wi, i);
        // wi's z in the shading frame is the same cos θ (the same products
        // in the same order).
        let (wi_z, wo_z) = (cos, frame.wo_z[i]);
        let up = (wi_z > 0.0) & (wo_z > 0.0);
        let f = [0, 1, 2].map(|c| if up { v.f[c][i] } else { 0.0 });
        // Lambert::pdf (the density depends on wi's z only).
        let pdf_brdf = if wo_z <= 0.0 {
            0.0
        } else {
            cosine_hemisphere_pdf(Vec3::new(0.0, 0.0, wi_z))
        };
        let w = if weighted {
            power_heuristic(s.pdf[i], pdf_brdf)
        } else {
            1.0
        };
        let k = cos * w / (s.pdf[i] * 1.0);
        let value = [0, 1, 2].map(|c| s.value[c][i]);
        for c in 0..3 {
            term[c][i] = f[c] * value[c] * k;
        }
        let black = |x: [f32; 3]| x[0] == 0.0 && x[1] == 0.0 && x[2] == 0.0;
        ok[i] =
            v.live[i] & s.sampled[i] & !(cos <= 0.0 || cos_g <= 0.0 || black(value)) & !black(f);
    }
    // The lanes that need a shadow ray, one after the other (a loop over
    // their bits: one branch per ray rather than one per lane).
    let mut todo = (0..N).fold(0u32, |m, i| m | (ok[i] as u32) << i);
    while todo != 0 {
        let i = todo.trailing_zeros() as usize;
        todo &= todo - 1;
        rays.0 += 1;
        let shadow = Ray::leaving(v.origin.get(i), s.wi.get(i), v.from[i]);
        if !scene.occluded(&shadow, s.distance[i] * SHADOW_END) {
            direct[i] += Spectrum::new(term[0][i], term[1][i], term[2][i]);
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
    lanes: &mut [Option<Lane>; N],
    done: &mut impl FnMut(usize, Spectrum),
) {
    let mut u = [Vec2::ZERO; N];
    for i in 0..N {
        if let (true, Some(lane)) = (v.live[i], &mut lanes[i]) {
            u[i] = lane.sampler.next_2d();
        }
    }
    let mut next = V3::default();
    let (mut pdf, mut scale, mut go) = ([0.0; N], [[0.0; N]; 3], [false; N]);
    for i in 0..N {
        let w = cosine_hemisphere(u[i]);
        let (z, p) = (w.z, cosine_hemisphere_pdf(w));
        let wo_z = frame.wo_z[i];
        let up = (z > 0.0) & (wo_z > 0.0);
        let f = [0, 1, 2].map(|c| if up { v.f[c][i] } else { 0.0 });
        let to_world = Frame {
            s: frame.s.get(i),
            t: frame.t.get(i),
            n: v.ns.get(i),
        };
        next.set(i, to_world.to_world(w));
        let below = dot(&next, &v.ng, i) <= 0.0;
        let k = z / p;
        for c in 0..3 {
            scale[c][i] = f[c] * k;
        }
        pdf[i] = p;
        // (Conditions as the scalar code writes them, so that NaN decides alike.)
        let wo_below = wo_z <= 0.0;
        go[i] = v.live[i]
            & !wo_below
            & ((z > 0.0) & (p > 0.0))
            & !(below || (f[0] == 0.0 && f[1] == 0.0 && f[2] == 0.0));
    }
    for (i, slot) in lanes.iter_mut().enumerate() {
        if !v.live[i] {
            continue;
        }
        let lane = slot.as_mut().expect("a live lane");
        let goes_on = go[i] && {
            let path = &mut lane.path;
            path.beta *= Spectrum::new(scale[0][i], scale[1][i], scale[2][i]);
            path.previous = Some((v.p.get(i), pdf[i]));
            survives_roulette(scene, path, lane.depth, &mut lane.sampler)
        };
        if goes_on {
            lane.path.ray = Ray::leaving(v.origin.get(i), next.get(i), v.from[i]);
            lane.depth += 1;
        } else {
            finish(slot, done);
        }
    }
}
