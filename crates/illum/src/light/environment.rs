//! Environment light: radiance L(ω) arriving from every direction, from
//! infinitely far away — a constant, or an equirectangular
//! (latitude–longitude) map times a scale:
//!
//! L(ω) = s · M(u, v),  u = atan2(x, −z) / 2π (mod 1),  v = arccos(y) / π
//!
//! with y up (Mitsuba's `envmap` convention): v = 0 is the top row of the
//! map, the left and right edges (u = 0) look along −z, u = 1/4 along +x. A point with the sky hemisphere above it and
//! nothing in the way receives E = ∫ L cos θ dω, π L for a constant sky.
//!
//! Sampling: a constant environment uniformly over the sphere, p_ω = 1/4π;
//! a map by texel, in proportion to luminance times the texel's solid angle
//! (a piecewise-constant 2D distribution), p_ω = p(u, v) / (2π² sin θ). Power through the scene's
//! bounding sphere of radius R: Φ = π R² ∫ L dω.

use std::f32::consts::{PI, TAU};
use std::sync::Arc;

use glam::{Vec2, Vec3};

use super::{Light, LightSample, Reached};
use crate::distribution::Distribution2D;
use crate::film::Image;
use crate::geometry::{uniform_sphere, unit_circle};
use crate::params::{Default, Interval, Kind, Param, ParamError, Spec, Values};
use crate::spectrum::{Illuminant, Rgb, SampledWavelengths, Spectrum};

/// `type = "environment"`.
pub const SPEC: Spec = Spec {
    name: "environment",
    meaning: "radiance from every direction at infinity: a uniform sky or an equirectangular map",
    params: &[
        Param {
            name: "radiance",
            kind: Kind::Colour(Interval::at_least(0.0)),
            default: Default::Grey(1.0),
            unit: "W/(m² sr)",
            meaning: "the constant radiance L, or the scale of the map",
        },
        Param {
            name: "map",
            kind: Kind::File,
            default: Default::Absent,
            unit: "",
            meaning: "linear radiance per texel, relative to the scene file; no negative or non-finite texel, not all black",
        },
    ],
};

/// An equirectangular radiance map with its sampling distribution.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentMap {
    width: usize,
    height: usize,
    texels: Vec<Rgb>,
    distribution: Distribution2D,
    /// ∫ M dω.
    integral: Rgb,
}

impl EnvironmentMap {
    /// The map of an image; an error when a texel is negative or not
    /// finite, or when the whole map is black.
    pub fn new(image: &Image) -> Result<Self, String> {
        let (width, height) = (image.width, image.height);
        let texels: Vec<Rgb> = image
            .pixels
            .iter()
            .map(|&[r, g, b]| Rgb::new(r, g, b))
            .collect();
        if let Some(i) = texels
            .iter()
            .position(|t| !(t.is_finite() && t.r >= 0.0 && t.g >= 0.0 && t.b >= 0.0))
        {
            return Err(format!(
                "texel ({}, {}) is negative or not finite",
                i % width,
                i / width
            ));
        }
        let mut weights = Vec::with_capacity(texels.len());
        let mut integral = Rgb::BLACK;
        for (i, t) in texels.iter().enumerate() {
            let omega = texel_solid_angle(i / width, width, height);
            weights.push(t.luminance().max(0.0) * omega);
            integral += *t * omega;
        }
        let distribution = Distribution2D::new(&weights, width, height)
            .ok_or("the map is black (no texel has a positive luminance)")?;
        Ok(Self {
            width,
            height,
            texels,
            distribution,
            integral,
        })
    }

    fn texel(&self, uv: Vec2) -> Rgb {
        let x = ((uv.x * self.width as f32) as usize).min(self.width - 1);
        let y = ((uv.y * self.height as f32) as usize).min(self.height - 1);
        self.texels[y * self.width + x]
    }
}

