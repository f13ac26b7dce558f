//! The path tracer against closed forms of the rendering equation.

use glam::Vec3;

use crate::brdf::{Lambert, Model};
use crate::geometry::{Mesh, Ray};
use crate::light::{AmbientLight, EnvironmentLight, Source};
use crate::raster::uv_sphere;
use crate::sampling::PixelSampler;
use crate::scene::{
    Camera, Geometry, Material, Object, RenderSettings, RendererKind, Scene, TraceSettings,
};
use crate::shade::{RayCount, Shading};
use crate::spectrum::Spectrum;
use crate::stats::Estimate;
use crate::test_support::{Rng, scene};

/// Mean and standard error of the red radiance of `n` path samples along
/// directions from `eye` drawn by `direction`.
fn estimate(s: &Scene, eye: Vec3, n: u32, direction: impl Fn(&mut Rng) -> Vec3) -> (f64, f64) {
    let mut rng = Rng::new(11);
    let mut e = Estimate::default();
    for i in 0..n {
        let ray = Ray::new(eye, direction(&mut rng));
        let mut sampler = PixelSampler::new(3, i as u64, 0, 1);
        e.add(path_red(s, &ray, &mut sampler));
    }
    e.result()
}

/// The path tracer's red radiance along `ray`.
fn path_red(s: &Scene, ray: &Ray, sampler: &mut PixelSampler) -> f64 {
    let mut rays = RayCount::default();
    super::path::radiance(s, &Shading::of(s), ray, sampler, &mut rays).r as f64
}

fn settings(max_depth: u32, rr_depth: u32) -> RenderSettings {
    RenderSettings {
        renderer: RendererKind::Path,
        trace: TraceSettings {
            max_depth,
            rr_depth,
        },
        ..RenderSettings::default()
    }
}

/// Inside a closed sphere (normals inwards) of Lambert albedo ρ emitting L_e.
fn furnace(rho: f32, max_depth: u32, rr_depth: u32) -> Scene {
    let mut m = uv_sphere(12, 24);
    for t in &mut m.indices {
        t.swap(1, 2);
    }
    let mesh = Mesh { normals: None, ..m };
    let camera = Camera::new(Vec3::ZERO, Vec3::Z, Vec3::Y, 60.0, 4, 4).unwrap();
    let material = Material {
        name: "wall".into(),
        model: Model::Lambert(Lambert {
            reflectance: Spectrum::gray(rho),
        }),
        emission: Spectrum::gray(1.0),
        two_sided: true,
    };
    Scene::new(
        camera,
        settings(max_depth, rr_depth),
        vec![material],
        Vec::new(),
        AmbientLight::default(),
        vec![Object {
            geometry: Geometry::Mesh(mesh),
            material: 0,
        }],
    )
}

fn assert_within(got: (f64, f64), want: f64, what: &str) {
    assert!(
        (got.0 - want).abs() < 4.0 * got.1 + 1e-5 * want,
        "{what}: {} ± {} vs {want}",
        got.0,
        got.1
    );
}

#[test]
fn a_furnace_converges_to_the_geometric_series() {
    // L = L_e (1 + ρ + … + ρ^(k−1)) for max_depth k; L_e / (1 − ρ) unbounded,
    // with Russian roulette from the first bounce or from the 40th.
    let rho = 0.6f32;
    let uniform = |r: &mut Rng| r.unit_vector();
    for k in [1u32, 2, 3, 5] {
        let want: f64 = (0..k).map(|i| (rho as f64).powi(i as i32)).sum();
        let got = estimate(&furnace(rho, k, 1000), Vec3::ZERO, 4000, uniform);
        assert_within(got, want, &format!("max_depth {k}"));
    }
    let want = 1.0 / (1.0 - rho as f64);
    for rr in [1, 40] {
        let got = estimate(&furnace(rho, 1024, rr), Vec3::ZERO, 20_000, uniform);
        assert_within(got, want, &format!("unbounded, rr_depth {rr}"));
    }
}

