//! Spectral mode: the scene's materials and lights at the three wavelengths
//! a camera sample carries.
//!
//! Each camera sample draws λ₀, λ₁, λ₂ (hero wavelengths, pbrt-v4's visible
//! density, [`SampledWavelengths`]); every RGB parameter becomes its value
//! at those wavelengths in the three channels of a [`Spectrum`], and the
//! renderer then runs unchanged. Its radiance turns into linear sRGB by the
//! Monte Carlo estimate of XYZ ([`crate::spectrum::estimate`]).
//!
//! - reflectances (ρ, r_a, r_d, r_s, F₀): Smits' uplift ([`Reflectance`]);
//! - emitted radiance and light intensities: D65 tinted by the uplift
//!   ([`Illuminant`]); an environment map's texels when they are looked up;
//! - a measured metal's η + iκ: its tables at each λ — the course's
//!   r_s(λ, α), evaluated per wavelength;
//! - an explicit η, κ per channel: the uplift scaled like an illuminant
//!   without D65 (a smooth curve through the three values);
//! - scalars (roughness, exponent, a dielectric's n): unchanged.

use crate::brdf::{CookTorrance, Fresnel, Lambert, Mirror, Model, Phong};
use crate::light::{
    AmbientLight, AreaLight, DirectionalLight, EnvironmentLight, PointLight, Source, SpotLight,
};
use crate::scene::{Material, Scene};
use crate::shade::Shading;
use crate::spectrum::{Illuminant, Reflectance, Rgb, SampledWavelengths, Spectrum};

fn at3(w: &SampledWavelengths, f: impl Fn(f64) -> f64) -> Spectrum {
    let l = w.lambda();
    Rgb::new(f(l[0]) as f32, f(l[1]) as f32, f(l[2]) as f32)
}

/// The entry for colour `c`, made on first use.
fn cached<T: Copy>(cache: &mut Vec<(Rgb, T)>, c: Rgb, make: impl FnOnce(Rgb) -> T) -> T {
    if let Some((_, v)) = cache.iter().find(|(k, _)| *k == c) {
        return *v;
    }
    let v = make(c);
    cache.push((c, v));
    v
}

/// Turns RGB parameters into their values at one sample's wavelengths. The
/// uplifted spectra of the colours met so far are kept, since a scene has
/// few distinct colours and every camera sample needs them again.
#[derive(Default)]
pub struct Specializer {
    reflectances: Vec<(Rgb, Reflectance)>,
    illuminants: Vec<(Rgb, Illuminant)>,
}

impl Specializer {
    /// A reflectance in [0, 1] at the wavelengths.
    pub fn reflectance(&mut self, c: Rgb, w: &SampledWavelengths) -> Spectrum {
        if c.is_black() {
            return Spectrum::BLACK;
        }
        let r = cached(&mut self.reflectances, c, Reflectance::from_rgb);
        at3(w, |l| r.eval(l))
    }

    /// An emitted colour at the wavelengths.
    pub fn illuminant(&mut self, c: Rgb, w: &SampledWavelengths) -> Spectrum {
        if c.is_black() {
            return Spectrum::BLACK;
        }
        let i = cached(&mut self.illuminants, c, Illuminant::from_rgb);
        at3(w, |l| i.eval(l))
    }

    /// Any positive RGB quantity (not a reflectance) as a smooth curve.
    fn unbounded(&mut self, c: Rgb, w: &SampledWavelengths) -> Spectrum {
        let s = c.max_component().max(0.0);
        if s == 0.0 {
            return Spectrum::BLACK;
        }
        self.reflectance(c / s, w) * s
    }

    pub fn fresnel(&mut self, f: &Fresnel, w: &SampledWavelengths) -> Fresnel {
        match f {
            Fresnel::Schlick { f0 } => Fresnel::Schlick {
                f0: self.reflectance(*f0, w),
            },
            Fresnel::Dielectric { eta } => Fresnel::Dielectric { eta: *eta },
            Fresnel::Conductor { eta, k } => Fresnel::Conductor {
                eta: self.unbounded(*eta, w),
                k: self.unbounded(*k, w),
            },
            Fresnel::Measured(c) => {
                // The tables span about 300–886 nm; beyond, the end values hold.
                let value = |s: &crate::spectrum::Sampled, l: f64| {
                    let (lo, hi) = (
                        s.wavelengths()[0],
                        *s.wavelengths().last().expect("non-empty table"),
                    );
                    s.eval(l.clamp(lo, hi)).unwrap_or(0.0)
                };
                Fresnel::Conductor {
                    eta: at3(w, |l| value(&c.eta_spectrum, l)),
                    k: at3(w, |l| value(&c.k_spectrum, l)),
                }
            }
        }
    }

