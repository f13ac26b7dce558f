//! BRDFs: the local lighting models, one file per model.
//!
//! All directions are in the local shading frame (z = N) and point away from
//! the surface: `wi` is the lecture's L (towards the light), `wo` its V
//! (towards the viewer). [`Brdf::eval`] returns f_r(wi, wo) in 1/sr without
//! the cosine factor, so that the reflected radiance from a light delivering
//! irradiance E at normal incidence is L_o = f_r · E · cos θ_i.
//!
//! [`Model`] is the closed set of models as an enum, so that renderers
//! dispatch with a `match` on their hot paths; the trait is the contract
//! every model fulfils.

pub mod blinn_phong;
pub mod cook_torrance;
pub mod fresnel;
mod lambert;
pub mod lobe;
pub mod microfacet;
mod mirror;
pub mod phong;

pub use cook_torrance::CookTorrance;
pub use fresnel::Fresnel;
pub use lambert::Lambert;
pub use microfacet::{Microfacet, NormalDistribution};
pub use mirror::Mirror;
pub use phong::Phong;

#[cfg(test)]
mod tests;

use crate::params::{ParamError, Spec, Values};

/// A model's parameters and how the model is made of their values.
pub struct ModelSpec {
    pub spec: &'static Spec,
    pub build: fn(&Values) -> Result<Model, ParamError>,
}

/// Every model, by the name a scene gives (`model = "…"`).
pub const MODELS: &[ModelSpec] = &[
    ModelSpec {
        spec: &lambert::SPEC,
        build: |v| Ok(Model::Lambert(Lambert::from_params(v)?)),
    },
    ModelSpec {
        spec: &mirror::SPEC,
        build: |v| Ok(Model::Mirror(Mirror::from_params(v)?)),
    },
    ModelSpec {
        spec: &phong::SPEC,
        build: |v| {
            Ok(Model::Phong(Phong::from_params(
                v,
                phong::Highlight::MirrorDirection,
            )?))
        },
    },
    ModelSpec {
        spec: &blinn_phong::SPEC,
        build: |v| {
            Ok(Model::Phong(Phong::from_params(
                v,
                phong::Highlight::HalfVector,
            )?))
        },
    },
    ModelSpec {
        spec: &cook_torrance::SPEC,
        build: |v| Ok(Model::CookTorrance(CookTorrance::from_params(v)?)),
    },
];

/// The names of [`MODELS`].
pub const MODEL_NAMES: &[&str] = &{
    let mut names = [""; MODELS.len()];
    let mut i = 0;
    while i < MODELS.len() {
        names[i] = MODELS[i].spec.name;
        i += 1;
    }
    names
};

/// The model called `name`.
pub fn model_spec(name: &str) -> Option<&'static ModelSpec> {
    MODELS.iter().find(|m| m.spec.name == name)
}

use glam::{Vec2, Vec3};

use crate::lanes::Lane;
use crate::spectrum::Spectrum;

/// A direction sampled from a BRDF.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BrdfSample {
    /// The incident direction (local frame).
    pub wi: Vec3,
    /// f_r(wi, wo).
    pub f: Spectrum,
    /// The probability density of `wi` per unit solid angle.
    pub pdf: f32,
}

impl BrdfSample {
    /// The sample of `model` at the drawn direction `wi`, unless it lies
    /// below the surface or has no density.
    pub fn at(model: &impl Brdf, wo: Vec3, wi: Vec3) -> Option<Self> {
        let pdf = model.pdf(wo, wi);
        (wi.z > 0.0 && pdf > 0.0).then(|| Self {
            wi,
            f: model.eval(wi, wo),
            pdf,
        })
    }
}

/// A bidirectional reflectance distribution function f_r(wi, wo) [1/sr].
pub trait Brdf {
    /// f_r(wi, wo) [1/sr], without the cosine factor.
    fn eval(&self, wi: Vec3, wo: Vec3) -> Spectrum;