#[test]
fn a_white_lambert_sphere_vanishes_in_a_white_furnace() {
    // Albedo 1 under a uniform environment of radiance 1: every ray sees 1.
    let text = "[camera]\neye = [0, 0, 4]\nlook_at = [0, 0, 0]\n[render]\nrenderer = \"path\"\nmax_depth = 16\n\
        [[material]]\nname = \"white\"\nmodel = \"lambert\"\nreflectance = 1\n\
        [[light]]\ntype = \"environment\"\nradiance = 1\n\
        [[shape]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"white\"\n";
    let s = scene(text);
    assert!(matches!(
        s.lights[0],
        Source::Environment(EnvironmentLight { .. })
    ));
    let eye = Vec3::new(0.0, 0.0, 4.0);
    // Rays at the sphere, at random points of its visible disk.
    let got = estimate(&s, eye, 4000, |r| {
        let target = 0.95 * Vec3::new(r.range(-0.7, 0.7), r.range(-0.7, 0.7), 0.0);
        (target - eye).normalize()
    });
    assert_within(got, 1.0, "white furnace");
    assert!(got.1 < 0.05, "MIS keeps the noise low: ± {}", got.1);
}

#[test]
fn an_energy_conserving_microfacet_sphere_is_no_brighter_than_its_white_furnace() {
    // Under a uniform environment of radiance 1, a convex surface (which
    // never sees itself) has L_o(ω_o) = ∫ f_r cos θ_i dω_i, its albedo,
    // which is at most 1 for a BRDF that conserves energy. F = 1 (Schlick
    // with F₀ = 1), so only D and G lose light; as m → 0 the facets tend to
    // a perfect mirror of albedo 1, so at m = 0.05 little is lost.
    let eye = Vec3::new(0.0, 0.0, 4.0);
    for d in ["beckmann", "ggx"] {
        for g in ["smith", "v-groove"] {
            for m in [0.05f32, 0.3, 0.8] {
                let text = format!(
                    "[camera]\neye = [0, 0, 4]\nlook_at = [0, 0, 0]\n[render]\nrenderer = \"path\"\nmax_depth = 16\n\
                     [[material]]\nname = \"facets\"\nmodel = \"cook-torrance\"\ndistribution = \"{d}\"\n\
                     shadowing = \"{g}\"\nroughness = {m}\nf0 = 1\n\
                     [[light]]\ntype = \"environment\"\nradiance = 1\n\
                     [[shape]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"facets\"\n"
                );
                let got = estimate(&scene(&text), eye, 4000, |r| {
                    let target = 0.95 * Vec3::new(r.range(-0.7, 0.7), r.range(-0.7, 0.7), 0.0);
                    (target - eye).normalize()
                });
                let what = format!("{d}, {g}, m = {m}: {} ± {}", got.0, got.1);
                assert!(got.0 <= 1.0 + 4.0 * got.1, "brighter than the sky: {what}");
                if m == 0.05 {
                    assert!(got.0 > 0.95, "nearly a mirror: {what}");
                }
            }
        }
    }
}

