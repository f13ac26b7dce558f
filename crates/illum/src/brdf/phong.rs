//! The Phong family: a diffuse term plus a specular lobe raised to the power
//! m (the course's "Bündelungskoeffizient").
//!
//! Course form (Phong 1975, as on the slides):
//! I = r_a·I + r_d·I·⟨N·L⟩ + r_s·I·⟨R·V⟩^m, written as the BRDF
//! f = r_d + r_s ⟨R·V⟩^m / (N·L) so that the shared local shading
//! L_o = r_a I_a + f E cos θ_i reproduces the slide formula exactly (no
//! highlight where N·L ≤ 0). Neither reciprocal nor energy conserving.
//!
//! Normalized form (Lafortune and Willems 1994, "modified Phong"):
//! f = ρ_d/π + ρ_s (m+2)/(2π) ⟨R·V⟩^m, reciprocal, and energy conserving
//! for ρ_d + ρ_s ≤ 1.
//!
//! The Blinn–Phong lobe ⟨N·H⟩^m ([`super::blinn_phong`]) plugs into the same
//! model ([`Highlight::HalfVector`]).
//!
//! Parameters: [`PARAMS`] (`model = "phong"`: [`SPEC`]).
//!
//! Sampling: a mixture of the cosine hemisphere (diffuse) and the lobe
//! (about R for Phong, about N for the half vector of Blinn–Phong),
//! weighted by the luminance of r_d and r_s.

use std::f32::consts::{FRAC_1_PI, TAU};

use glam::{Vec2, Vec3};

use super::blinn_phong;
use super::lobe::{cosine_hemisphere_pdf, mixture, phong_lobe, phong_lobe_pdf, reflect};
use super::{Brdf, BrdfSample};
use crate::lanes::Lane;
use crate::params::{Default, Interval, Kind, Param, ParamError, Spec, Values};
use crate::spectrum::Spectrum;

/// `model = "phong"`.
pub const SPEC: Spec = Spec {
    name: "phong",
    meaning: "Phong: a diffuse term plus the lobe ⟨R·V⟩^m",
    params: PARAMS,
};

/// The parameters of the Phong family (Phong and Blinn–Phong).
pub const PARAMS: &[Param] = &[
    Param {
        name: "form",
        kind: Kind::Choice(<Form as strum::VariantNames>::VARIANTS),
        default: Default::Choice("course"),
        unit: "",
        meaning: "course: the slides' f = r_d + r_s⟨·⟩^m/(N·L), not physical; normalized: f = ρ_d/π + ρ_s (m+2)/(2π)⟨R·V⟩^m (Blinn–Phong: (m+8)/(8π)⟨N·H⟩^m)",
    },
    Param {
        name: "ambient",
        kind: Kind::Colour(Interval::closed(0.0, 1.0)),
        default: Default::SameAs("diffuse"),
        unit: "",
        meaning: "r_a, the ambient reflectance",
    },
    Param {
        name: "diffuse",
        kind: Kind::Colour(Interval::closed(0.0, 1.0)),
        default: Default::Grey(0.5),
        unit: "",
        meaning: "r_d (course) or ρ_d (normalized), the diffuse reflectance",
    },
    Param {
        name: "specular",
        kind: Kind::Colour(Interval::closed(0.0, 1.0)),
        default: Default::Grey(0.5),
        unit: "",
        meaning: "r_s or ρ_s, the specular reflectance; normalized: diffuse + specular ≤ 1 in every channel",
    },
    Param {
        name: "exponent",
        kind: Kind::Number(Interval::closed(0.0, 1e6)),
        default: Default::Number(32.0),
        unit: "",
        meaning: "m, the lobe exponent (\"Bündelungskoeffizient\")",
    },
];

/// Which formula of the course the model follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, strum::EnumString, strum::VariantNames)]
#[strum(serialize_all = "kebab-case")]
pub enum Form {
    /// The slides' empirical model, f = r_d + r_s ⟨·⟩^m / (N·L).
    Course,
    /// The energy-conserving normalized model.
    Normalized,
}