/// The solid angle of a texel in row `y`: Δφ (cos θ₀ − cos θ₁).
fn texel_solid_angle(y: usize, width: usize, height: usize) -> f32 {
    let theta = |y: usize| PI as f64 * y as f64 / height as f64;
    (std::f64::consts::TAU / width as f64 * (theta(y).cos() - theta(y + 1).cos())) as f32
}

/// The map coordinates of a unit direction.
pub fn direction_to_uv(w: Vec3) -> Vec2 {
    let u = (w.x.atan2(-w.z) / TAU).rem_euclid(1.0);
    let v = w.y.clamp(-1.0, 1.0).acos() / PI;
    Vec2::new(u.min(crate::sampling::ONE_MINUS_EPSILON), v)
}

/// The unit direction of map coordinates, and sin θ.
pub fn uv_to_direction(uv: Vec2) -> (Vec3, f32) {
    let (sin_t, cos_t) = (PI * uv.y).sin_cos();
    let (cos_p, sin_p) = unit_circle(uv.x);
    (Vec3::new(sin_t * sin_p, cos_t, -sin_t * cos_p), sin_t)
}

/// Radiance from all directions at infinity.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentLight {
    /// s, or the constant radiance without a map [W/(m² sr)].
    pub scale: Rgb,
    pub map: Option<Arc<EnvironmentMap>>,
    /// R, the radius of the scene's bounding sphere (for the power).
    pub scene_radius: f32,
    /// In spectral mode, the wavelengths the radiance is wanted at (each
    /// RGB value is then turned into D65 tinted by its uplift).
    pub wavelengths: Option<SampledWavelengths>,
}

impl EnvironmentLight {
    /// The light of [`SPEC`]'s values; `load` reads an image file.
    pub fn from_params(v: &Values, load: &super::LoadImage<'_>) -> Result<Self, ParamError> {
        let map = match v.file("map") {
            Some(path) => {
                let image = load(path).map_err(|e| ParamError::new(&["map"], e))?;
                let map = EnvironmentMap::new(&image)
                    .map_err(|e| ParamError::new(&["map"], format!("{path}: {e}")))?;
                Some(Arc::new(map))
            }
            None => None,
        };
        Ok(Self {
            scale: v.colour("radiance")?,
            map,
            scene_radius: 0.0,
            wavelengths: None,
        })
    }

    /// L arriving from direction `wi` (unit, pointing away from the scene).
    pub fn radiance(&self, wi: Vec3) -> Spectrum {
        let rgb = match &self.map {
            Some(m) => self.scale * m.texel(direction_to_uv(wi)),
            None => self.scale,
        };
        match &self.wavelengths {
            None => rgb,
            Some(w) => {
                let i = Illuminant::from_rgb(rgb);
                let l = w.lambda();
                Spectrum::new(
                    i.eval(l[0]) as f32,
                    i.eval(l[1]) as f32,
                    i.eval(l[2]) as f32,
                )
            }
        }
    }
}

impl Light for EnvironmentLight {
    fn sample_li(&self, _p: Vec3, u: Vec2) -> Option<LightSample> {
        let (wi, pdf) = match &self.map {
            None => (uniform_sphere(u), 1.0 / (4.0 * PI)),
            Some(m) => {
                let (uv, pdf_uv) = m.distribution.sample(u);
                let (wi, sin) = uv_to_direction(uv);
                if sin <= 0.0 || pdf_uv <= 0.0 {
                    return None;
                }
                (wi, pdf_uv / (2.0 * PI * PI * sin))
            }
        };
        Some(LightSample {
            wi,
            distance: f32::INFINITY,
            value: self.radiance(wi),
            pdf,
        })
    }