#[test]
fn with_two_segments_the_path_tracer_is_the_direct_renderer() {
    // Direct light from an area light and a point light on a rough copper
    // floor and a Lambert sphere; no ambient term.
    let text = "[camera]\neye = [0, 2, 4]\nlook_at = [0, 0, 0]\n[render]\nmax_depth = 2\n\
        [[material]]\nname = \"cu\"\nmodel = \"cook-torrance\"\nconductor = \"Cu\"\nroughness = 0.3\n\
        [[material]]\nname = \"white\"\nmodel = \"lambert\"\nreflectance = 0.7\n\
        [[material]]\nname = \"lamp\"\nmodel = \"lambert\"\nreflectance = 0\nemission = 5\n\
        [[light]]\ntype = \"point\"\nposition = [1, 2, 1]\nintensity = 3\n\
        [[shape]]\ntype = \"quad\"\ncorner = [-5, 0, 5]\nu = [10, 0, 0]\nv = [0, 0, -10]\nmaterial = \"cu\"\n\
        [[shape]]\ntype = \"sphere\"\ncenter = [0.5, 0.5, 0]\nradius = 0.5\nmaterial = \"white\"\n\
        [[shape]]\ntype = \"quad\"\ncorner = [-2, 1.5, -1]\nu = [1, 0, 0]\nv = [0, 0, 1]\nmaterial = \"lamp\"\n";
    let mut s = scene(text);
    let eye = Vec3::new(0.0, 2.0, 4.0);
    let targets = [Vec3::new(-0.8, 0.0, -0.2), Vec3::new(0.3, 0.6, 0.3)];
    for target in targets {
        let dir = (target - eye).normalize();
        s.settings.renderer = RendererKind::Path;
        let path = estimate(&s, eye, 20_000, |_| dir);
        let direct = Estimate::of((0..20_000u64).map(|i| {
            let mut sampler = PixelSampler::new(9, i, 0, 1);
            let mut rays = RayCount::default();
            super::direct::radiance(
                &s,
                &Shading::of(&s),
                &Ray::new(eye, dir),
                &mut sampler,
                &mut rays,
            )
            .r as f64
        }))
        .result();
        let sigma = (path.1 * path.1 + direct.1 * direct.1).sqrt();
        assert!(
            (path.0 - direct.0).abs() < 4.0 * sigma,
            "{target}: path {path:?} vs direct {direct:?}"
        );
        assert!(path.0 > 0.01);
    }
}

#[test]
fn a_one_sided_surface_is_black_from_behind() {
    // A quad whose front faces +z (u × v), with the camera and a point
    // light behind it: two-sided, it reflects the light (and, in the direct
    // renderer, the ambient term) there; one-sided, it is black.
    let text = |two_sided: bool| {
        format!(
            "[camera]\neye = [0, 0, -3]\nlook_at = [0, 0, 0]\n\
             [[material]]\nname = \"m\"\nmodel = \"lambert\"\nreflectance = 0.5\ntwo_sided = {two_sided}\n\
             [[light]]\ntype = \"ambient\"\nintensity = 0.2\n\
             [[light]]\ntype = \"point\"\nposition = [0, 0, -2]\nintensity = 4\n\
             [[shape]]\ntype = \"quad\"\ncorner = [-1, -1, 0]\nu = [2, 0, 0]\nv = [0, 2, 0]\nmaterial = \"m\"\n"
        )
    };
    let eye = Vec3::new(0.0, 0.0, -3.0);
    let ray = Ray::new(eye, Vec3::Z);
    let direct = |two_sided| {
        crate::test_support::trace(&scene(&text(two_sided)), &ray)
            .0
            .r
    };
    let path = |two_sided| estimate(&scene(&text(two_sided)), eye, 16, |_| Vec3::Z).0;
    // Point light: 0.5/π · 4/2² ≈ 0.159, plus the ambient 0.5 · 0.2 (direct only).
    assert!(
        (direct(true) - (0.5 / std::f32::consts::PI + 0.1)).abs() < 1e-4,
        "{}",
        direct(true)
    );
    assert!(
        (path(true) - 0.5 / std::f64::consts::PI).abs() < 1e-4,
        "{}",
        path(true)
    );
    assert_eq!(direct(false), 0.0);
    assert_eq!(path(false), 0.0);
}

#[test]
fn the_sobol_sampler_converges_to_the_same_furnace() {
    // 4096 Sobol samples of one pixel: the furnace's L_e / (1 − ρ) again.
    let s = furnace(0.6, 1024, 3);
    let dir = Vec3::new(0.3, -0.2, 1.0).normalize();
    let n = 4096;
    let got = Estimate::of((0..n).map(|i| {
        let mut sampler =
            PixelSampler::new(5, 0, i, n).with_kind(crate::sampling::SamplerKind::Sobol);
        path_red(&s, &Ray::new(Vec3::ZERO, dir), &mut sampler)
    }));
    assert_within(got.result(), 2.5, "Sobol furnace");
}