    /// The model with its RGB parameters at the wavelengths.
    pub fn model(&mut self, m: &Model, w: &SampledWavelengths) -> Model {
        match m {
            Model::Lambert(l) => Model::Lambert(Lambert {
                reflectance: self.reflectance(l.reflectance, w),
            }),
            Model::Mirror(m) => Model::Mirror(Mirror {
                fresnel: self.fresnel(&m.fresnel, w),
            }),
            Model::Phong(p) => Model::Phong(Phong {
                ambient: self.reflectance(p.ambient, w),
                diffuse: self.reflectance(p.diffuse, w),
                specular: self.reflectance(p.specular, w),
                ..p.clone()
            }),
            Model::CookTorrance(c) => Model::CookTorrance(CookTorrance {
                diffuse: self.reflectance(c.diffuse, w),
                fresnel: self.fresnel(&c.fresnel, w),
                ..c.clone()
            }),
        }
    }
}

/// Materials and lights specialized to one camera sample's wavelengths,
/// kept between samples so that nothing is allocated per sample.
#[derive(Default)]
pub struct SpectralScene {
    specializer: Specializer,
    materials: Vec<Material>,
    lights: Vec<Source>,
    ambient: AmbientLight,
}

impl SpectralScene {
    /// Re-specializes the scene's materials and lights to `w`.
    pub fn update(&mut self, scene: &Scene, w: &SampledWavelengths) {
        let sp = &mut self.specializer;
        self.materials.clear();
        self.materials
            .extend(scene.materials.iter().map(|m| Material {
                name: String::new(),
                model: sp.model(&m.model, w),
                emission: sp.illuminant(m.emission, w),
                two_sided: m.two_sided,
            }));
        self.lights.clear();
        self.lights.extend(scene.lights.iter().map(|l| match l {
            Source::Point(p) => Source::Point(PointLight {
                intensity: sp.illuminant(p.intensity, w),
                ..p.clone()
            }),
            Source::Directional(d) => Source::Directional(DirectionalLight {
                irradiance: sp.illuminant(d.irradiance, w),
                ..d.clone()
            }),
            Source::Spot(s) => Source::Spot(SpotLight {
                intensity: sp.illuminant(s.intensity, w),
                ..s.clone()
            }),
            Source::Area(a) => Source::Area(AreaLight {
                radiance: sp.illuminant(a.radiance, w),
                shape: a.shape.clone(),
            }),
            Source::Environment(e) => Source::Environment(EnvironmentLight {
                wavelengths: Some(*w),
                ..e.clone()
            }),
        }));
        self.ambient = AmbientLight {
            intensity: sp.illuminant(scene.ambient.intensity, w),
        };
    }

