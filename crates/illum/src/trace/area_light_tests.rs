//! The direct renderer under area lights, against closed forms of the
//! radiometry module and an independent estimate by solid angle.

use std::f64::consts::PI;

use glam::{DVec3, Vec3};

use crate::brdf::lobe::cosine_hemisphere;
use crate::geometry::{Frame, Ray};
use crate::radiometry::irradiance;
use crate::scene::Scene;
use crate::shade::power_heuristic;
use crate::test_support::{Rng, direct_estimate, scene};

/// A Lambert floor y = 0 of reflectance 0.5 seen from `EYE`, and what the
/// test adds.
fn floor(render: &str, extra: &str) -> Scene {
    scene(&format!(
        "[camera]\neye = [3, 1, 3]\nlook_at = [0, 0, 0]\n[render]\n{render}\n\
         [[material]]\nname = \"floor\"\nmodel = \"lambert\"\nreflectance = 0.5\n\
         [[material]]\nname = \"lamp\"\nmodel = \"lambert\"\nreflectance = 0\nemission = 3\n\
         [[shape]]\ntype = \"quad\"\ncorner = [-20, 0, 20]\nu = [40, 0, 0]\nv = [0, 0, -40]\nmaterial = \"floor\"\n{extra}"
    ))
}

const EYE: Vec3 = Vec3::new(3.0, 1.0, 3.0);

/// The mean red radiance over `n` samples of the ray from EYE to `target`,
/// and its standard error.
fn estimate(s: &Scene, target: Vec3, n: u32) -> (f64, f64) {
    direct_estimate(s, EYE, target, n, 5)
}

fn assert_within(got: (f64, f64), want: f64, what: &str) {
    let (mean, err) = got;
    assert!(
        (mean - want).abs() < 4.0 * err + 1e-6 * want,
        "{what}: {mean} ± {err} vs {want}"
    );
}

const DISK: &str = "[[shape]]\ntype = \"disk\"\ncenter = [0, 2, 0]\nnormal = [0, -1, 0]\nradius = 1\nmaterial = \"lamp\"\n";

#[test]
fn a_disk_light_gives_the_closed_form_on_its_axis() {
    // L_o = ρ/π · π L sin²θ with sin θ = R / √(R² + h²) = 1/√5.
    let e = irradiance::disk_source(3.0, (1.0f64 / 5f64.sqrt()).asin()).unwrap();
    let want = 0.5 / PI * e;
    for render in ["light_samples = 4", "light_samples = 4\nmis = false"] {
        let s = floor(render, DISK);
        assert_within(estimate(&s, Vec3::ZERO, 4000), want, render);
    }
}

#[test]
fn a_sphere_light_gives_the_closed_form_below_it() {
    // A sphere of radius r at height d: E = π L (r/d)² at normal incidence.
    let s = floor(
        "light_samples = 2",
        "[[shape]]\ntype = \"sphere\"\ncenter = [0, 3, 0]\nradius = 0.5\nmaterial = \"lamp\"\n",
    );
    let want = 0.5 / PI * irradiance::sphere_source(3.0, 0.5, 3.0).unwrap();
    assert_within(estimate(&s, Vec3::ZERO, 4000), want, "sphere");
}

#[test]
fn the_area_light_estimate_equals_the_solid_angle_estimate() {
    // A tilted quad light off to the side of the shaded point: the
    // renderer samples it by area; here the same irradiance is estimated by
    // cosine-weighted directions that hit it or not (ρ L per hit), and
    // computed by Lambert's polygon formula.
    let quad = "[[shape]]\ntype = \"quad\"\ncorner = [-1.5, 1.2, -0.5]\nu = [1, 0, 0]\nv = [0, 0.6, 1.2]\nmaterial = \"lamp\"\n";
    let s = floor("light_samples = 4", quad);
    let p = Vec3::new(0.2, 0.0, 0.3);
    let by_area = estimate(&s, p, 4000);

    let frame = Frame::from_normal(Vec3::Y);
    let mut rng = Rng::new(8);
    let n = 200_000;
    let mut hits = 0u32;
    for _ in 0..n {
        let wi = frame.to_world(cosine_hemisphere(glam::Vec2::new(rng.f32(), rng.f32())));
        let ray = Ray::new(p + Vec3::Y * 1e-4, wi);
        if let Some(it) = s.intersect(&ray, f32::INFINITY)
            && s.emitters[it.object as usize].is_some()
            && it.ng.dot(wi) < 0.0
        {
            hits += 1;
        }
    }
    let q = hits as f64 / n as f64;
    let by_solid_angle = (0.5 * 3.0 * q, 0.5 * 3.0 * (q * (1.0 - q) / n as f64).sqrt());
    let (mean_a, err_a) = by_area;
    let (mean_w, err_w) = by_solid_angle;
    let sigma = (err_a * err_a + err_w * err_w).sqrt();
    assert!(
        (mean_a - mean_w).abs() < 4.0 * sigma,
        "by area {mean_a} ± {err_a}, by solid angle {mean_w} ± {err_w}"
    );
    let corner = DVec3::new(-1.5, 1.2, -0.5);
    let (u, v) = (DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 0.6, 1.2));
    let e = irradiance::polygon(
        3.0,
        &[corner, corner + u, corner + u + v, corner + v],
        p.as_dvec3(),
        DVec3::Y,
    )
    .unwrap();
    assert_within(by_area, 0.5 / PI * e, "Lambert's polygon formula");
}