    /// Draws wi for a given wo from two uniform numbers `u` ∈ [0, 1)².
    fn sample(&self, wo: Vec3, u: Vec2) -> Option<BrdfSample>;

    /// The density [1/sr] with which [`Brdf::sample`] returns `wi`.
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32;

    /// Whether the model is a Dirac delta (a perfect mirror): it can only be
    /// sampled, never evaluated for a given pair of directions.
    fn is_delta(&self) -> bool;

    /// Whether the model is physically plausible: reciprocal,
    /// f(L, V) = f(V, L), and energy conserving, ∫ f cos θ_i dω_i ≤ 1
    /// (for parameters the scene reader accepts).
    fn is_physical(&self) -> bool;

    /// The reflectance ρ that the ambient term uses, r_a.
    fn ambient_reflectance(&self) -> Spectrum;
}

/// The directional albedo ρ(ω_o) = ∫ f_r(ω_i, ω_o) cos θ_i dω_i by the
/// model's own importance sampling (the white furnace): per-channel means of
/// f cos θ_i / pdf over `samples` draws, and the largest standard error.
/// `seed` picks the random numbers.
pub fn directional_albedo(model: &impl Brdf, wo: Vec3, samples: u64, seed: u64) -> ([f64; 3], f64) {
    let mut e = [crate::stats::Estimate::default(); 3];
    for i in 0..samples {
        let u = Vec2::new(
            crate::sampling::hash_to_unit(i, 0, 0, seed),
            crate::sampling::hash_to_unit(i, 0, 1, seed),
        );
        // A direction the model cannot sample contributes 0.
        let weight = model
            .sample(wo, u)
            .map_or(Spectrum::BLACK, |s| s.f * (s.wi.z / s.pdf));
        for (c, v) in weight.to_array().into_iter().enumerate() {
            e[c].add(v as f64);
        }
    }
    let mean = e.map(|c| c.mean());
    let err = e.iter().map(|c| c.standard_error()).fold(0.0, f64::max);
    (mean, err)
}

/// Every lighting model of the library.
#[derive(Clone, Debug, PartialEq)]
pub enum Model {
    Lambert(Lambert),
    Mirror(Mirror),
    /// Phong and Blinn–Phong, course and normalized forms.
    Phong(Phong),
    CookTorrance(CookTorrance),
}

impl Model {
    /// f_r per channel from the cosines N·L, N·V and L·V, for any lanes,
    /// if the model is written over lanes (Lambert and the Phong family;
    /// the others are evaluated one point at a time).
    #[inline(always)]
    pub fn eval_cosines<L: Lane>(&self, cos_i: L, cos_o: L, cos_io: L) -> Option<[L; 3]> {
        match self {
            Model::Lambert(m) => Some(m.eval_cosines(cos_i, cos_o)),
            Model::Phong(m) => Some(m.eval_cosines(cos_i, cos_o, cos_io)),
            Model::Mirror(_) | Model::CookTorrance(_) => None,
        }
    }
}

macro_rules! each_model {
    ($self:ident, $m:ident => $call:expr) => {
        match $self {
            Model::Lambert($m) => $call,
            Model::Mirror($m) => $call,
            Model::Phong($m) => $call,
            Model::CookTorrance($m) => $call,
        }
    };
}

impl Brdf for Model {
    #[inline]
    fn eval(&self, wi: Vec3, wo: Vec3) -> Spectrum {
        each_model!(self, m => m.eval(wi, wo))
    }

    fn sample(&self, wo: Vec3, u: Vec2) -> Option<BrdfSample> {
        each_model!(self, m => m.sample(wo, u))
    }

    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        each_model!(self, m => m.pdf(wo, wi))
    }

    fn is_delta(&self) -> bool {
        each_model!(self, m => m.is_delta())
    }

    fn is_physical(&self) -> bool {
        each_model!(self, m => m.is_physical())
    }

    fn ambient_reflectance(&self) -> Spectrum {
        each_model!(self, m => m.ambient_reflectance())
    }
}
