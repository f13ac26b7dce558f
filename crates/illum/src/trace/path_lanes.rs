//! The path tracer eight paths at a time (RGB renders). It computes what
//! [`super::path::radiance`] computes, the same operations in the same
//! order, so every path gives the same bits; but at a Lambert surface the
//! arithmetic of the vertex — the shading frame, the sample of each area
//! light made of triangles and its term f_r L cos θ w / p, the
//! cosine-weighted BRDF sample and the throughput β — runs in eight-lane
//! loops, one path per lane, which the compiler turns into vector
//! instructions. Everything else is done one path at a time by the path
//! tracer's own steps (`path::arrive`, `path::scatter`,
//! `shade::add_light`): the rays and hit records, the emission found, the
//! other lights, the other materials, Russian roulette. A lane whose path
//! ends takes the next camera sample, so the lanes stay full.

use std::f32::consts::FRAC_1_PI;

use glam::{Vec2, Vec3};

use super::path::{self, arrive, scatter, survives_roulette};
use crate::brdf::Model;
use crate::geometry::{Ray, offset_ray_origin, unit_circle};
use crate::light::{AreaLight, Emitter, Source};
use crate::sampling::PixelSampler;
use crate::scene::{Interaction, Scene};
use crate::shade::{RayCount, Shading, Surface, add_light, power_heuristic};
use crate::spectrum::Spectrum;

/// Paths in flight.
const N: usize = 8;

/// Shadow rays stop this fraction short of the light (as `shade::visible`).
const SHADOW_END: f32 = 1.0 - 1e-4;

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

/// Whether the lanes are worth it for `scene`: when every light is an area
/// light made of triangles, whose samples the lanes compute. Any other
/// light is sampled one lane at a time, each lane building its shading
/// frame once more for it, and then the lanes cost more than they save
/// (docs/benchmarks.md, "Paths in lanes"); the renderer then traces one
/// path at a time. [`render_jobs`] gives the same bits either way.
pub fn pays_for(scene: &Scene) -> bool {
    scene.lights.iter().all(in_lanes)
}

