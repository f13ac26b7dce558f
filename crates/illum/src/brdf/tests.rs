//! The physics every model must obey, checked for all of them with the
//! shared machinery of `test_support`: reciprocity, energy conservation,
//! sampling consistent with the pdf, and the course's formulas verbatim.

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

use super::cook_torrance::{Normalization, Shadowing};
use super::microfacet::beckmann_course;
use super::phong::{Form, Highlight};
use super::*;
use crate::spectrum::Spectrum;
use crate::test_support::{Rng, albedo, chi_square_z, direction};

fn copper() -> Fresnel {
    // Copper's RGB complex index (Mitsuba's reduction of the Palik data).
    Fresnel::Conductor {
        eta: Spectrum::new(0.2010, 0.9237, 1.1022),
        k: Spectrum::new(3.9133, 2.4530, 2.1421),
    }
}

fn phong(form: Form, highlight: Highlight, exponent: f32) -> Model {
    Model::Phong(Phong {
        ambient: Spectrum::gray(0.1),
        diffuse: Spectrum::new(0.5, 0.3, 0.2),
        specular: Spectrum::new(0.5, 0.7, 0.8),
        exponent,
        form,
        highlight,
    })
}

fn cook_torrance(
    distribution: NormalDistribution,
    roughness: f32,
    shadowing: Shadowing,
    diffuse: f32,
) -> Model {
    Model::CookTorrance(CookTorrance {
        diffuse: Spectrum::gray(diffuse),
        microfacet: Microfacet {
            distribution,
            roughness,
        },
        shadowing,
        fresnel: copper(),
        normalization: Normalization::Physical,
    })
}

/// Every physical model, with parameters at the edge of what is allowed.
fn physical_models() -> Vec<(String, Model)> {
    let mut v = vec![
        (
            "lambert".into(),
            Model::Lambert(Lambert {
                reflectance: Spectrum::WHITE,
            }),
        ),
        (
            "phong normalized m=1".into(),
            phong(Form::Normalized, Highlight::MirrorDirection, 1.0),
        ),
        (
            "phong normalized m=50".into(),
            phong(Form::Normalized, Highlight::MirrorDirection, 50.0),
        ),
    ];
    for d in [NormalDistribution::Beckmann, NormalDistribution::Ggx] {
        for s in [Shadowing::Smith, Shadowing::VGroove] {
            for m in [0.05f32, 0.3, 0.8] {
                v.push((
                    format!("cook-torrance {d:?} {s:?} m={m}"),
                    cook_torrance(d, m, s, 0.0),
                ));
            }
        }
    }
    v
}

#[test]
fn physical_models_are_reciprocal() {
    let mut rng = Rng::new(5);
    for (name, m) in physical_models() {
        assert!(m.is_physical(), "{name}");
        for _ in 0..500 {
            let (a, b) = (rng.unit_vector(), rng.unit_vector());
            let (a, b) = (
                Vec3::new(a.x, a.y, a.z.abs()),
                Vec3::new(b.x, b.y, b.z.abs()),
            );
            let (f, g) = (m.eval(a, b), m.eval(b, a));
            let scale = f.max_component().max(1.0);
            assert!(
                (f - g).map(f32::abs).max_component() <= 1e-4 * scale,
                "{name}: {f:?} vs {g:?}"
            );
        }
    }
}

#[test]
fn physical_models_conserve_energy_at_every_incidence() {
    for (name, m) in physical_models() {
        for deg in [0.0f32, 30.0, 60.0, 75.0, 85.0] {
            let (a, err) = albedo(&m, direction(deg.to_radians(), 0.3), 100_000);
            assert!(
                a.max_component() <= 1.0 + 4.0 * err + 1e-4,
                "{name} at {deg}°: albedo {a:?} ± {err}"
            );
        }
    }
    // Lambert's albedo is ρ at every angle (its sampling has zero variance).
    let rho = Spectrum::new(0.2, 0.5, 0.9);
    let (a, _) = albedo(&Lambert { reflectance: rho }, direction(1.2, 0.0), 1000);
    assert!((a - rho).map(f32::abs).max_component() < 1e-5);
}

