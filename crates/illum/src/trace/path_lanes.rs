//! The path tracer eight paths at a time, for the scenes it covers
//! ([`covers`]: RGB, Lambert materials, triangle area lights, no
//! environment). It computes what [`super::path::radiance`] computes, the
//! same operations in the same order, so every path gives the same bits;
//! but the arithmetic of a vertex — the shading frame, the light sample and
//! its term f_r L cos θ w / p, the cosine-weighted BRDF sample and the
//! throughput β — runs in eight-lane loops, one path per lane, which the
//! compiler turns into vector instructions. What is not arithmetic stays
//! one path at a time: the rays (closest hit, shadow), the hit records, the
//! sampler, the emission's MIS weight and Russian roulette. A lane whose
//! path ends takes the next camera sample, so the lanes stay full.

use std::f32::consts::FRAC_1_PI;

use glam::{Vec2, Vec3};

use super::path::emission_weight;
use crate::brdf::Model;
use crate::geometry::{Ray, offset_ray_origin, unit_circle};
use crate::light::{Emitter, Source};
use crate::sampling::PixelSampler;
use crate::scene::Scene;
use crate::shade::{RayCount, Shading, power_heuristic};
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

/// Whether the path tracer in lanes renders `scene` (with `shading`, the
/// scene's own: RGB): every material Lambert, every light an area light
/// made of triangles, no environment.
pub fn covers(scene: &Scene, spectral: bool) -> bool {
    !spectral
        && scene.settings.max_depth >= 1
        && scene.environment.is_none()
        && scene
            .materials
            .iter()
            .all(|m| matches!(m.model, Model::Lambert(_)))
        && scene
            .lights
            .iter()
            .all(|l| matches!(l, Source::Area(a) if matches!(*a.shape, Emitter::Triangles { .. })))
}

/// A path in flight in one lane.
struct Path {
    job: usize,
    ray: Ray,
    sampler: PixelSampler,
    l: Spectrum,
    beta: Spectrum,
    previous: Option<(Vec3, f32)>,
    depth: u32,
}

/// The vertex every live lane is at.
#[derive(Default)]
struct Vertices {
    live: [bool; N],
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
/// ends. [`covers`] must hold for the scene.
pub fn render_jobs(
    scene: &Scene,
    shading: &Shading,
    jobs: usize,
    mut start: impl FnMut(usize) -> (Ray, PixelSampler),
    mut done: impl FnMut(usize, Spectrum),
    rays: &mut RayCount,
) {
    let settings = &scene.settings;
    let mut paths: [Option<Path>; N] = std::array::from_fn(|_| None);
    let mut next_job = 0;
    loop {
        for slot in &mut paths {
            if slot.is_none() && next_job < jobs {
                let (ray, sampler) = start(next_job);
                *slot = Some(Path {
                    job: next_job,
                    ray,
                    sampler,
                    l: Spectrum::BLACK,
                    beta: Spectrum::WHITE,
                    previous: None,
                    depth: 1,
                });
                next_job += 1;
            }
        }
        if paths.iter().all(Option::is_none) {
            break;
        }
        let v = hit(scene, shading, &mut paths, &mut done, rays);
        let frame = frames(&v);
        let mut direct = [Spectrum::BLACK; N];
        for light in shading.lights {
            let Source::Area(area) = light else {
                unreachable!("covers: area lights only")
            };
            light_sample(scene, area, &v, &frame, &mut paths, &mut direct, rays);
        }
        for i in 0..N {
            if let (true, Some(path)) = (v.live[i], &mut paths[i]) {
                path.l += path.beta * direct[i];
            }
        }
        brdf_sample(settings.rr_depth, &v, &frame, &mut paths, &mut done);
    }
}

/// Traces each lane's ray, adds the emission it finds and ends the paths
/// that end there; returns the vertices of the others.
fn hit(
    scene: &Scene,
    shading: &Shading,
    paths: &mut [Option<Path>; N],
    done: &mut impl FnMut(usize, Spectrum),
    rays: &mut RayCount,
) -> Vertices {
    let mut v = Vertices::default();
    for (i, slot) in paths.iter_mut().enumerate() {
        let Some(path) = slot else { continue };
        rays.0 += 1;
        let wi = path.ray.d.normalize();
        let it = scene.intersect(&path.ray, f32::INFINITY);
        let end = match it {
            None => true, // no environment
            Some(it) => {
                let wo = -wi;
                let material = &shading.materials[it.material as usize];
                let front = it.ng.dot(wo) > 0.0;
                if front && !material.emission.is_black() {
                    let w = emission_weight(scene, shading, &it, wi, path.previous);
                    path.l += path.beta * material.emission * w;
                }
                let end = path.depth == scene.settings.max_depth || (!front && !material.two_sided);
                if !end {
                    let (ng, ns) = if it.ng.dot(wo) < 0.0 {
                        (-it.ng, -it.ns)
                    } else {
                        (it.ng, it.ns)
                    };
                    let Model::Lambert(lambert) = &material.model else {
                        unreachable!("covers: Lambert materials only")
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
                }
                end
            }
        };
        if end {
            let path = slot.take().expect("a live path");
            done(path.job, path.l);
        }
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
    light: &crate::light::AreaLight,
    v: &Vertices,
    frame: &Frames,
    paths: &mut [Option<Path>; N],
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
        unreachable!("covers: triangle lights only")
    };
    // The sample's triangle and the rest of u, one lane at a time.
    let (mut p0, mut e1, mut e2, mut n) =
        (V3::default(), V3::default(), V3::default(), V3::default());
    let (mut ux, mut uy) = ([0.0; N], [0.0; N]);
    for i in 0..N {
        let (true, Some(path)) = (v.live[i], &mut paths[i]) else {
            continue;
        };
        let u: Vec2 = path.sampler.stratified_2d(1).next().expect("one point");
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

/// Continues each live path by a cosine-weighted sample of its Lambert
/// BRDF (as `Lambert::sample` and `path::radiance`), with Russian roulette;
/// hands in the paths that end.
fn brdf_sample(
    rr_depth: u32,
    v: &Vertices,
    frame: &Frames,
    paths: &mut [Option<Path>; N],
    done: &mut impl FnMut(usize, Spectrum),
) {
    let mut u = [Vec2::ZERO; N];
    for i in 0..N {
        if let (true, Some(path)) = (v.live[i], &mut paths[i]) {
            u[i] = path.sampler.next_2d();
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
    for (i, slot) in paths.iter_mut().enumerate() {
        if !v.live[i] {
            continue;
        }
        let path = slot.as_mut().expect("a live path");
        let mut end = !go[i];
        if !end {
            path.beta *= Spectrum::new(scale[0][i], scale[1][i], scale[2][i]);
            path.previous = Some((v.p.get(i), pdf[i]));
            if path.depth >= rr_depth {
                let q = path.beta.max_component().min(0.95);
                if path.sampler.next_1d() >= q {
                    end = true;
                } else {
                    path.beta = path.beta / q;
                }
            }
        }
        if end {
            let path = slot.take().expect("a live path");
            done(path.job, path.l);
        } else {
            path.ray = Ray::new(v.origin[i], next.get(i));
            path.depth += 1;
        }
    }
}