#[test]
fn a_small_occluder_leaves_an_umbra_of_exactly_the_ambient_term() {
    // A sphere of radius 0.5 at height 1 between the floor and a disk
    // light of radius 0.2 at height 2: the floor point below is in the
    // umbra (the disk subtends less than the sphere); a point far aside
    // receives about L Ω cos θ (the disk is small seen from there).
    let s = floor(
        "light_samples = 8",
        "[[light]]\ntype = \"ambient\"\nintensity = 0.1\n\
         [[shape]]\ntype = \"disk\"\ncenter = [0, 2, 0]\nnormal = [0, -1, 0]\nradius = 0.2\nmaterial = \"lamp\"\n\
         [[shape]]\ntype = \"sphere\"\ncenter = [0, 1, 0]\nradius = 0.5\nmaterial = \"floor\"\n",
    );
    let (umbra, err) = estimate(&s, Vec3::new(0.05, 0.0, 0.05), 200);
    assert_eq!(err, 0.0, "no noise in the umbra");
    assert!((umbra - 0.5 * 0.1).abs() < 1e-7, "r_a I_a ρ: {umbra}");
    let aside = Vec3::new(1.5, 0.0, -1.0);
    let (lit, _) = estimate(&s, aside, 200);
    let to = Vec3::new(0.0, 2.0, 0.0) - aside;
    let (d2, cos) = (to.length_squared() as f64, (to.y / to.length()) as f64);
    let omega = PI * 0.04 * cos / d2;
    let want = 0.5 / PI * irradiance::small_source(3.0, omega, cos).unwrap();
    assert!(
        ((lit - umbra) - want).abs() < 0.02 * want,
        "{} vs {want}",
        lit - umbra
    );
}

#[test]
fn the_two_strategies_weights_sum_to_one() {
    let mut rng = Rng::new(2);
    for _ in 0..1000 {
        let (a, b) = (rng.range(0.0, 10.0), rng.range(0.0, 1000.0));
        let sum = power_heuristic(a, b) + power_heuristic(b, a);
        assert!((sum - 1.0).abs() < 1e-6, "{a}, {b}: {sum}");
    }
    assert_eq!(power_heuristic(f32::INFINITY, 3.0), 1.0);
}

#[test]
fn light_sampling_alone_and_mis_agree_on_a_glossy_surface() {
    // A rough copper floor under a large tilted quad light, seen near the
    // mirror direction: the BRDF-sampled half of MIS must add exactly what
    // its weights take from the light-sampled half.
    let text = |mis: bool| {
        format!(
            "[camera]\neye = [3, 1, 3]\nlook_at = [0, 0, 0]\n[render]\nlight_samples = 4\nmis = {mis}\n\
             [[material]]\nname = \"cu\"\nmodel = \"cook-torrance\"\nconductor = \"Cu\"\nroughness = 0.15\n\
             [[material]]\nname = \"lamp\"\nmodel = \"lambert\"\nreflectance = 0\nemission = 3\n\
             [[shape]]\ntype = \"quad\"\ncorner = [-20, 0, 20]\nu = [40, 0, 0]\nv = [0, 0, -40]\nmaterial = \"cu\"\n\
             [[shape]]\ntype = \"quad\"\ncorner = [-3, 0.5, -3]\nu = [2, 0, 0]\nv = [0, 1.5, 1.5]\nmaterial = \"lamp\"\n"
        )
    };
    let target = Vec3::new(-0.3, 0.0, -0.3);
    let with = estimate(&scene(&text(true)), target, 20_000);
    let without = estimate(&scene(&text(false)), target, 20_000);
    let sigma = (with.1 * with.1 + without.1 * without.1).sqrt();
    assert!(with.0 > 0.01, "the highlight is lit: {with:?}");
    assert!(
        (with.0 - without.0).abs() < 4.0 * sigma,
        "MIS {with:?} vs light sampling {without:?}"
    );
    assert!(
        with.1 < without.1,
        "MIS reduces the noise: {with:?} vs {without:?}"
    );
}
