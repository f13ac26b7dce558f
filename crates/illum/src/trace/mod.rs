//! Ray tracing: the bounding volume hierarchy and the ray-traced renderers.
//!
//! - [`bvh`]: binned-SAH BVH over all primitives, closest-hit and any-hit queries;
//! - [`direct`]: camera ray → closest hit → local illumination model with shadow rays;
//! - [`path`]: the rendering equation by path tracing with next-event estimation and MIS.

pub mod bvh;
pub mod direct;
pub mod path;
pub mod path_lanes;

#[cfg(test)]
mod area_light_tests;
#[cfg(test)]
mod environment_tests;
#[cfg(test)]
mod path_tests;
