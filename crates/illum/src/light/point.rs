//! Point light: an isotropic source of radiant intensity I at a position.
//!
//! E = I / d² at normal incidence (inverse-square law); the shaded point
//! receives E cos θ_i. Power Φ = 4π I.
//!
//! For the empirical models the OpenGL-style attenuation
//! E = I / (k_c + k_l d + k_q d²) can replace the inverse-square law (off by
//! default; k = (0, 0, 1) is the physical law).
//!
//! Parameters: [`SPEC`].

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

use super::{Light, LightSample, towards};
use crate::lanes::{Lane, V3};
use crate::params::{Default, Interval, Kind, Param, ParamError, Spec, Values};
use crate::spectrum::Spectrum;

/// `type = "point"`.
pub const SPEC: Spec = Spec {
    name: "point",
    meaning: "an isotropic point source, E = I/d² (hard shadows)",
    params: &[
        super::POSITION,
        Param {
            name: "intensity",
            kind: Kind::Colour(Interval::at_least(0.0)),
            default: Default::Required,
            unit: "W/sr",
            meaning: "I, the radiant intensity per channel",
        },
        Param {
            name: "attenuation",
            kind: Kind::Triple(Interval::at_least(0.0)),
            default: Default::Otherwise("E = I/d²"),
            unit: "1, 1/m, 1/m²",
            meaning: "[k_c, k_l, k_q]: the empirical falloff E = I/(k_c + k_l d + k_q d²), not all 0",
        },
    ],
};

#[derive(Clone, Debug, PartialEq)]
pub struct PointLight {
    pub position: Vec3,
    /// I [W/sr].
    pub intensity: Spectrum,
    /// (k_c, k_l, k_q) of the empirical falloff, if used.
    pub attenuation: Option<[f32; 3]>,
}

impl PointLight {
    /// The light of [`SPEC`]'s values.
    pub fn from_params(v: &Values) -> Result<Self, ParamError> {
        let attenuation = v.vector("attenuation").map(|k| k.map(|c| c as f32));
        if attenuation.is_some_and(|k| k.iter().all(|&c| c == 0.0)) {
            return Err(ParamError::new(
                &["attenuation"],
                "[k_c, k_l, k_q] must be at least 0 and not all 0",
            ));
        }
        Ok(Self {
            position: super::vector(v, "position")?,
            intensity: v.colour("intensity")?,
            attenuation,
        })
    }

    /// For lanes of points p: wi towards the light, the distance d and
    /// E/I = 1/d² (or 1/(k_c + k_l d + k_q d²)); E/I = 0 where p is at the
    /// light or the falloff is not positive.
    #[inline(always)]
    pub fn incident<L: Lane>(&self, p: V3<L>) -> (V3<L>, L, L) {
        let (wi, d, d2, defined) = towards(self.position, p);
        let falloff = match self.attenuation {
            Some([kc, kl, kq]) => L::splat(kc) + L::splat(kl) * d + L::splat(kq) * d2,
            None => d2,
        };
        let zero = L::splat(0.0);
        let lit = L::and(defined, falloff.gt(zero));
        (wi, d, L::select(lit, L::splat(1.0) / falloff, zero))
    }
}

impl Light for PointLight {
    fn sample_li(&self, p: Vec3, _u: Vec2) -> Option<LightSample> {
        let (wi, d, k) = self.incident(V3::from(p));
        LightSample::delta(wi, d, self.intensity, k)
    }

    fn power(&self) -> Spectrum {
        4.0 * PI * self.intensity
    }

    fn is_delta(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_square_law() {
        let l = PointLight {
            position: Vec3::new(0.0, 2.0, 0.0),
            intensity: Spectrum::gray(8.0),
            attenuation: None,
        };
        let s = l.sample_li(Vec3::ZERO, Vec2::ZERO).unwrap();
        assert_eq!(s.wi, Vec3::Y);
        assert_eq!(s.value, Spectrum::gray(2.0)); // 8 W/sr / (2 m)²
        let s = l.sample_li(Vec3::new(0.0, -2.0, 0.0), Vec2::ZERO).unwrap();
        assert_eq!(s.value, Spectrum::gray(0.5)); // 8 / 4²
        assert!((l.power().r - 32.0 * PI).abs() < 1e-4);
        assert_eq!(s.distance, 4.0);
    }

    #[test]
    fn empirical_attenuation_replaces_the_inverse_square_law() {
        // 1 / (k_c + k_l d + k_q d²) at d = 2: 1 / (1 + 0.5·2 + 0.25·4) = 1/3.
        let l = PointLight {
            position: Vec3::new(0.0, 2.0, 0.0),
            intensity: Spectrum::gray(6.0),
            attenuation: Some([1.0, 0.5, 0.25]),
        };
        assert_eq!(
            l.sample_li(Vec3::ZERO, Vec2::ZERO).unwrap().value,
            Spectrum::gray(2.0)
        );
        // k = (0, 0, 1) is the physical law.
        let l = PointLight {
            attenuation: Some([0.0, 0.0, 1.0]),
            ..l
        };
        assert_eq!(
            l.sample_li(Vec3::ZERO, Vec2::ZERO).unwrap().value,
            Spectrum::gray(1.5)
        );
    }
}