/// Which angle the highlight depends on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Highlight {
    /// ⟨R·V⟩^m (Phong).
    MirrorDirection,
    /// ⟨N·H⟩^m (Blinn–Phong).
    HalfVector,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Phong {
    pub ambient: Spectrum,
    pub diffuse: Spectrum,
    pub specular: Spectrum,
    pub exponent: f32,
    pub form: Form,
    pub highlight: Highlight,
}

impl Phong {
    /// The model of [`PARAMS`]' values with the highlight `highlight`.
    pub fn from_params(v: &Values, highlight: Highlight) -> Result<Self, ParamError> {
        let (diffuse, specular) = (v.colour("diffuse")?, v.colour("specular")?);
        let form = v.choice("form")?;
        if form == Form::Normalized && (diffuse + specular).max_component() > 1.0 {
            return Err(ParamError::new(
                &["specular", "diffuse"],
                "the normalized form conserves energy only with diffuse + specular ≤ 1 in every channel",
            ));
        }
        Ok(Self {
            ambient: v.colour("ambient")?,
            diffuse,
            specular,
            exponent: v.number("exponent")?,
            form,
            highlight,
        })
    }

    /// f_r per channel from the cosines N·L, N·V and L·V, for any lanes
    /// (0 where L or V is below the surface). R·V = 2 (N·L)(N·V) − L·V.
    #[inline(always)]
    pub fn eval_cosines<L: Lane>(&self, cos_i: L, cos_o: L, cos_io: L) -> [L; 3] {
        let m = self.exponent;
        let zero = L::splat(0.0);
        let (lobe, norm) = match self.highlight {
            Highlight::MirrorDirection => {
                let r_v = L::splat(2.0) * cos_i * cos_o - cos_io;
                (r_v.max(zero).pow(m), (m + 2.0) / TAU)
            }
            Highlight::HalfVector => (
                blinn_phong::lobe(cos_i, cos_o, cos_io, m),
                blinn_phong::normalization(m),
            ),
        };
        let up = L::and(cos_i.gt(zero), cos_o.gt(zero));
        // f = d + s·lobe per channel, with the form's d and s.
        let (d, s, lobe) = match self.form {
            Form::Course => (self.diffuse, self.specular, lobe / cos_i),
            Form::Normalized => (self.diffuse * FRAC_1_PI, self.specular * norm, lobe),
        };
        let f = |d: f32, s: f32| L::select(up, L::splat(d) + L::splat(s) * lobe, zero);
        [f(d.r, s.r), f(d.g, s.g), f(d.b, s.b)]
    }

    /// The probability of sampling the specular lobe.
    fn specular_weight(&self) -> f32 {
        let (d, s) = (self.diffuse.luminance(), self.specular.luminance());
        if d + s > 0.0 { s / (d + s) } else { 0.0 }
    }

    fn lobe_pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        match self.highlight {
            Highlight::MirrorDirection => phong_lobe_pdf(reflect(wo), self.exponent, wi),
            Highlight::HalfVector => blinn_phong::pdf(wo, wi, self.exponent),
        }
    }
}

impl Brdf for Phong {
    #[inline]
    fn eval(&self, wi: Vec3, wo: Vec3) -> Spectrum {
        let [r, g, b] = self.eval_cosines(wi.z, wo.z, wi.dot(wo));
        Spectrum::new(r, g, b)
    }

    fn sample(&self, wo: Vec3, u: Vec2) -> Option<BrdfSample> {
        if wo.z <= 0.0 || (self.diffuse.is_black() && self.specular.is_black()) {
            return None;
        }
        let wi = mixture(self.specular_weight(), u, |u| match self.highlight {
            Highlight::MirrorDirection => phong_lobe(reflect(wo), self.exponent, u),
            Highlight::HalfVector => blinn_phong::sample(wo, self.exponent, u),
        });
        BrdfSample::at(self, wo, wi)
    }

    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let p = self.specular_weight();
        (1.0 - p) * cosine_hemisphere_pdf(wi) + p * self.lobe_pdf(wo, wi)
    }

    fn is_delta(&self) -> bool {
        false
    }

    fn is_physical(&self) -> bool {
        // Blinn–Phong's (m+8)/(8π) is only approximately energy conserving.
        self.form == Form::Normalized && self.highlight == Highlight::MirrorDirection
    }

    fn ambient_reflectance(&self) -> Spectrum {
        self.ambient
    }
}
