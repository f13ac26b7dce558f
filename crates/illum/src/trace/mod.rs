//! The ray-traced renderers (their rays traced through [`crate::accel`]).
//!
//! - [`direct`]: camera ray → closest hit → local illumination model with shadow rays;
//! - [`path`]: the rendering equation by path tracing with next-event estimation and MIS.

pub mod direct;
pub mod path;
pub mod path_lanes;

#[cfg(test)]
mod area_light_tests;
#[cfg(test)]
mod environment_tests;
#[cfg(test)]
mod path_tests;
