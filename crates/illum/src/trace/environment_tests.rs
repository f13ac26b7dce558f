//! The direct renderer under an environment light, against the irradiance
//! of the sky computed independently.

use std::f64::consts::PI;
use std::sync::Arc;

use glam::Vec3;

use crate::film::Image;
use crate::geometry::Ray;
use crate::light::{EnvironmentMap, Source};
use crate::radiometry::irradiance;
use crate::scene::Scene;
use crate::test_support::{direct_estimate, scene};

const EYE: Vec3 = Vec3::new(0.0, 1.0, 3.0);

fn sky(render: &str) -> Scene {
    scene(&format!(
        "[camera]\neye = [0, 1, 3]\nlook_at = [0, 0, 0]\n[render]\n{render}\n\
         [[material]]\nname = \"floor\"\nmodel = \"lambert\"\nreflectance = 0.5\n\
         [[light]]\ntype = \"environment\"\nradiance = 2\n\
         [[shape]]\ntype = \"quad\"\ncorner = [-50, 0, 50]\nu = [100, 0, 0]\nv = [0, 0, -100]\nmaterial = \"floor\"\n"
    ))
}

/// Mean and standard error of the red radiance along EYE → target.
fn estimate(s: &Scene, target: Vec3, n: u32) -> (f64, f64) {
    direct_estimate(s, EYE, target, n, 1)
}

#[test]
fn a_floor_under_a_uniform_sky_reflects_rho_l() {
    // E = π L (the radiometry module's uniform sky), L_o = ρ/π · E.
    let want = 0.5 / PI * irradiance::uniform_sky(2.0);
    for render in ["light_samples = 4", "light_samples = 4\nmis = false"] {
        let (mean, err) = estimate(&sky(render), Vec3::ZERO, 4000);
        assert!(
            (mean - want).abs() < 4.0 * err,
            "{render}: {mean} ± {err} vs {want}"
        );
    }
    // A camera ray into the sky sees its radiance.
    let s = sky("");
    let up = Ray::new(EYE, Vec3::new(0.0, 1.0, 0.2).normalize());
    assert_eq!(crate::test_support::trace(&s, &up).0.r, 2.0);
}

#[test]
fn a_floor_under_a_map_receives_the_maps_irradiance() {
    // An 8 × 4 map, brighter in some texels; the top two rows are the upper
    // hemisphere. E = Σ_texels M · ∫_cell cos θ dω with
    // ∫_cell cos θ dω = Δφ (sin² θ₁ − sin² θ₀) / 2.
    let (w, h) = (8usize, 4usize);
    let pixels: Vec<[f32; 3]> = (0..w * h)
        .map(|i| {
            let v = 0.1 + ((i * 5) % 7) as f32;
            [v, v, v]
        })
        .collect();
    let mut want = 0.0f64;
    for y in 0..h / 2 {
        let (t0, t1) = (PI * y as f64 / h as f64, PI * (y + 1) as f64 / h as f64);
        let cell = (2.0 * PI / w as f64) * (t1.sin().powi(2) - t0.sin().powi(2)) / 2.0;
        for x in 0..w {
            want += pixels[y * w + x][0] as f64 * cell;
        }
    }
    let want = 0.5 / PI * 2.0 * want; // ρ/π · scale · E_map
    let map = Arc::new(
        EnvironmentMap::new(&Image {
            width: w,
            height: h,
            pixels,
            name: None,
        })
        .unwrap(),
    );
    for render in ["light_samples = 4", "light_samples = 4\nmis = false"] {
        let mut s = sky(render);
        let Source::Environment(e) = &mut s.lights[0] else {
            panic!("the environment light")
        };
        e.map = Some(map.clone());
        let (mean, err) = estimate(&s, Vec3::ZERO, 8000);
        assert!(
            (mean - want).abs() < 4.0 * err,
            "{render}: {mean} ± {err} vs {want}"
        );
    }
}