    pub fn shading(&self) -> Shading<'_> {
        Shading {
            materials: &self.materials,
            lights: &self.lights,
            ambient: &self.ambient,
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::geometry::Ray;
    use crate::sampling::PixelSampler;
    use crate::shade::RayCount;
    use crate::spectrum::estimate;
    use crate::test_support::scene;
    use crate::trace::direct;

    /// A wall lit by a point light and an ambient term, seen along −x.
    fn wall(reflectance: &str, intensity: &str) -> Scene {
        scene(&format!(
            "[camera]\neye = [5, 0, 0]\nlook_at = [0, 0, 0]\n[[material]]\nname = \"w\"\nmodel = \"lambert\"\n\
             reflectance = {reflectance}\n[[light]]\ntype = \"point\"\nposition = [2, 1, 0.5]\nintensity = {intensity}\n\
             [[light]]\ntype = \"ambient\"\nintensity = 0.05\n[[shape]]\ntype = \"quad\"\ncorner = [0, -5, 5]\n\
             u = [0, 10, 0]\nv = [0, 0, -10]\nmaterial = \"w\"\n"
        ))
    }

    /// The mean spectral estimate (linear sRGB) along a ray, over `n`
    /// wavelength samples, and the RGB-mode radiance along it.
    fn spectral_and_rgb(s: &Scene, n: u64) -> (Rgb, Rgb) {
        let ray = Ray::new(Vec3::new(5.0, 0.3, -0.2), -Vec3::X);
        let mut view = SpectralScene::default();
        let mut sum = [0.0f64; 3];
        for i in 0..n {
            let w = SampledWavelengths::visible(crate::sampling::hash_to_unit(i, 0, 0, 3) as f64);
            view.update(s, &w);
            let v = direct::radiance(
                s,
                &view.shading(),
                &ray,
                &mut PixelSampler::new(0, i, 0, 1),
                &mut RayCount::default(),
            );
            let rgb = estimate::to_rgb([v.r as f64, v.g as f64, v.b as f64], &w);
            for (acc, c) in sum.iter_mut().zip(rgb.to_array()) {
                *acc += c as f64;
            }
        }
        let mean = sum.map(|v| (v / n as f64) as f32);
        let rgb = direct::radiance(
            s,
            &Shading::of(s),
            &ray,
            &mut PixelSampler::new(0, 0, 0, 1),
            &mut RayCount::default(),
        );
        (Rgb::from(mean), rgb)
    }

    #[test]
    fn grey_surfaces_under_white_light_match_the_rgb_render() {
        // Grey reflectance uplifts to a flat spectrum and white light to D65,
        // whose sRGB is (1, 1, 1): the spectral estimate converges to the RGB
        // value (the closed form of the direct renderer's tests).
        let (spectral, rgb) = spectral_and_rgb(&wall("0.6", "30"), 20_000);
        for (a, b) in spectral.to_array().iter().zip(rgb.to_array()) {
            assert!((a - b).abs() < 0.01 * b, "{spectral:?} vs {rgb:?}");
        }
    }

    #[test]
    fn coloured_surfaces_and_lights_stay_close_to_the_rgb_render() {
        // The Cornell box's red wall under its light colour: the spectral
        // product of two uplifted spectra is not the product of their RGB
        // values, but stays within a few percent of the largest channel.
        let (spectral, rgb) = spectral_and_rgb(&wall("[0.63, 0.065, 0.05]", "[17, 12, 4]"), 20_000);
        let scale = rgb.max_component();
        for (a, b) in spectral.to_array().iter().zip(rgb.to_array()) {
            assert!((a - b).abs() < 0.06 * scale, "{spectral:?} vs {rgb:?}");
        }
        assert!(spectral.r > 5.0 * spectral.g && spectral.r > 5.0 * spectral.b);
    }

    #[test]
    fn measured_copper_is_evaluated_per_wavelength() {
        let cu = crate::spectrum::ior::conductor("Cu").unwrap();
        let f = Fresnel::Measured(cu);
        // At 700 nm copper reflects far more than at 450 nm (Palik's n, κ).
        let w = SampledWavelengths::uniform((450.0 - 360.0) / 470.0);
        assert!((w.lambda()[0] - 450.0).abs() < 1e-9);
        let Fresnel::Conductor { eta, k } = Specializer::default().fresnel(&f, &w) else {
            panic!()
        };
        let f450 = crate::brdf::fresnel::conductor(1.0, eta.r, k.r);
        let (n, kk) = (
            cu.eta_spectrum.eval(450.0).unwrap() as f32,
            cu.k_spectrum.eval(450.0).unwrap() as f32,
        );
        assert!(
            (f450 - ((n - 1.0).powi(2) + kk * kk) / ((n + 1.0).powi(2) + kk * kk)).abs() < 1e-6
        );
        let red = SampledWavelengths::uniform((700.0 - 360.0) / 470.0);
        let Fresnel::Conductor { eta, k } = Specializer::default().fresnel(&f, &red) else {
            panic!()
        };
        assert!(
            crate::brdf::fresnel::conductor(1.0, eta.r, k.r) > 0.9 && f450 < 0.65,
            "{f450}"
        );
    }
}