#[test]
fn normalized_blinn_phong_is_reciprocal_and_nearly_energy_conserving() {
    // The (m+8)/(8π) factor is an approximation. The lobe's albedo at normal
    // incidence, ∫ (m+8)/(8π) ⟨N·H⟩^m cos θ_i dω_i by quadrature (computed
    // independently, 400 × 800 midpoint rule), is 1.024 (m = 1), 1.068 (5),
    // 1.075 (10), 1.018 (100), 1.002 (1000): so the model does not claim to
    // be physical, and with ρ_d + ρ_s = 1 stays below 1 + 0.075 ρ_s.
    let mut rng = Rng::new(6);
    for (m, lobe) in [
        (1.0f32, 1.0243f32),
        (5.0, 1.0682),
        (10.0, 1.0748),
        (100.0, 1.0181),
        (1000.0, 1.0021),
    ] {
        // ρ_s = (0.5, 0.7, 0.8), ρ_d = (0.5, 0.3, 0.2).
        let bound = 0.2 + 0.8 * lobe;
        let model = phong(Form::Normalized, Highlight::HalfVector, m);
        assert!(!model.is_physical());
        for deg in [0.0f32, 30.0, 60.0, 85.0] {
            let (a, err) = albedo(&model, direction(deg.to_radians(), 0.3), 100_000);
            assert!(
                a.max_component() <= bound + 4.0 * err,
                "m = {m} at {deg}°: {a:?}"
            );
            if deg == 0.0 {
                assert!(
                    (a.b - bound).abs() < 4.0 * err + 2e-3,
                    "m = {m}: blue albedo {} vs {bound}",
                    a.b
                );
            }
        }
        for _ in 0..200 {
            let (a, b) = (rng.unit_vector(), rng.unit_vector());
            let (a, b) = (
                Vec3::new(a.x, a.y, a.z.abs()),
                Vec3::new(b.x, b.y, b.z.abs()),
            );
            assert!(
                (model.eval(a, b) - model.eval(b, a))
                    .map(f32::abs)
                    .max_component()
                    < 1e-4
            );
        }
    }
}

#[test]
fn sampling_follows_the_pdf() {
    let mut models: Vec<(String, Model)> = vec![
        (
            "lambert".into(),
            Model::Lambert(Lambert {
                reflectance: Spectrum::gray(0.5),
            }),
        ),
        (
            "phong course m=5".into(),
            phong(Form::Course, Highlight::MirrorDirection, 5.0),
        ),
        (
            "phong normalized m=40".into(),
            phong(Form::Normalized, Highlight::MirrorDirection, 40.0),
        ),
        (
            "blinn-phong course m=10".into(),
            phong(Form::Course, Highlight::HalfVector, 10.0),
        ),
        (
            "blinn-phong normalized m=80".into(),
            phong(Form::Normalized, Highlight::HalfVector, 80.0),
        ),
    ];
    for d in [NormalDistribution::Beckmann, NormalDistribution::Ggx] {
        for m in [0.15f32, 0.5] {
            models.push((
                format!("cook-torrance {d:?} m={m}"),
                cook_torrance(d, m, Shadowing::Smith, 0.3),
            ));
        }
    }
    for (name, m) in models {
        for deg in [10.0f32, 45.0, 80.0] {
            let z = chi_square_z(&m, direction(deg.to_radians(), 0.7), 200_000);
            assert!(z < 5.0, "{name} at {deg}°: chi-square z = {z}");
        }
    }
}

