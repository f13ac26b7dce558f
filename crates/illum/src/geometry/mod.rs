//! Geometry: rays, orthonormal frames, bounding boxes, transforms and the
//! ray–primitive intersection routines (sphere, disk and watertight triangle).

mod bounds;
mod disk;
mod f4;
mod frame;
mod mesh;
mod offset;
mod ray;
mod sphere;
mod transform;
mod triangle;
mod warp;

pub use bounds::Bounds3;
pub use disk::Disk;
pub use frame::Frame;
pub use mesh::Mesh;
pub use offset::{barycentric_point, gamma, offset_ray_origin};
pub use ray::{Ray, TriangleRef};
pub use sphere::Sphere;
pub use transform::{DET_MIN, Transform};
pub use triangle::{
    RayPrecomp, Triangle, TriangleHit, intersect_triangle, intersect_triangle_pair,
};
pub use warp::{uniform_sphere, unit_circle};

pub use glam::{Mat3, Mat4, Vec2, Vec3};
