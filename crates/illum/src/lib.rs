//! # illum
//!
//! The illumination models of computer graphics and the physics beneath them,
//! as a library: radiometric quantities, BRDFs, light sources, a software
//! rasterizer and ray tracers that share one local illumination model.
//!
//! Data flows one way:
//! scene file → [`scene::load`] → [`scene::Scene`] → a renderer
//! ([`render::render`]) → [`film::Film`] (linear HDR) → [`film::write`].
//!
//! Conventions (see `docs/architecture.md`):
//! - world space is right-handed with y up; units are SI (or any consistent
//!   length unit: radiance does not depend on it);
//! - in the local shading frame z is the shading normal N; `wi` (the lecture's
//!   L, towards the light) and `wo` (the lecture's V, towards the viewer) both
//!   point away from the surface;
//! - a [`brdf::Brdf`] returns f_r in 1/sr, without the cosine factor;
//! - colours are linear Rec.709/sRGB primaries ([`spectrum::Rgb`]);
//! - randomness is a pure function of (pixel, sample, dimension, seed)
//!   ([`sampling`]), so images are bit-identical for any thread count.

pub mod accel;
pub mod brdf;
pub mod distribution;
pub mod error;
pub mod files;
pub mod film;
pub mod geometry;
pub mod hash;
pub mod lanes;
pub mod light;
pub mod params;
pub mod radiometry;
pub mod raster;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod shade;
pub mod spectral;
pub mod spectrum;
pub mod stats;
pub mod trace;

#[cfg(test)]
pub(crate) mod test_support;

pub use error::{Error, Result};