#[test]
fn pdf_integrates_to_the_fraction_of_samples_returned() {
    // ∫ pdf dω over the upper hemisphere = P(sample returns a direction):
    // 1 for Lambert; below 1 where lobes reach under the horizon.
    let models = [
        Model::Lambert(Lambert {
            reflectance: Spectrum::gray(0.5),
        }),
        phong(Form::Normalized, Highlight::MirrorDirection, 20.0),
        phong(Form::Normalized, Highlight::HalfVector, 20.0),
        cook_torrance(NormalDistribution::Beckmann, 0.4, Shadowing::Smith, 0.0),
        cook_torrance(NormalDistribution::Ggx, 0.4, Shadowing::Smith, 0.5),
    ];
    for (i, m) in models.iter().enumerate() {
        let wo = direction(1.1, 0.2);
        let n = 600;
        let mut integral = 0.0f64;
        for a in 0..n {
            let z = (a as f64 + 0.5) / n as f64;
            for b in 0..2 * n {
                let phi = (b as f64 + 0.5) / (2 * n) as f64 * std::f64::consts::TAU;
                let r = (1.0 - z * z).sqrt();
                let w = Vec3::new((r * phi.cos()) as f32, (r * phi.sin()) as f32, z as f32);
                integral += m.pdf(wo, w) as f64 / n as f64 * std::f64::consts::TAU / (2 * n) as f64;
            }
        }
        let samples = 200_000;
        let returned = (0..samples)
            .filter(|&k| {
                let u = Vec2::new(
                    crate::sampling::hash_to_unit(k, 3, 0, 1),
                    crate::sampling::hash_to_unit(k, 3, 1, 1),
                );
                m.sample(wo, u).is_some()
            })
            .count() as f64
            / samples as f64;
        assert!(
            (integral - returned).abs() < 5e-3,
            "model {i}: ∫pdf = {integral}, returned {returned}"
        );
        if i == 0 {
            assert!((integral - 1.0).abs() < 1e-3);
        }
    }
}

#[test]
fn the_course_phong_model_reproduces_the_slide_formula() {
    // I_Phong = r_a·I + r_d·I·⟨N·L⟩ + r_s·I·⟨R·V⟩^m by hand, with N = z,
    // L at 30° (φ = 0), V at 20° (φ = π), m = 10, r_a = 0.1, r_d = 0.6,
    // r_s = 0.3, I = 2: R = (−sin 30°, 0, cos 30°), V = (−sin 20°, 0, cos 20°),
    // R·V = cos 10° = 0.984808, ⟨R·V⟩^10 = 0.858054.
    let (ra, rd, rs, m, i) = (0.1f32, 0.6f32, 0.3f32, 10.0f32, 2.0f32);
    let model = Phong {
        ambient: Spectrum::gray(ra),
        diffuse: Spectrum::gray(rd),
        specular: Spectrum::gray(rs),
        exponent: m,
        form: Form::Course,
        highlight: Highlight::MirrorDirection,
    };
    let l = direction(30f32.to_radians(), 0.0);
    let v = direction(20f32.to_radians(), PI);
    let by_hand = ra * i + rd * i * 30f32.to_radians().cos() + rs * i * 0.858_054;
    // The shared local shading: r_a I_a + f E cos θ_i (E = I at normal incidence).
    let shaded = model.ambient_reflectance().r * i + model.eval(l, v).r * i * l.z;
    assert!((shaded - by_hand).abs() < 1e-5, "{shaded} vs {by_hand}");
    // No highlight where N·L ≤ 0.
    assert_eq!(model.eval(direction(1.7, 0.0), v), Spectrum::BLACK);
}

#[test]
fn cook_torrance_physical_form_is_the_course_formula_with_its_d() {
    // f = F D_course G / (π (N·L)(N·V)) by hand, against the model's
    // F D G / (4 (N·L)(N·V)) with the normalized D.
    let m = 0.3f32;
    let model = CookTorrance {
        diffuse: Spectrum::BLACK,
        microfacet: Microfacet {
            distribution: NormalDistribution::Beckmann,
            roughness: m,
        },
        shadowing: Shadowing::VGroove,
        fresnel: copper(),
        normalization: Normalization::Physical,
    };
    let mut rng = Rng::new(9);
    for _ in 0..200 {
        let (a, b) = (rng.unit_vector(), rng.unit_vector());
        let (l, v) = (
            Vec3::new(a.x, a.y, a.z.abs()),
            Vec3::new(b.x, b.y, b.z.abs()),
        );
        let h = (l + v).normalize();
        let course = copper().eval(v.dot(h))
            * (beckmann_course(m, h.z) * microfacet::v_groove(l, v, h) / (PI * l.z * v.z));
        let got = model.eval(l, v);
        assert!(
            (got - course).map(f32::abs).max_component() <= 1e-4 * course.max_component().max(1e-3),
            "{got:?} vs {course:?}"
        );
    }
    // The course form: f · (N·L) = r_d (N·L) + F D_course G.
    let course = CookTorrance {
        normalization: Normalization::Course,
        diffuse: Spectrum::gray(0.2),
        ..model
    };
    let (l, v) = (direction(0.4, 0.0), direction(0.6, 2.0));
    let h = (l + v).normalize();
    let want = 0.2 * l.z
        + copper().eval(l.dot(h)).g * beckmann_course(m, h.z) * microfacet::v_groove(l, v, h);
    assert!((course.eval(l, v).g * l.z - want).abs() < 1e-5);
}

