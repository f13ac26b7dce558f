//! Light sources, one file per kind.
//!
//! A delta light (point, directional, spot) hands the local model the
//! irradiance E it delivers at normal incidence from direction `wi` (point
//! light: E = I / d²); a light with extent (area, environment) the radiance L
//! along a sampled `wi` with that direction's density per unit solid angle.
//! The shading code applies the cosine factor and the visibility V. The ambient term is not a
//! light that can be sampled or shadowed: it enters the local model as
//! r_a · I_a ([`AmbientLight`]).

mod ambient;
mod area;
mod directional;
mod environment;
mod point;
mod spot;

pub use ambient::AmbientLight;
pub use area::{AreaLight, Emitter, Seen, towards_point, triangle_point};
pub use directional::DirectionalLight;
pub use environment::{EnvironmentLight, EnvironmentMap, direction_to_uv, uv_to_direction};
pub use point::PointLight;
pub use spot::SpotLight;

use glam::{Vec2, Vec3};

use crate::film::Image;
use crate::lanes::{Lane, V3};
use crate::params::{Default, Kind, Param, ParamError, Spec, Values};
use crate::spectrum::Spectrum;

/// Reads the image file a light names (relative to the scene file).
pub type LoadImage<'a> = dyn Fn(&str) -> Result<Image, String> + 'a;

/// A light as a scene declares it: a source, or the ambient term.
#[derive(Clone, Debug, PartialEq)]
pub enum Declared {
    Source(Source),
    Ambient(AmbientLight),
}

/// A light type's parameters and how the light is made of their values.
pub struct LightSpec {
    pub spec: &'static Spec,
    pub build: fn(&Values, &LoadImage<'_>) -> Result<Declared, ParamError>,
}

/// Every light a `[[light]]` table declares, by its `type`. (Area lights
/// are shapes with an emitting material.)
pub const LIGHTS: &[LightSpec] = &[
    LightSpec {
        spec: &point::SPEC,
        build: |v, _| Ok(Declared::Source(Source::Point(PointLight::from_params(v)?))),
    },
    LightSpec {
        spec: &directional::SPEC,
        build: |v, _| {
            let light = DirectionalLight::from_params(v)?;
            Ok(Declared::Source(Source::Directional(light)))
        },
    },
    LightSpec {
        spec: &spot::SPEC,
        build: |v, _| Ok(Declared::Source(Source::Spot(SpotLight::from_params(v)?))),
    },
    LightSpec {
        spec: &environment::SPEC,
        build: |v, load| {
            let light = EnvironmentLight::from_params(v, load)?;
            Ok(Declared::Source(Source::Environment(light)))
        },
    },
    LightSpec {
        spec: &ambient::SPEC,
        build: |v, _| Ok(Declared::Ambient(AmbientLight::from_params(v)?)),
    },
];

/// The light type called `name`.
pub fn light_spec(name: &str) -> Option<&'static LightSpec> {
    LIGHTS.iter().find(|l| l.spec.name == name)
}

/// A light's `position`.
const POSITION: Param = Param {
    name: "position",
    kind: Kind::Vector,
    default: Default::Required,
    unit: "m",
    meaning: "where the light is",
};

/// The vector parameter `name`.
fn vector(v: &Values, name: &'static str) -> Result<Vec3, ParamError> {
    let missing = || ParamError::new(&[], format!("{name}: no value"));
    let v = v.vector(name).ok_or_else(missing)?;
    Ok(Vec3::from(v.map(|x| x as f32)))
}

/// The vector parameter `name`, normalized; it must not be zero.
fn unit(v: &Values, name: &'static str) -> Result<Vec3, ParamError> {
    vector(v, name)?
        .try_normalize()
        .ok_or_else(|| ParamError::new(&[name], "must not be the zero vector"))
}

/// What a light delivers to a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSample {
    /// Unit direction from the shaded point towards the light (the lecture's L).
    pub wi: Vec3,
    /// Distance to the light along `wi` (∞ for a light at infinity): the
    /// shadow ray's length.
    pub distance: f32,
    /// Irradiance at normal incidence [W/m²] for delta lights; radiance
    /// [W/(m² sr)] for lights with area and the environment.
    pub value: Spectrum,
    /// Density of the sample per unit solid angle; 1 for delta lights.
    pub pdf: f32,
}

impl LightSample {
    /// The sample of a light at a point: towards `wi`, `distance` away,
    /// delivering the irradiance I · k from a source of intensity I with
    /// the falloff k (1/d² and the spot profile), if k > 0 (lit).
    pub(crate) fn delta(wi: V3<f32>, distance: f32, intensity: Spectrum, k: f32) -> Option<Self> {
        (k > 0.0).then(|| Self {
            wi: wi.into(),
            distance,
            value: intensity * k,
            pdf: 1.0,
        })
    }
}

/// Where a ray from a shaded point in direction wi ended on a light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reached {
    /// At a point of an emitting surface, with the surface's unit normal.
    Surface { point: Vec3, normal: Vec3 },
    /// Nowhere: it left the scene (the environment's radiance arrives).
    Infinity,
}

/// The unit direction from the points `p` towards `position`, the distance
/// and its square, for any lanes; the mask says where they are defined (the
/// points do not coincide with `position` and are finite).
#[inline(always)]
pub(crate) fn towards<L: Lane>(position: Vec3, p: V3<L>) -> (V3<L>, L, L, L::Mask) {
    let to = V3::splat(position) - p;
    let d2 = to.dot(to);
    let defined = L::and(d2.gt(L::splat(0.0)), L::splat(f32::INFINITY).gt(d2));
    let d = d2.sqrt();
    (to.scale(L::splat(1.0) / d), d, d2, defined)
}

/// A light source that can be sampled from a point.
pub trait Light {
    /// A sample of the light as seen from `p`, from uniform numbers `u`.
    fn sample_li(&self, p: Vec3, u: Vec2) -> Option<LightSample>;

    /// The density per unit solid angle with which [`Light::sample_li`] from
    /// `p` returns the direction `wi` that `reached` the light; 0 for delta
    /// lights (no other strategy can find them), which keep this default.
    fn pdf_li(&self, _p: Vec3, _wi: Vec3, _reached: Reached) -> f32 {
        0.0
    }

    /// Total emitted power Φ \[W\].
    fn power(&self) -> Spectrum;

    /// Whether the light is a Dirac delta in position or direction (point,
    /// directional, spot): it can be reached only by sampling it.
    fn is_delta(&self) -> bool;
}

/// Every samplable light source of the library.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    Point(PointLight),
    Directional(DirectionalLight),
    Spot(SpotLight),
    Area(AreaLight),
    Environment(EnvironmentLight),
}

/// Forwards a method call to the light inside.
macro_rules! each_light {
    ($self:ident, $l:ident => $call:expr) => {
        match $self {
            Source::Point($l) => $call,
            Source::Directional($l) => $call,
            Source::Spot($l) => $call,
            Source::Area($l) => $call,
            Source::Environment($l) => $call,
        }
    };
}

impl Light for Source {
    #[inline]
    fn sample_li(&self, p: Vec3, u: Vec2) -> Option<LightSample> {
        each_light!(self, l => l.sample_li(p, u))
    }

    #[inline]
    fn pdf_li(&self, p: Vec3, wi: Vec3, reached: Reached) -> f32 {
        each_light!(self, l => l.pdf_li(p, wi, reached))
    }

    fn power(&self) -> Spectrum {
        each_light!(self, l => l.power())
    }

    fn is_delta(&self) -> bool {
        each_light!(self, l => l.is_delta())
    }
}