/// Whether the lanes sample `light` themselves.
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
    /// The hit records, for lights sampled one lane at a time.
    it: [Option<Interaction>; N],
    p: V3,
    /// Normals turned towards the viewer (as `shade::Surface`).
    ng: V3,
    ns: V3,
    wo: V3,
    /// Where rays leave the vertex.
    origin: [Vec3; N],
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
    if scene.settings.max_depth == 0 {
        // No segment: path::radiance traces nothing either.
        (0..jobs).for_each(|job| done(job, Spectrum::BLACK));
        return;
    }
    let lights_in_lanes = shading.lights.iter().all(in_lanes);
    let mut lanes: [Option<Lane>; N] = std::array::from_fn(|_| None);
    let mut next_job = 0;
    loop {
        for slot in &mut lanes {
            if slot.is_none() && next_job < jobs {
                let (ray, sampler) = start(next_job);
                *slot = Some(Lane {
                    job: next_job,
                    path: path::Path::new(ray),
                    sampler,
                    depth: 1,
                });
                next_job += 1;
            }
        }
        if lanes.iter().all(Option::is_none) {
            break;
        }
        let v = arrive_all(scene, shading, &mut lanes, &mut done, rays);
        if !v.live.iter().any(|&l| l) {
            continue;
        }
        let frame = frames(&v);
        // Next-event estimation at the Lambert vertices, light by light:
        // area lights of triangles in lanes, the others one lane at a time.
        let surfaces: [Option<Surface>; N] = if lights_in_lanes {
            [None; N]
        } else {
            std::array::from_fn(|i| {
                v.it[i]
                    .as_ref()
                    .map(|it| Surface::new(shading, it, v.wo.get(i)))
            })
        };
        let mut direct = [Spectrum::BLACK; N];
        for (j, light) in shading.lights.iter().enumerate() {
            match light {
                Source::Area(area) if in_lanes(light) => {
                    light_sample(scene, area, &v, &frame, &mut lanes, &mut direct, rays);
                }
                _ => {
                    for i in 0..N {
                        let (Some(surface), Some(lane)) = (&surfaces[i], &mut lanes[i]) else {
                            continue;
                        };
                        let (d, sampler) = (&mut direct[i], &mut lane.sampler);
                        add_light(d, scene, shading, surface, j, 1, true, sampler, rays);
                    }
                }
            }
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

/// Traces each lane's next segment and adds what it finds (`path::arrive`);
/// a path at a surface other than Lambert is scattered there at once, one
/// by one (`path::scatter`); returns the Lambert vertices of the others.
fn arrive_all(
    scene: &Scene,
    shading: &Shading,
    lanes: &mut [Option<Lane>; N],
    done: &mut impl FnMut(usize, Spectrum),
    rays: &mut RayCount,
) -> Vertices {
    let mut v = Vertices::default();
    for (i, slot) in lanes.iter_mut().enumerate() {
        let Some(lane) = slot else { continue };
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
        // As shade::Surface: both normals towards the viewer.
        let (ng, ns) = if it.ng.dot(wo) < 0.0 {
            (-it.ng, -it.ns)
        } else {
            (it.ng, it.ns)
        };
        let rho = lambert.reflectance;
        v.live[i] = true;
        v.p.set(i, it.p);
        v.ng.set(i, ng);
        v.ns.set(i, ns);
        v.wo.set(i, wo);
        v.origin[i] = offset_ray_origin(it.p, it.p_error, ng);
        for (c, rho) in [rho.r, rho.g, rho.b].into_iter().enumerate() {
            v.f[c][i] = rho * FRAC_1_PI;
        }
        v.it[i] = Some(it);
    }
    v
}

/// Each lane's shading frame (`Frame::from_normal` of ns) and wo in it.
struct Frames {
    s: V3,
    t: V3,
    wo_local: V3,
}

fn frames(v: &Vertices) -> Frames {
    let mut f = Frames {
        s: V3::default(),
        t: V3::default(),
        wo_local: V3::default(),
    };
    for i in 0..N {
        let (nx, ny, nz) = (v.ns.x[i], v.ns.y[i], v.ns.z[i]);
        let sign = 1.0f32.copysign(nz);
        let a = -1.0 / (sign + nz);
        let b = nx * ny * a;
        f.s.x[i] = 1.0 + sign * nx * nx * a;
        f.s.y[i] = sign * b;
        f.s.z[i] = -sign * nx;
        f.t.x[i] = b;
        f.t.y[i] = sign + ny * ny * a;
        f.t.z[i] = -ny;
    }
    for i in 0..N {
        f.wo_local.x[i] = dot(&v.wo, &f.s, i);
        f.wo_local.y[i] = dot(&v.wo, &f.t, i);
        f.wo_local.z[i] = dot(&v.wo, &v.ns, i);
    }
    f
}

/// One sample of the area light `light` at each live vertex (as
/// `AreaLight::sample_li` and `shade::light_term`), its shadow ray traced
/// and its term added to `direct`.
fn light_sample(
    scene: &Scene,
    light: &AreaLight,
    v: &Vertices,
    frame: &Frames,
    lanes: &mut [Option<Lane>; N],
    direct: &mut [Spectrum; N],
    rays: &mut RayCount,
) {
    let Emitter::Triangles {
        triangles,
        normals,
        by_area,
        area,
    } = &*light.shape
    else {
        unreachable!("light_sample takes lights made of triangles")
    };
    // The sample's triangle and the rest of u, one lane at a time.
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
    let value = light.radiance;
    let pdf_area = 1.0 / area;
    let mut wi = V3::default();
    let (mut distance, mut term) = ([0.0; N], [[0.0; N]; 3]);
    let mut ok = [false; N];
    for i in 0..N {
        // y uniform on the triangle, and wi, r, cos θ' towards it.
        let s = ux[i].sqrt();
        let (a, b) = (s * (1.0 - uy[i]), s * uy[i]);
        let to = [
            p0.x[i] + a * e1.x[i] + b * e2.x[i] - v.p.x[i],
            p0.y[i] + a * e1.y[i] + b * e2.y[i] - v.p.y[i],
            p0.z[i] + a * e1.z[i] + b * e2.z[i] - v.p.z[i],
        ];
        let d2 = to[0] * to[0] + to[1] * to[1] + to[2] * to[2];
        let d = d2.sqrt();
        (wi.x[i], wi.y[i], wi.z[i]) = (to[0] / d, to[1] / d, to[2] / d);
        distance[i] = d;
        let cos_light = -dot(&wi, &n, i);
        let jacobian = d2 / cos_light.abs();
        let pdf = pdf_area * jacobian;
        let sampled = !(cos_light <= 0.0 || cos_light.is_nan()) & (d2 > 0.0) & jacobian.is_finite();
        // The term f_r L cos θ w / p, MIS-weighted against the BRDF's density.
        let cos = dot(&v.ns, &wi, i);
        let cos_g = dot(&v.ng, &wi, i);
        let wi_z = dot(&wi, &v.ns, i);
        let wo_z = frame.wo_local.z[i];
        let up = (wi_z > 0.0) & (wo_z > 0.0);
        let f = [0, 1, 2].map(|c| if up { v.f[c][i] } else { 0.0 });
        let pdf_brdf = if wo_z <= 0.0 {
            0.0
        } else {
            wi_z.max(0.0) * FRAC_1_PI
        };
        let w = power_heuristic(pdf, pdf_brdf);
        let k = cos * w / (pdf * 1.0);
        term[0][i] = f[0] * value.r * k;
        term[1][i] = f[1] * value.g * k;
        term[2][i] = f[2] * value.b * k;
        ok[i] = v.live[i]
            & sampled
            & !(cos <= 0.0 || cos_g <= 0.0 || value.is_black())
            & !(f[0] == 0.0 && f[1] == 0.0 && f[2] == 0.0);
    }
    for i in 0..N {
        if !ok[i] {
            continue;
        }
        rays.0 += 1;
        let shadow = Ray::new(v.origin[i], wi.get(i));
        if !scene.occluded(&shadow, distance[i] * SHADOW_END) {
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
        // cosine_hemisphere(u) in the shading frame.
        let r = u[i].x.sqrt();
        let (cos_phi, sin_phi) = unit_circle(u[i].y);
        let (x, y, z) = (r * cos_phi, r * sin_phi, (1.0 - u[i].x).max(0.0).sqrt());
        let p = z.max(0.0) * FRAC_1_PI;
        let wo_z = frame.wo_local.z[i];
        let up = (z > 0.0) & (wo_z > 0.0);
        let f = [0, 1, 2].map(|c| if up { v.f[c][i] } else { 0.0 });
        next.x[i] = x * frame.s.x[i] + y * frame.t.x[i] + z * v.ns.x[i];
        next.y[i] = x * frame.s.y[i] + y * frame.t.y[i] + z * v.ns.y[i];
        next.z[i] = x * frame.s.z[i] + y * frame.t.z[i] + z * v.ns.z[i];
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
            lane.path.ray = Ray::new(v.origin[i], next.get(i));
            lane.depth += 1;
        } else {
            finish(slot, done);
        }
    }
}
