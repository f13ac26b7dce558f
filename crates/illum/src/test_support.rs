//! Shared machinery for the tests of every module: a small seeded random
//! number generator and random geometry.

use glam::Vec3;

/// xorshift64* (Vigna 2016): fast, seeded, good enough for test inputs.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    pub fn u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in [0, 1).
    pub fn f32(&mut self) -> f32 {
        (self.u64() >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.f32()
    }

    pub fn vec3(&mut self, lo: f32, hi: f32) -> Vec3 {
        Vec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }

    /// Uniform on the unit sphere (rejection from the cube).
    pub fn unit_vector(&mut self) -> Vec3 {
        loop {
            let v = self.vec3(-1.0, 1.0);
            let l2 = v.length_squared();
            if l2 > 1e-4 && l2 <= 1.0 {
                return v / l2.sqrt();
            }
        }
    }
}

/// A scene from TOML text (no mesh files).
pub fn scene(text: &str) -> crate::scene::Scene {
    crate::scene::parse_str(text, std::path::Path::new("test.toml"), &|_| {
        Err("no meshes in tests".into())
    })
    .unwrap_or_else(|e| panic!("test scene: {e}"))
}

use glam::Vec2;

use crate::brdf::Brdf;
use crate::sampling::hash_to_unit;
use crate::spectrum::Spectrum;

/// Directional albedo ρ(ω_o) by the model's own importance sampling, with
/// its standard error (max over channels).
pub fn albedo(model: &impl Brdf, wo: Vec3, samples: u64) -> (Spectrum, f32) {
    let (mean, err) = crate::brdf::directional_albedo(model, wo, samples, 77);
    (
        Spectrum::new(mean[0] as f32, mean[1] as f32, mean[2] as f32),
        err as f32,
    )
}

/// A direction at polar angle θ and azimuth φ in the local frame.
pub fn direction(theta: f32, phi: f32) -> Vec3 {
    Vec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

/// Pearson's chi-square test of `sample` against `pdf` on a (cos θ, φ)
/// histogram of the upper hemisphere, as pbrt and Mitsuba test their BSDFs:
/// expected counts from integrating `pdf` over each cell (a 4 × 4 midpoint
/// rule in cos θ and φ), cells with fewer than 5 expected samples pooled.
/// Returns the statistic's z-score under the chi-square distribution
/// (Wilson–Hilferty); |z| > 5 means `sample` does not follow `pdf`.
pub fn chi_square_z(model: &impl Brdf, wo: Vec3, samples: u64) -> f64 {
    const NT: usize = 16;
    const NP: usize = 32;
    let cell = |w: Vec3| -> Option<usize> {
        if w.z <= 0.0 {
            return None;
        }
        let t = ((1.0 - w.z.min(1.0)) * NT as f32) as usize;
        let phi = w.y.atan2(w.x).rem_euclid(std::f32::consts::TAU);
        let p = (phi / std::f32::consts::TAU * NP as f32) as usize;
        Some(t.min(NT - 1) * NP + p.min(NP - 1))
    };
    let mut observed = vec![0.0f64; NT * NP];
    for i in 0..samples {
        let u = Vec2::new(hash_to_unit(i, 1, 0, 99), hash_to_unit(i, 1, 1, 99));
        if let Some(c) = model.sample(wo, u).and_then(|s| cell(s.wi)) {
            observed[c] += 1.0;
        }
    }
    // Integrate pdf over each cell: dω = d(cos θ) dφ.
    let mut expected = vec![0.0f64; NT * NP];
    let sub = 4;
    for (c, e) in expected.iter_mut().enumerate() {
        let (t, p) = (c / NP, c % NP);
        let (dz, dphi) = (1.0 / NT as f64, std::f64::consts::TAU / NP as f64);
        for a in 0..sub {
            for b in 0..sub {
                let z = 1.0 - (t as f64 + (a as f64 + 0.5) / sub as f64) * dz;
                let phi = (p as f64 + (b as f64 + 0.5) / sub as f64) * dphi;
                let r = (1.0 - z * z).max(0.0).sqrt();
                let w = Vec3::new((r * phi.cos()) as f32, (r * phi.sin()) as f32, z as f32);
                *e += model.pdf(wo, w) as f64 * dz * dphi / (sub * sub) as f64;
            }
        }
        *e *= samples as f64;
    }
    // Pool sparse cells, then compute the statistic.
    let (mut stat, mut dof, mut pooled_o, mut pooled_e) = (0.0, 0i64, 0.0, 0.0);
    for (o, e) in observed.iter().zip(&expected) {
        if *e < 5.0 {
            pooled_o += o;
            pooled_e += e;
        } else {
            stat += (o - e) * (o - e) / e;
            dof += 1;
        }
    }
    if pooled_e >= 5.0 {
        stat += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
        dof += 1;
    } else if pooled_o > 20.0 {
        // Samples where the pdf says almost none can land.
        return f64::INFINITY;
    }
    let k = (dof - 1).max(1) as f64;
    let h = 2.0 / (9.0 * k);
    ((stat / k).cbrt() - (1.0 - h)) / h.sqrt()
}

/// The mean red radiance the direct renderer sees along the ray from `eye`
/// to `target` over samples 0..n of pixel 0 (seed `seed`), with its
/// standard error.
pub fn direct_estimate(
    scene: &crate::scene::Scene,
    eye: Vec3,
    target: Vec3,
    n: u32,
    seed: u64,
) -> (f64, f64) {
    let ray = crate::geometry::Ray::new(eye, (target - eye).normalize());
    let shading = crate::shade::Shading::of(scene);
    let red = |i: u32| {
        let mut sampler = crate::sampling::PixelSampler::new(seed, 0, i, n);
        let mut rays = crate::shade::RayCount::default();
        crate::trace::direct::radiance(scene, &shading, &ray, &mut sampler, &mut rays).r as f64
    };
    crate::stats::Estimate::of((0..n).map(red)).result()
}

/// The direct renderer's radiance along `ray` (first sample of pixel 0, RGB
/// shading) and the number of rays it traced.
pub fn trace(scene: &crate::scene::Scene, ray: &crate::geometry::Ray) -> (Spectrum, u64) {
    let mut rays = crate::shade::RayCount::default();
    let l = crate::trace::direct::radiance(
        scene,
        &crate::shade::Shading::of(scene),
        ray,
        &mut crate::sampling::PixelSampler::new(0, 0, 0, 1),
        &mut rays,
    );
    (l, rays.0)
}