    fn pdf_li(&self, _p: Vec3, wi: Vec3, reached: Reached) -> f32 {
        if reached != Reached::Infinity {
            return 0.0;
        }
        match &self.map {
            None => 1.0 / (4.0 * PI),
            Some(m) => {
                // sin θ from the direction itself: exact near the poles,
                // where y rounds to ±1.
                let sin = (wi.x * wi.x + wi.z * wi.z).sqrt();
                let uv = direction_to_uv(wi);
                if sin <= 0.0 {
                    return 0.0;
                }
                m.distribution.pdf(uv) / (2.0 * PI * PI * sin)
            }
        }
    }

    fn power(&self) -> Spectrum {
        let integral = match &self.map {
            Some(m) => self.scale * m.integral,
            None => self.scale * (4.0 * PI),
        };
        PI * self.scene_radius * self.scene_radius * integral
    }

    fn is_delta(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::Rng;

    /// A 16 × 8 map: a bright warm patch, a dim blue sky, a dark ground.
    fn map() -> EnvironmentMap {
        let (w, h) = (16, 8);
        let pixels = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                if (x, y) == (5, 2) {
                    [40.0, 30.0, 10.0]
                } else if y < h / 2 {
                    [0.2, 0.3, 0.6]
                } else {
                    [0.05, 0.04, 0.03]
                }
            })
            .collect();
        EnvironmentMap::new(&Image {
            width: w,
            height: h,
            pixels,
            name: None,
        })
        .unwrap()
    }

    #[test]
    fn directions_and_map_coordinates_round_trip() {
        let mut rng = Rng::new(9);
        for _ in 0..1000 {
            let w = rng.unit_vector();
            let (back, sin) = uv_to_direction(direction_to_uv(w));
            assert!((back - w).length() < 1e-4, "{w} → {back}");
            assert!((sin - (1.0 - w.y * w.y).sqrt()).abs() < 1e-4);
        }
        // Straight up is the top row; −z the left edge, +x a quarter across.
        assert!(direction_to_uv(Vec3::Y).y < 1e-6);
        assert!(direction_to_uv(-Vec3::Z).x < 1e-6);
        assert!((direction_to_uv(Vec3::X).x - 0.25).abs() < 1e-6);
    }

    #[test]
    fn importance_sampling_estimates_the_maps_integral() {
        // E[L(ω)/p(ω)] = ∫ L dω, computed texel by texel in `new`; and the
        // density of every sample is what pdf_li reports.
        let light = EnvironmentLight {
            scale: Rgb::gray(2.0),
            map: Some(Arc::new(map())),
            scene_radius: 1.0,
            wavelengths: None,
        };
        let mut rng = Rng::new(1);
        let n = 100_000;
        let mut e = crate::stats::Estimate::default();
        for _ in 0..n {
            let s = light
                .sample_li(Vec3::ZERO, Vec2::new(rng.f32(), rng.f32()))
                .unwrap();
            let pdf = light.pdf_li(Vec3::ZERO, s.wi, Reached::Infinity);
            assert!((pdf - s.pdf).abs() <= 2e-3 * s.pdf, "{pdf} vs {}", s.pdf);
            e.add((s.value.r / s.pdf) as f64);
        }
        let (mean, err) = e.result();
        let want = (light.power().r / PI) as f64; // π R² ∫ L dω with R = 1
        assert!((mean - want).abs() < 4.0 * err, "{mean} ± {err} vs {want}");
        assert!(
            light.pdf_li(
                Vec3::ZERO,
                Vec3::Y,
                Reached::Surface {
                    point: Vec3::Y,
                    normal: -Vec3::Y
                }
            ) == 0.0
        );
    }

    #[test]
    fn a_map_is_checked() {
        let bad = Image {
            width: 2,
            height: 1,
            pixels: vec![[1.0, f32::NAN, 0.0], [0.0; 3]],
            name: None,
        };
        assert!(EnvironmentMap::new(&bad).unwrap_err().contains("(0, 0)"));
        let black = Image {
            width: 2,
            height: 1,
            pixels: vec![[0.0; 3]; 2],
            name: None,
        };
        assert!(EnvironmentMap::new(&black).unwrap_err().contains("black"));
    }
}