#[test]
fn the_mirror_reflects_the_view_direction_weighted_by_fresnel() {
    let mirror = Mirror { fresnel: copper() };
    let wo = direction(0.5, 1.0);
    let s = mirror.sample(wo, Vec2::ZERO).unwrap();
    assert!((s.wi - Vec3::new(-wo.x, -wo.y, wo.z)).length() < 1e-6);
    // f cos θ / pdf = F(θ).
    let f = s.f * (s.wi.z / s.pdf);
    assert!((f - copper().eval(wo.z)).map(f32::abs).max_component() < 1e-6);
    assert!(mirror.is_delta());
    assert_eq!(mirror.eval(s.wi, wo), Spectrum::BLACK);
}

#[test]
// Directions and values are quoted as Mitsuba printed them.
#[allow(clippy::approx_constant, clippy::excessive_precision)]
fn cook_torrance_with_smith_g_agrees_with_mitsubas_rough_conductor() {
    // Mitsuba 3.9.1 `roughconductor` (material = "Cu", alpha = 0.3),
    // bsdf.eval(...) / cos θ_i, evaluated with ../shared/peers/mitsuba
    // (scripts/compare-mitsuba-brdf.py does the same on 2000 random pairs).
    // GGX's Smith G₁ is exact in both: agreement to float precision. For
    // Beckmann Mitsuba uses Walter's rational approximation of G₁ (0.4%
    // per G₁), illum the exact erf form: agreement to 1%.
    #[allow(clippy::type_complexity)]
    let cases: [(NormalDistribution, [f32; 3], [f32; 3], [f32; 3]); 8] = [
        (
            NormalDistribution::Ggx,
            [-0.3, 0.2, 0.932738],
            [0.400019, -0.100005, 0.911034],
            [0.8759794, 0.5702768, 0.4699852],
        ),
        (
            NormalDistribution::Ggx,
            [0.5, 0.5, 0.707107],
            [-0.6, -0.3, 0.741620],
            [1.009357, 0.6578111, 0.5455818],
        ),
        (
            NormalDistribution::Ggx,
            [0.0, 0.0, 1.0],
            [0.8, 0.0, 0.6],
            [0.1478676, 0.09626488, 0.07937197],
        ),
        (
            NormalDistribution::Ggx,
            [-0.9, 0.1, 0.424264],
            [0.85, 0.05, 0.524404],
            [2.006280, 1.331630, 1.135065],
        ),
        (
            NormalDistribution::Beckmann,
            [-0.3, 0.2, 0.932738],
            [0.400019, -0.100005, 0.911034],
            [0.9387480, 0.6111402, 0.5036621],
        ),
        (
            NormalDistribution::Beckmann,
            [0.5, 0.5, 0.707107],
            [-0.6, -0.3, 0.741620],
            [1.289147, 0.8401538, 0.6968150],
        ),
        (
            NormalDistribution::Beckmann,
            [0.0, 0.0, 1.0],
            [0.8, 0.0, 0.6],
            [0.1362655, 0.08871166, 0.07314420],
        ),
        (
            NormalDistribution::Beckmann,
            [-0.9, 0.1, 0.424264],
            [0.85, 0.05, 0.524404],
            [2.915044, 1.934805, 1.649205],
        ),
    ];
    for (d, wi, wo, want) in cases {
        let m = cook_torrance(d, 0.3, Shadowing::Smith, 0.0);
        let got = m
            .eval(Vec3::from(wi).normalize(), Vec3::from(wo).normalize())
            .to_array();
        let tol = if d == NormalDistribution::Ggx {
            2e-4
        } else {
            1e-2
        };
        for c in 0..3 {
            assert!(
                (got[c] - want[c]).abs() <= tol * want[c],
                "{d:?} {wi:?} {wo:?}: {got:?} vs Mitsuba {want:?}"
            );
        }
    }
}