/// The path tracer in lanes gives each of `n` paths from `eye` the bits
/// the one-by-one path tracer gives it.
fn assert_lanes_match(s: &Scene, eye: Vec3, n: usize) {
    let shading = Shading::of(s);
    let start = |i: usize| {
        let mut rng = Rng::new(i as u64);
        let ray = Ray::new(eye, rng.unit_vector());
        (ray, PixelSampler::new(3, i as u64, 0, 1))
    };
    let mut lanes = vec![None; n];
    let mut lane_rays = RayCount::default();
    super::path_lanes::render_jobs(
        s,
        &shading,
        n,
        start,
        |i, l| lanes[i] = Some(l),
        &mut lane_rays,
    );
    let mut rays = RayCount::default();
    for (i, got) in lanes.into_iter().enumerate() {
        let (ray, mut sampler) = start(i);
        let want = super::path::radiance(s, &shading, &ray, &mut sampler, &mut rays);
        let got = got.expect("every path handed in");
        assert_eq!(
            got.to_array().map(f32::to_bits),
            want.to_array().map(f32::to_bits),
            "path {i}: {got:?} vs {want:?}"
        );
    }
    assert_eq!(lane_rays, rays);
}

#[test]
fn the_path_tracer_in_lanes_gives_every_furnace_path_the_same_bits() {
    // Emission found after BRDF samples (MIS against the light's triangles),
    // light samples, the end at max_depth and Russian roulette from the
    // first bounce.
    for (k, rr) in [(1, 1000), (5, 1000), (1024, 1)] {
        assert_lanes_match(&furnace(0.6, k, rr), Vec3::ZERO, 500);
    }
}

#[test]
fn the_path_tracer_in_lanes_gives_the_same_bits_with_every_model_and_light() {
    // Lambert vertices in lanes, every other material one by one; the
    // samples of area lights of triangles drawn in lanes, those of the
    // others (point, directional, a sphere emitter, the environment) by the
    // lights one lane at a time.
    let text = |model: &str, lights: &str| {
        format!(
            "[camera]\neye = [0, 2, 4]\nlook_at = [0, 0, 0]\n[render]\nrenderer = \"path\"\nrr_depth = 2\n\
            [[material]]\nname = \"m\"\n{model}\n\
            [[material]]\nname = \"white\"\nmodel = \"lambert\"\nreflectance = 0.7\ntwo_sided = true\n\
            [[material]]\nname = \"lamp\"\nmodel = \"lambert\"\nreflectance = 0\nemission = 5\n\
            {lights}\
            [[shape]]\ntype = \"quad\"\ncorner = [-5, 0, 5]\nu = [10, 0, 0]\nv = [0, 0, -10]\nmaterial = \"m\"\n\
            [[shape]]\ntype = \"sphere\"\ncenter = [0.5, 0.5, 0]\nradius = 0.5\nmaterial = \"white\"\n\
            [[shape]]\ntype = \"quad\"\ncorner = [-2, 1.5, -1]\nu = [1, 0, 0]\nv = [0, 0, 1]\nmaterial = \"lamp\"\n"
        )
    };
    let models = [
        "model = \"lambert\"\nreflectance = 0.5",
        "model = \"phong\"\ndiffuse = 0.5\nspecular = 0.3\nexponent = 20",
        "model = \"cook-torrance\"\nconductor = \"Cu\"\nroughness = 0.3",
        "model = \"mirror\"\nf0 = 0.9",
    ];
    let lights = [
        "",
        "[[light]]\ntype = \"point\"\nposition = [1, 2, 1]\nintensity = 3\n\
         [[light]]\ntype = \"directional\"\ndirection = [0, -1, -1]\nirradiance = 0.5\n",
        "[[light]]\ntype = \"environment\"\nradiance = 0.3\n\
         [[shape]]\ntype = \"sphere\"\ncenter = [-1, 1, 0]\nradius = 0.2\nmaterial = \"lamp\"\n",
    ];
    for model in models {
        for light in lights {
            assert_lanes_match(&scene(&text(model, light)), Vec3::new(0.0, 2.0, 4.0), 200);
        }
    }
}
