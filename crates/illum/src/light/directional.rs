//! Directional light: parallel light of irradiance E from one direction, a
//! point light at infinity (the sun, for a scene on Earth).
//!
//! E at normal incidence is the same everywhere; the shaded point receives
//! E cos θ_i. Its power through the scene is not finite in general
//! (`power` reports E, per unit area).
//!
//! Parameters: [`SPEC`].

use glam::{Vec2, Vec3};

use super::{Light, LightSample};
use crate::params::{Default, Interval, Kind, Param, ParamError, Spec, Values};
use crate::spectrum::Spectrum;

/// `type = "directional"`.
pub const SPEC: Spec = Spec {
    name: "directional",
    meaning: "parallel light from one direction, a point light at infinity (the sun)",
    params: &[
        Param {
            name: "direction",
            kind: Kind::Vector,
            default: Default::Required,
            unit: "",
            meaning: "the direction the light travels (towards the scene), any non-zero length",
        },
        Param {
            name: "irradiance",
            kind: Kind::Colour(Interval::at_least(0.0)),
            default: Default::Required,
            unit: "W/m²",
            meaning: "E at normal incidence per channel; a surface tilted by θ receives E cos θ",
        },
    ],
};

#[derive(Clone, Debug, PartialEq)]
pub struct DirectionalLight {
    /// Unit direction of travel; L = −direction.
    pub direction: Vec3,
    /// E [W/m²].
    pub irradiance: Spectrum,
}

impl DirectionalLight {
    /// The light of [`SPEC`]'s values.
    pub fn from_params(v: &Values) -> Result<Self, ParamError> {
        Ok(Self {
            direction: super::unit(v, "direction")?,
            irradiance: v.colour("irradiance")?,
        })
    }
}

impl Light for DirectionalLight {
    fn sample_li(&self, _p: Vec3, _u: Vec2) -> Option<LightSample> {
        Some(LightSample {
            wi: -self.direction,
            distance: f32::INFINITY,
            value: self.irradiance,
            pdf: 1.0,
        })
    }

    /// E [W/m²]: the power per unit area perpendicular to the light.
    fn power(&self) -> Spectrum {
        self.irradiance
    }

    fn is_delta(&self) -> bool {
        true
    }
}
