//! The local model for eight points at once: the rasterizer's fast path.
//!
//! For points p with unit normals N and one material, seen from the eye:
//!
//! L_o = r_a I_a + Σ_lights f_r(N·L, N·V, L·V) · E_L · ⟨N·L⟩ (+ L_e in front)
//!
//! with V = normalize(eye − p), the normal turned towards V on two-sided
//! materials, and E_L the irradiance each delta light (point, spot,
//! directional) delivers at normal incidence — exactly what
//! [`crate::shade::local_illumination`] computes for delta lights without
//! shadows, with the same model and light formulas ([`crate::lanes`]) and
//! the same light term ([`crate::shade::sample_term`]) run on eight lanes.
//! (It adds the terms to the ambient one light after the other, where the
//! scalar model adds their sum to it: the two agree to rounding.) Scenes with lights that have extent, shadow maps, and
//! models without a cosine form (mirror, Cook–Torrance) are shaded one
//! point at a time instead.

use glam::Vec3;

use crate::brdf::{Brdf, Lambert, Model, Phong};
use crate::lanes::{F8, Lane, V3, WIDTH};
use crate::light::{AmbientLight, Source};
use crate::scene::Material;
use crate::shade::sample_term;
use crate::spectrum::Rgb;

/// A point to shade: world position, normal (of any length: normalized
/// here, zero if degenerate) and material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadePoint {
    pub p: Vec3,
    pub n: Vec3,
    pub material: u32,
}

/// Points to shade as arrays of the x, y, z of their positions, then of
/// their normals, one array per coordinate so that eight consecutive
/// points load as lanes (the rasterizer's interpolated tile samples, its
/// lit vertices or polygons), and their materials.
#[derive(Default)]
pub struct SurfaceLanes {
    values: [Vec<f32>; 6],
    pub tags: Vec<u32>,
    pub len: usize,
}

impl SurfaceLanes {
    /// Empties the buffers, with room for `capacity` points.
    pub fn clear(&mut self, capacity: usize) {
        let room = capacity + WIDTH;
        for v in &mut self.values {
            v.resize(room, 0.0);
        }
        self.tags.resize(room, 0);
        self.len = 0;
    }

    /// The points `point(k)`, k < count.
    pub fn of(count: usize, point: impl Fn(usize) -> ShadePoint) -> Self {
        let mut lanes = Self::default();
        lanes.clear(count);
        for k in 0..count {
            let q = point(k);
            for (j, v) in q.p.to_array().into_iter().chain(q.n.to_array()).enumerate() {
                lanes.values[j][k] = v;
            }
            lanes.tags[k] = q.material;
        }
        lanes.len = count;
        lanes
    }

    /// The arrays of x, y, z of p and of n.
    pub fn arrays(&self) -> [&[f32]; 6] {
        let v = &self.values;
        [&v[0], &v[1], &v[2], &v[3], &v[4], &v[5]]
    }

    /// Appends the first `count` lanes of `v` with material `tag`.
    #[inline(always)]
    pub fn push(&mut self, v: [F8; 6], count: usize, tag: u32) {
        let at = self.len;
        for (values, v) in self.values.iter_mut().zip(v) {
            values[at..at + WIDTH].copy_from_slice(&v.0);
        }
        self.tags[at..at + count].fill(tag);
        self.len += count;
    }
}

/// What the eight-lane model needs of a scene whose lights are all delta
/// lights.
pub struct Packets<'a> {
    eye: Vec3,
    materials: &'a [Material],
    /// Whether each material's model has a form over lanes.
    lanes: Vec<bool>,
    lights: &'a [Source],
    ambient: &'a AmbientLight,
}

impl<'a> Packets<'a> {
    /// The fast path for these lights, unless one of them has extent.
    pub fn new(
        eye: Vec3,
        materials: &'a [Material],
        lights: &'a [Source],
        ambient: &'a AmbientLight,
    ) -> Option<Self> {
        let delta = |l: &Source| {
            matches!(
                l,
                Source::Point(_) | Source::Spot(_) | Source::Directional(_)
            )
        };
        let lanes = materials
            .iter()
            .map(|m| m.model.eval_cosines(0.0f32, 0.0, 0.0).is_some())
            .collect();
        lights.iter().all(delta).then_some(Self {
            eye,
            materials,
            lanes,
            lights,
            ambient,
        })
    }

