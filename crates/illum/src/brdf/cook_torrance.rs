//! Cook–Torrance (Cook and Torrance 1981): a diffuse term plus light
//! reflected by perfectly mirroring microfacets.
//!
//! Physical form, in the course's symbols with its D:
//! f = r_d/π + F(V·H) · D_course · G / (π (N·L)(N·V)),
//! which is the same function as the modern
//! f = r_d/π + F(V·H) · D · G / (4 (N·L)(N·V)) with the normalized D,
//! because D_course = (π/4) D. Reciprocal; energy conserving apart from the
//! diffuse term's share (r_d + F ≤ 1 is not enforced by the model).
//!
//! Course form (`normalization = "course"`, the slides' "vereinfacht"):
//! the Phong model with r_s⟨R·V⟩^m replaced by r_s(λ, α)·D·G, i.e.
//! I = r_a I + I_L (r_d N·L + F D_course G), as the BRDF
//! f = r_d + F · D_course · G / (N·L). Not physical.
//!
//! Parameters: [`SPEC`], with the Fresnel keys (default `ior = 1.5`).
//!
//! Sampling: facet normals from D (visible normals for GGX) reflected about
//! V, mixed half and half with the cosine hemisphere when r_d > 0.

use std::f32::consts::{FRAC_1_PI, FRAC_PI_4};

use glam::{Vec2, Vec3};

use super::lobe::{cosine_hemisphere_pdf, mixture, reflect_about};
use super::microfacet::v_groove;
use super::{Brdf, BrdfSample, Fresnel, Microfacet};
use crate::params::{Default, Interval, Kind, Param, ParamError, Spec, Values};
use crate::spectrum::Spectrum;

/// `model = "cook-torrance"`.
pub const SPEC: Spec = Spec {
    name: "cook-torrance",
    meaning: "Cook–Torrance: a diffuse term plus mirroring microfacets, F·D·G",
    params: &PARAMS,
};

const PARAMS: [Param; 10] = {
    let own = [
        Param {
            name: "diffuse",
            kind: Kind::Colour(Interval::closed(0.0, 1.0)),
            default: Default::Grey(0.0),
            unit: "",
            meaning: "r_d, the diffuse reflectance",
        },
        Param {
            name: "distribution",
            kind: Kind::Choice(<super::NormalDistribution as strum::VariantNames>::VARIANTS),
            default: Default::Choice("beckmann"),
            unit: "",
            meaning: "D, the facet-normal distribution",
        },
        Param {
            name: "shadowing",
            kind: Kind::Choice(<Shadowing as strum::VariantNames>::VARIANTS),
            default: Default::Choice("v-groove"),
            unit: "",
            meaning: "G: Cook and Torrance's V-grooves or Smith's G₁(L) G₁(V)",
        },
        Param {
            name: "roughness",
            kind: Kind::Number(Interval::closed(1e-4, 10.0)),
            default: Default::Number(0.3),
            unit: "",
            meaning: "m, the RMS slope of the facets (Beckmann's α in pbrt and Mitsuba); from 1e-4, where the model is finite everywhere",
        },
        Param {
            name: "normalization",
            kind: Kind::Choice(<Normalization as strum::VariantNames>::VARIANTS),
            default: Default::Choice("physical"),
            unit: "",
            meaning: "physical: f = r_d/π + F·D·G/(4(N·L)(N·V)); course: the slides' f = r_d + F·D_course·G/(N·L)",
        },
    ];
    let fresnel = super::fresnel::params("ior = 1.5");
    let mut all = [own[0]; 10];
    let mut i = 0;
    while i < 10 {
        all[i] = if i < 5 { own[i] } else { fresnel[i - 5] };
        i += 1;
    }
    all
};

/// The masking–shadowing term G.
#[derive(Clone, Copy, Debug, PartialEq, Eq, strum::EnumString, strum::VariantNames)]
#[strum(serialize_all = "kebab-case")]
pub enum Shadowing {
    /// Cook and Torrance's V-grooves.
    VGroove,
    /// Smith's separable G₁(L) G₁(V) for the chosen D.
    Smith,
}

/// Which of the course's two formulas.
#[derive(Clone, Copy, Debug, PartialEq, Eq, strum::EnumString, strum::VariantNames)]
#[strum(serialize_all = "kebab-case")]
pub enum Normalization {
    Physical,
    Course,
}

#[derive(Clone, Debug, PartialEq)]
pub struct CookTorrance {
    pub diffuse: Spectrum,
    pub microfacet: Microfacet,
    pub shadowing: Shadowing,
    pub fresnel: Fresnel,
    pub normalization: Normalization,
}

impl CookTorrance {
    /// The model of [`SPEC`]'s values.
    pub fn from_params(v: &Values) -> Result<Self, ParamError> {
        Ok(Self {
            diffuse: v.colour("diffuse")?,
            microfacet: Microfacet {
                distribution: v.choice("distribution")?,
                roughness: v.number("roughness")?,
            },
            shadowing: v.choice("shadowing")?,
            fresnel: Fresnel::from_params(v, Fresnel::Dielectric { eta: 1.5 })?,
            normalization: v.choice("normalization")?,
        })
    }

    fn g(&self, wi: Vec3, wo: Vec3, h: Vec3) -> f32 {
        match self.shadowing {
            Shadowing::VGroove => v_groove(wi, wo, h),
            Shadowing::Smith => self.microfacet.smith_g(wi, wo, h),
        }
    }

    /// The probability of sampling the facets rather than the diffuse term.
    fn specular_weight(&self) -> f32 {
        if self.diffuse.is_black() { 1.0 } else { 0.5 }
    }

    /// The specular part of f [1/sr].
    pub fn specular(&self, wi: Vec3, wo: Vec3) -> Spectrum {
        let Some(h) = (wi + wo).try_normalize() else {
            return Spectrum::BLACK;
        };
        let f = self.fresnel.eval(wi.dot(h));
        let dg = self.microfacet.d(h) * self.g(wi, wo, h);
        match self.normalization {
            Normalization::Physical => f * (dg / (4.0 * wi.z * wo.z)),
            Normalization::Course => f * (FRAC_PI_4 * dg / wi.z),
        }
    }
}

impl Brdf for CookTorrance {
    fn eval(&self, wi: Vec3, wo: Vec3) -> Spectrum {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Spectrum::BLACK;
        }
        let diffuse = match self.normalization {
            Normalization::Physical => self.diffuse * FRAC_1_PI,
            Normalization::Course => self.diffuse,
        };
        diffuse + self.specular(wi, wo)
    }

    fn sample(&self, wo: Vec3, u: Vec2) -> Option<BrdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let wi = mixture(self.specular_weight(), u, |u| {
            reflect_about(wo, self.microfacet.sample_wm(wo, u))
        });
        BrdfSample::at(self, wo, wi)
    }

    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let p = self.specular_weight();
        let specular = match (wi + wo).try_normalize() {
            Some(h) if wo.dot(h) > 0.0 => self.microfacet.pdf_wm(wo, h) / (4.0 * wo.dot(h)),
            _ => 0.0,
        };
        p * specular + (1.0 - p) * cosine_hemisphere_pdf(wi)
    }

    fn is_delta(&self) -> bool {
        false
    }

    fn is_physical(&self) -> bool {
        self.normalization == Normalization::Physical
    }

    fn ambient_reflectance(&self) -> Spectrum {
        self.diffuse
    }
}
