//! Ambient light: the course's stand-in for global illumination.
//!
//! L_a = r_a · I_a, added at every point, never shadowed (it is not a light
//! source physically). I_a is the radiance of a uniform surrounding that
//! nothing occludes, so with r_a = ρ a Lambertian surface reflects exactly
//! ρ · I_a, the physically correct value for that idealised surrounding.
//!
//! Parameters: [`SPEC`].

use crate::params::{Default, Interval, Kind, Param, ParamError, Spec, Values};
use crate::spectrum::Spectrum;

/// `type = "ambient"`.
pub const SPEC: Spec = Spec {
    name: "ambient",
    meaning: "the classic ambient term r_a · I_a, a stand-in for light bounced around the scene (not physical)",
    params: &[Param {
        name: "intensity",
        kind: Kind::Colour(Interval::at_least(0.0)),
        default: Default::Required,
        unit: "W/(m² sr)",
        meaning: "I_a, the ambient radiance per channel",
    }],
};

#[derive(Clone, Debug, Default, PartialEq)]
pub struct AmbientLight {
    /// I_a [W/(m² sr)].
    pub intensity: Spectrum,
}

impl AmbientLight {
    /// The light of [`SPEC`]'s values.
    pub fn from_params(v: &Values) -> Result<Self, ParamError> {
        Ok(Self {
            intensity: v.colour("intensity")?,
        })
    }

    /// The ambient radiance reflected by a surface of ambient reflectance r_a.
    pub fn reflected(&self, r_a: Spectrum) -> Spectrum {
        r_a * self.intensity
    }
}
