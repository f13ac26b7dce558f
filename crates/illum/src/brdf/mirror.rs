//! The perfect mirror: angle of incidence = angle of reflection, weighted by
//! a Fresnel term F (the course's "spiegelnde Reflexion").
//!
//! f_r(L, V) = F(cos θ) δ(L − R(V)) / cos θ, R(V) = (−V_x, −V_y, V_z):
//! a Dirac delta, so it can only be sampled, never evaluated for a given
//! pair of directions. A sample returns L = R(V) with pdf 1 and
//! f = F / cos θ, so that f cos θ / pdf = F.
//!
//! Parameters: [`SPEC`], the Fresnel keys (default `f0 = 1`: reflects
//! everything).

use glam::{Vec2, Vec3};

use super::lobe::reflect;
use super::{Brdf, BrdfSample, Fresnel};
use crate::params::{ParamError, Spec, Values};
use crate::spectrum::Spectrum;

/// `model = "mirror"`.
pub const SPEC: Spec = Spec {
    name: "mirror",
    meaning: "the perfect mirror weighted by a Fresnel term F, f = F δ(L − R(V)) / cos θ",
    params: &FRESNEL,
};

const FRESNEL: [crate::params::Param; 5] = super::fresnel::params("f0 = 1, reflects everything");

#[derive(Clone, Debug, PartialEq)]
pub struct Mirror {
    pub fresnel: Fresnel,
}

impl Mirror {
    /// The model of [`SPEC`]'s values.
    pub fn from_params(v: &Values) -> Result<Self, ParamError> {
        let white = Fresnel::Schlick {
            f0: Spectrum::WHITE,
        };
        Ok(Self {
            fresnel: Fresnel::from_params(v, white)?,
        })
    }
}

impl Brdf for Mirror {
    fn eval(&self, _wi: Vec3, _wo: Vec3) -> Spectrum {
        Spectrum::BLACK
    }

    fn sample(&self, wo: Vec3, _u: Vec2) -> Option<BrdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let wi = reflect(wo);
        Some(BrdfSample {
            wi,
            f: self.fresnel.eval(wo.z) / wi.z,
            pdf: 1.0,
        })
    }

    fn pdf(&self, _wo: Vec3, _wi: Vec3) -> f32 {
        0.0
    }

    fn is_delta(&self) -> bool {
        true
    }

    fn is_physical(&self) -> bool {
        true
    }

    fn ambient_reflectance(&self) -> Spectrum {
        Spectrum::BLACK
    }
}