/// The values of a spec's parameters as the reader gives them when a table
/// gives none (the defaults; absent ones left out).
fn defaults(spec: &crate::params::Spec) -> crate::params::Values {
    use crate::params::{Default, Value, Values};
    let mut v = Values::default();
    for p in spec.params {
        let value = match p.default {
            Default::Number(x) => Value::Number(x),
            Default::Grey(g) => Value::Colour(Spectrum::gray(g as f32)),
            Default::Choice(c) => Value::Choice(c),
            Default::Bool(b) => Value::Bool(b),
            _ => continue,
        };
        v.set(p.name, value);
    }
    for p in spec.params {
        if let Default::SameAs(other) = p.default
            && let Some(value) = v.get(other).cloned()
        {
            v.set(p.name, value);
        }
    }
    v
}

#[test]
fn every_model_is_finite_over_the_whole_range_of_each_parameter() {
    // Each number and colour at the ends of its range (the nearest f32
    // inside an open end, 10⁶ for an unbounded one), every choice, the Fresnel keys one
    // at a time: f_r, its pdf and its samples stay finite for any pair of
    // directions above the surface, grazing ones included.
    use crate::params::{Kind, Value};
    const FRESNEL: [&str; 5] = ["conductor", "eta", "k", "ior", "f0"];
    let mut rng = Rng::new(17);
    // The f32 next to an open end: the closest value a scene may give.
    let next = |x: f64, up: bool| {
        let x = x as f32;
        let bits = x.to_bits();
        let step = if (x >= 0.0) == up { bits + 1 } else { bits - 1 };
        (if x == 0.0 {
            f32::from_bits(1).copysign(if up { 1.0 } else { -1.0 })
        } else {
            f32::from_bits(step)
        }) as f64
    };
    let ends = |i: &crate::params::Interval| {
        let lo = i.lo.map(|lo| if i.lo_open { next(lo, true) } else { lo });
        let hi = i.hi.map(|hi| if i.hi_open { next(hi, false) } else { hi });
        [lo.unwrap_or(-1e6), hi.unwrap_or(1e6)]
    };
    for m in MODELS {
        let base = defaults(m.spec);
        let mut variants = vec![base.clone()];
        for p in m.spec.params {
            let values: Vec<Value> = match p.kind {
                Kind::Number(i) => ends(&i).map(Value::Number).to_vec(),
                Kind::Colour(i) => ends(&i)
                    .map(|x| Value::Colour(Spectrum::gray(x as f32)))
                    .to_vec(),
                Kind::Choice(names) => names.iter().map(|&c| Value::Choice(c)).collect(),
                _ => continue,
            };
            for value in values {
                let mut v = base.clone();
                if FRESNEL.contains(&p.name) {
                    let mut only = crate::params::Values::default();
                    for q in m.spec.params.iter().filter(|q| !FRESNEL.contains(&q.name)) {
                        if let Some(x) = v.get(q.name) {
                            only.set(q.name, x.clone());
                        }
                    }
                    v = only;
                    if p.name == "eta" {
                        v.set("k", Value::Colour(Spectrum::gray(0.0)));
                    }
                    if p.name == "k" {
                        v.set("eta", Value::Colour(Spectrum::gray(1.5)));
                    }
                }
                v.set(p.name, value);
                variants.push(v);
            }
        }
        for v in variants {
            let model = (m.build)(&v).unwrap_or_else(|e| panic!("{}: {v:?}: {e:?}", m.spec.name));
            for k in 0..400 {
                // Grazing directions too: cos θ down to 1e-6.
                let cos = |r: f32| {
                    if k % 4 == 0 {
                        1e-6 + 1e-3 * r
                    } else {
                        r.max(1e-6)
                    }
                };
                let (ti, to) = (cos(rng.f32()).acos(), cos(rng.f32()).acos());
                let wi = direction(ti, rng.range(0.0, 2.0 * PI));
                let wo = direction(to, rng.range(0.0, 2.0 * PI));
                let f = model.eval(wi, wo);
                let pdf = model.pdf(wo, wi);
                let sample = model.sample(wo, Vec2::new(rng.f32(), rng.f32()));
                let finite = f.is_finite()
                    && pdf.is_finite()
                    && sample.is_none_or(|s| s.f.is_finite() && s.pdf.is_finite());
                assert!(
                    finite,
                    "{} {v:?}: f {f:?}, pdf {pdf}, sample {sample:?} at {wi} {wo}",
                    m.spec.name
                );
            }
        }
    }
}
