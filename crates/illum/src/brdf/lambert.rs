//! Lambert's ideal diffuse reflector.
//!
//! f_r(wi, wo) = ρ / π
//!
//! Parameters: [`SPEC`].
//!
//! Under a light that delivers irradiance E at normal incidence the surface
//! reflects L_o = (ρ/π) E cos θ_i in every direction: the course's
//! I_d = r_d · I · (N·L) with r_d = ρ/π. The ambient term uses r_a = ρ,
//! the radiance it reflects under a uniform, unshadowed sky of radiance I_a.
//! Sampling is cosine-weighted (Malley's method), pdf = cos θ_i / π.
//! Reciprocal and energy conserving for ρ ≤ 1 (Lambert, Photometria, 1760).

use std::f32::consts::FRAC_1_PI;

use glam::{Vec2, Vec3};

use super::lobe::{cosine_hemisphere, cosine_pdf};
use super::{Brdf, BrdfSample};
use crate::lanes::Lane;
use crate::params::{Default, Interval, Kind, Param, ParamError, Spec, Values};
use crate::spectrum::Spectrum;

/// `model = "lambert"`.
pub const SPEC: Spec = Spec {
    name: "lambert",
    meaning: "Lambert's ideal diffuse reflector, f = ρ/π",
    params: &[Param {
        name: "reflectance",
        kind: Kind::Colour(Interval::closed(0.0, 1.0)),
        default: Default::Grey(0.8),
        unit: "",
        meaning: "ρ, the hemispherical reflectance (albedo) per channel",
    }],
};

#[derive(Clone, Debug, PartialEq)]
pub struct Lambert {
    /// ρ, the hemispherical reflectance per channel, in [0, 1].
    pub reflectance: Spectrum,
}

impl Lambert {
    /// The model of [`SPEC`]'s values.
    pub fn from_params(v: &Values) -> Result<Self, ParamError> {
        Ok(Self {
            reflectance: v.colour("reflectance")?,
        })
    }

    /// f_r = ρ/π per channel where N·L > 0 and N·V > 0, for any lanes.
    #[inline(always)]
    pub fn eval_cosines<L: Lane>(&self, cos_i: L, cos_o: L) -> [L; 3] {
        let rho = self.reflectance;
        Self::eval_lanes([rho.r, rho.g, rho.b].map(L::splat), cos_i, cos_o)
    }

    /// [`Lambert::eval_cosines`] with a reflectance ρ per lane (lanes of
    /// different Lambert surfaces).
    #[inline(always)]
    pub fn eval_lanes<L: Lane>(rho: [L; 3], cos_i: L, cos_o: L) -> [L; 3] {
        let zero = L::splat(0.0);
        let up = L::and(cos_i.gt(zero), cos_o.gt(zero));
        rho.map(|rho| L::select(up, rho * L::splat(FRAC_1_PI), zero))
    }

    /// The density of the cosine-weighted sampling, cos θ_i / π, where
    /// N·V > 0 (else 0), for any lanes.
    #[inline(always)]
    pub fn pdf_cosines<L: Lane>(cos_i: L, cos_o: L) -> L {
        let zero = L::splat(0.0);
        L::select(cos_o.le(zero), zero, cosine_pdf(cos_i))
    }
}

impl Brdf for Lambert {
    #[inline]
    fn eval(&self, wi: Vec3, wo: Vec3) -> Spectrum {
        let [r, g, b] = self.eval_cosines(wi.z, wo.z);
        Spectrum::new(r, g, b)
    }

    fn sample(&self, wo: Vec3, u: Vec2) -> Option<BrdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        BrdfSample::at(self, wo, cosine_hemisphere(u))
    }

    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        Self::pdf_cosines(wi.z, wo.z)
    }

    fn is_delta(&self) -> bool {
        false
    }

    fn is_physical(&self) -> bool {
        true
    }

    fn ambient_reflectance(&self) -> Spectrum {
        self.reflectance
    }
}

#[cfg(test)]
mod tests {
    use std::f32::consts::TAU;

    use super::*;
    use crate::sampling::hash_to_unit;

    #[test]
    fn albedo_is_rho_white_furnace() {
        // ∫ f_r cos θ dω over the hemisphere = ρ, estimated with directions
        // uniform over the hemisphere (pdf 1/2π, stratified in cos θ and φ),
        // independent of the model's own sampling.
        let m = Lambert {
            reflectance: Spectrum::new(0.2, 0.5, 0.9),
        };
        let wo = Vec3::new(0.3, -0.2, 0.93).normalize();
        let n = 64;
        let mut sum = Spectrum::BLACK;
        for i in 0..n {
            for j in 0..n {
                let z = (i as f32 + hash_to_unit(i, j, 0, 1)) / n as f32;
                let phi = TAU * (j as f32 + hash_to_unit(i, j, 1, 1)) / n as f32;
                let r = (1.0 - z * z).max(0.0).sqrt();
                let wi = Vec3::new(r * phi.cos(), r * phi.sin(), z);
                sum += m.eval(wi, wo) * (z * TAU);
            }
        }
        let albedo = sum / (n * n) as f32;
        assert!(
            (albedo - m.reflectance).map(f32::abs).max_component() < 2e-3,
            "{albedo:?}"
        );
    }

    #[test]
    fn samples_are_on_the_hemisphere_with_the_stated_density() {
        let m = Lambert {
            reflectance: Spectrum::gray(0.5),
        };
        let wo = Vec3::new(0.3, -0.2, 0.93).normalize();
        for i in 0..1000 {
            let u = Vec2::new(hash_to_unit(i, 0, 0, 2), hash_to_unit(i, 0, 1, 2));
            let s = m.sample(wo, u).unwrap();
            assert!((s.wi.length() - 1.0).abs() < 1e-5 && s.wi.z > 0.0);
            assert!((s.pdf - s.wi.z / std::f32::consts::PI).abs() < 1e-6);
            assert_eq!(s.pdf, m.pdf(wo, s.wi));
            assert_eq!(s.f, m.eval(s.wi, wo));
        }
        assert!(m.sample(-wo, Vec2::splat(0.5)).is_none());
    }

    #[test]
    fn pdf_integrates_to_one_and_value_is_rho_over_pi() {
        let m = Lambert {
            reflectance: Spectrum::gray(0.5),
        };
        let wo = Vec3::Z;
        // Midpoint quadrature over θ, φ with dω = sin θ dθ dφ.
        let (nt, np) = (512, 64);
        let mut total = 0.0f64;
        for i in 0..nt {
            let th = (i as f64 + 0.5) / nt as f64 * std::f64::consts::FRAC_PI_2;
            for j in 0..np {
                let ph = (j as f64 + 0.5) / np as f64 * std::f64::consts::TAU;
                let wi = Vec3::new(
                    (th.sin() * ph.cos()) as f32,
                    (th.sin() * ph.sin()) as f32,
                    th.cos() as f32,
                );
                let dw = th.sin()
                    * (std::f64::consts::FRAC_PI_2 / nt as f64)
                    * (std::f64::consts::TAU / np as f64);
                total += m.pdf(wo, wi) as f64 * dw;
            }
        }
        assert!((total - 1.0).abs() < 1e-4, "{total}");
        let f = m.eval(Vec3::new(0.0, 0.6, 0.8), wo);
        assert!((f.r - 0.5 / std::f32::consts::PI).abs() < 1e-7);
        assert_eq!(m.eval(Vec3::new(0.0, 0.6, -0.8), wo), Spectrum::BLACK);
    }
}
