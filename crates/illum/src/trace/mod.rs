//! Ray tracing: the bounding volume hierarchy and the ray-traced renderers.
//!
//! - [`bvh`]: binned-SAH BVH over all primitives, closest-hit and any-hit queries;
//! - [`direct`]: camera ray → closest hit → local illumination model with shadow rays.

pub mod bvh;
pub mod direct;

#[cfg(test)]
mod area_light_tests;
#[cfg(test)]
mod environment_tests;