    /// Whether points of `material` can be shaded here.
    pub fn supports(&self, material: u32) -> bool {
        self.lanes[material as usize]
    }

    /// L_o of points of one supported material into `out`, eight at a
    /// time (the lanes beyond the last point repeat it).
    pub fn shade(&self, points: &[ShadePoint], out: &mut [Rgb]) {
        debug_assert!(!points.is_empty() && out.len() == points.len());
        let material = points[0].material;
        for (points, out) in points.chunks(WIDTH).zip(out.chunks_mut(WIDTH)) {
            let point = |i: usize| points[i.min(points.len() - 1)];
            let (p, n) = (V3::from_fn(|i| point(i).p), V3::from_fn(|i| point(i).n));
            let l = match &self.materials[material as usize].model {
                Model::Lambert(f) => radiance(self, p, n, material, f),
                Model::Phong(f) => radiance(self, p, n, material, f),
                Model::Mirror(_) | Model::CookTorrance(_) => unsupported(),
            };
            for (i, o) in out.iter_mut().enumerate() {
                *o = Rgb::new(l[0].0[i], l[1].0[i], l[2].0[i]);
            }
        }
    }

    /// L_o (into the red, green and blue arrays `out`) of points of one
    /// supported material given as arrays of the x, y and z of their
    /// positions `p` and normals `n`; all arrays of one length, a multiple
    /// of eight.
    pub fn shade_arrays(
        &self,
        material: u32,
        p: [&[f32]; 3],
        n: [&[f32]; 3],
        out: [&mut [f32]; 3],
    ) {
        debug_assert!(p.iter().chain(&n).all(|a| a.len() == out[0].len()));
        debug_assert!(
            out[0].len().is_multiple_of(WIDTH) && out.iter().all(|a| a.len() == out[0].len())
        );
        arrays(self, material, p, n, out)
    }
}

/// [`radiance`] over arrays, eight points at a time, with the material's
/// model chosen once (so that the loop holds that model's formula only).
fn arrays(packets: &Packets, material: u32, p: [&[f32]; 3], n: [&[f32]; 3], out: [&mut [f32]; 3]) {
    match &packets.materials[material as usize].model {
        Model::Lambert(f) => over(packets, material, p, n, out, f),
        Model::Phong(f) => over(packets, material, p, n, out, f),
        Model::Mirror(_) | Model::CookTorrance(_) => unsupported(),
    }
}

fn unsupported() -> ! {
    unreachable!("Packets::supports admits models with a cosine form only")
}

/// A model with a form over lanes: f_r per channel from N·L, N·V and L·V.
trait Cosines {
    fn f_r(&self, cos_i: F8, cos_o: F8, cos_io: F8) -> [F8; 3];
}

impl Cosines for Lambert {
    #[inline(always)]
    fn f_r(&self, cos_i: F8, cos_o: F8, _: F8) -> [F8; 3] {
        self.eval_cosines(cos_i, cos_o)
    }
}

impl Cosines for Phong {
    #[inline(always)]
    fn f_r(&self, cos_i: F8, cos_o: F8, cos_io: F8) -> [F8; 3] {
        self.eval_cosines(cos_i, cos_o, cos_io)
    }
}

/// [`arrays`] for the material's model `model`.
#[inline(always)]
fn over(
    packets: &Packets,
    material: u32,
    p: [&[f32]; 3],
    n: [&[f32]; 3],
    out: [&mut [f32]; 3],
    model: &impl Cosines,
) {
    let [r, g, b] = out;
    for i in (0..r.len()).step_by(WIDTH) {
        let lanes = |a: [&[f32]; 3]| V3::from(a.map(|c| F8::load(&c[i..i + WIDTH])));
        let l = radiance(packets, lanes(p), lanes(n), material, model);
        r[i..i + WIDTH].copy_from_slice(&l[0].0);
        g[i..i + WIDTH].copy_from_slice(&l[1].0);
        b[i..i + WIDTH].copy_from_slice(&l[2].0);
    }
}

/// The local model at eight points: see the module's formula.
#[inline(always)]
fn radiance(
    packets: &Packets,
    p: V3<F8>,
    n: V3<F8>,
    material: u32,
    model: &impl Cosines,
) -> [F8; 3] {
    let zero = F8::splat(0.0);
    let m = &packets.materials[material as usize];
    let length = n.dot(n).sqrt();
    let n = n.scale(F8::select(length.gt(zero), F8::splat(1.0) / length, zero));
    let to_eye = V3::splat(packets.eye) - p;
    let distance = to_eye.dot(to_eye).sqrt();
    let seen = distance.gt(zero);
    let wo = to_eye.scale(F8::select(seen, F8::splat(1.0) / distance, zero));
    let n_v = n.dot(wo);
    // Two-sided: the normal turned towards a viewer behind it.
    let (front, back) = (n_v.gt(zero), zero.gt(n_v));
    let side = F8::select(back, F8::splat(-1.0), F8::splat(1.0));
    let (n_s, cos_o) = (n.scale(side), n_v * side);
    let ambient = packets.ambient.reflected(m.model.ambient_reflectance());
    let mut l = [
        F8::splat(ambient.r),
        F8::splat(ambient.g),
        F8::splat(ambient.b),
    ];
    for light in packets.lights {
        let (wi, intensity, k) = match light {
            Source::Point(s) => {
                let (wi, _, k) = s.incident(p);
                (wi, s.intensity, k)
            }
            Source::Spot(s) => {
                let (wi, _, k) = s.incident(p);
                (wi, s.intensity, k)
            }
            Source::Directional(d) => (V3::splat(-d.direction), d.irradiance, F8::splat(1.0)),
            Source::Area(_) | Source::Environment(_) => {
                unreachable!("Packets::new admits delta lights only")
            }
        };
        let cos_i = n_s.dot(wi);
        let f = model.f_r(cos_i, cos_o, wi.dot(wo));
        // The local model's term with E = I k, pdf 1 and weight 1, where
        // the light is above the surface (a NaN cosine, at the light, is not).
        let e = intensity.to_array().map(|e| F8::splat(e) * k);
        let one = F8::splat(1.0);
        let term = sample_term(f, e, cos_i, one, one, 1.0);
        let lit = cos_i.gt(zero);
        for c in 0..3 {
            l[c] = l[c] + F8::select(lit, term[c], zero);
        }
    }
    let emission = m.emission.to_array();
    // A one-sided material is black from behind.
    let behind = F8::select(
        back,
        F8::splat(if m.two_sided { 1.0 } else { 0.0 }),
        F8::splat(1.0),
    );
    let shown = |l: F8, e: f32| l * behind + F8::select(front, F8::splat(e), zero);
    [
        shown(l[0], emission[0]),
        shown(l[1], emission[1]),
        shown(l[2], emission[2]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{Rng, scene};

    #[test]
    fn the_arrays_get_the_bits_of_the_lanes_formula() {
        // `arrays` cuts the points into lanes and picks the model once; each
        // group of eight must get what `radiance` gives for it.
        let s = scene(
            "[camera]\neye = [0, 1, 3]\nlook_at = [0, 0, 0]\nresolution = [8, 8]\n\
             [[material]]\nname = \"m\"\nmodel = \"phong\"\nexponent = 17.5\n\
             [[light]]\ntype = \"point\"\nposition = [-2, 2.5, 2]\nintensity = 1\n\
             [[light]]\ntype = \"spot\"\nposition = [0, 3, 0]\nlook_at = [0, 0, 0]\nintensity = 4\nexponent = 3\n\
             [[light]]\ntype = \"directional\"\ndirection = [-1, -0.5, -0.3]\nirradiance = 0.7\n\
             [[shape]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"m\"\n",
        );
        let packets =
            Packets::new(s.camera.eye, &s.materials, &s.lights, &s.ambient).expect("delta lights");
        let mut rng = Rng::new(5);
        for _ in 0..500 {
            let values: Vec<f32> = (0..6 * WIDTH).map(|_| rng.vec3(-1.5, 1.5).x).collect();
            let a = |k: usize| &values[k * WIDTH..(k + 1) * WIDTH];
            let (p, n) = ([a(0), a(1), a(2)], [a(3), a(4), a(5)]);
            let mut l = [[0.0; WIDTH]; 3];
            let [r, g, b] = &mut l;
            arrays(&packets, 0, p, n, [r, g, b]);
            let lanes = |a: [&[f32]; 3]| V3::from(a.map(F8::load));
            let Model::Phong(model) = &s.materials[0].model else {
                panic!("a Phong material")
            };
            let want = radiance(&packets, lanes(p), lanes(n), 0, model);
            for (l, want) in l.iter().zip(want) {
                for (a, b) in l.iter().zip(want.0) {
                    assert_eq!(a.to_bits(), b.to_bits());
                }
            }
        }
    }
}
