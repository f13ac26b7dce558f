//! The scene as the rasterizer draws it: one list of triangles in world
//! space with vertex normals, and for each triangle its material and the
//! polygon it belongs to (flat shading lights a polygon once, at its
//! centroid, with its face normal).
//!
//! Spheres become UV spheres of `rings` × `segments` (the layout of the
//! llvmpipe peer's `uv_sphere()`: rings of latitude from the north pole,
//! the seam column repeated, the poles' degenerate triangles left out),
//! disks fans of `segments` triangles. A mesh without vertex normals gets
//! area-weighted averages of the face normals at each shared vertex.

use glam::Vec3;

use crate::geometry::{Disk, Mesh, Sphere};
use crate::scene::{Geometry, Scene};

/// A polygon's flat-shading point and normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polygon {
    pub centroid: Vec3,
    /// Unit face normal, on the side its vertex normals point to.
    pub normal: Vec3,
    pub material: u32,
}

/// Triangles ready to draw.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RasterMesh {
    pub positions: Vec<Vec3>,
    /// Unit vertex normals.
    pub normals: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    /// For each triangle, its polygon (an index into `polygons`).
    pub triangle_polygon: Vec<u32>,
    pub polygons: Vec<Polygon>,
}

impl RasterMesh {
    /// Every object of the scene; spheres with `rings` × `segments`
    /// vertices' worth of tessellation, disks with `segments` triangles.
    pub fn of_scene(scene: &Scene, rings: u32, segments: u32) -> Self {
        let mut out = Self::default();
        for obj in &scene.objects {
            let mesh = match &obj.geometry {
                Geometry::Mesh(m) => m.clone(),
                Geometry::Sphere(s) => sphere(s, rings, segments),
                Geometry::Disk(d) => disk(d, segments),
            };
            out.append(&mesh, obj.material);
        }
        out
    }

    /// Adds a mesh drawn with `material`.
    pub fn append(&mut self, mesh: &Mesh, material: u32) {
        let base = self.positions.len() as u32;
        let normals = match &mesh.normals {
            Some(n) => n.clone(),
            None => smooth_normals(mesh),
        };
        self.positions.extend(&mesh.positions);
        self.normals
            .extend(normals.iter().map(|n| n.normalize_or_zero()));
        let first_polygon = self.polygons.len() as u32;
        let ids = mesh.polygon_ids();
        let count = mesh.polygon_count();
        // Area-weighted centroid and normal of each polygon.
        let mut sums = vec![(Vec3::ZERO, 0.0f32, Vec3::ZERO, Vec3::ZERO); count];
        for (i, t) in mesh.indices.iter().enumerate() {
            let [p0, p1, p2] = mesh.triangle(i);
            let cross = (p1 - p0).cross(p2 - p0);
            let area = 0.5 * cross.length();
            let s = &mut sums[ids[i] as usize];
            s.0 += area * (p0 + p1 + p2) / 3.0;
            s.1 += area;
            s.2 += cross;
            s.3 += t.iter().map(|&v| normals[v as usize]).sum::<Vec3>();
        }
        self.polygons
            .extend(sums.into_iter().map(|(c, area, cross, vn)| {
                let normal = cross.normalize_or_zero();
                Polygon {
                    centroid: if area > 0.0 { c / area } else { c },
                    normal: if normal.dot(vn) < 0.0 {
                        -normal
                    } else {
                        normal
                    },
                    material,
                }
            }));
        self.triangles
            .extend(mesh.indices.iter().map(|t| t.map(|v| v + base)));
        self.triangle_polygon
            .extend(ids.iter().map(|&p| p + first_polygon));
    }
}

/// Area-weighted vertex normals: Σ (p1 − p0) × (p2 − p0) over the faces
/// that share the vertex, normalized.
fn smooth_normals(mesh: &Mesh) -> Vec<Vec3> {
    let mut n = vec![Vec3::ZERO; mesh.positions.len()];
    for (i, t) in mesh.indices.iter().enumerate() {
        let [p0, p1, p2] = mesh.triangle(i);
        let cross = (p1 - p0).cross(p2 - p0);
        for &v in t {
            n[v as usize] += cross;
        }
    }
    n.iter().map(|v| v.normalize_or_zero()).collect()
}

/// The unit UV sphere of the llvmpipe peer: vertex (i, j) at polar angle
/// θ = π i / R from +y and azimuth φ = 2π (j mod S) / S, position
/// (sin θ cos φ, cos θ, sin θ sin φ) = its normal; triangles (a, c, b) and
/// (a, d, c) per cell, counter-clockwise seen from outside, 2 S (R − 1) in all.
pub fn uv_sphere(rings: u32, segments: u32) -> Mesh {
    let (r, s) = (rings.max(2), segments.max(3));
    let mut positions = Vec::with_capacity(((r + 1) * (s + 1)) as usize);
    for i in 0..=r {
        for j in 0..=s {
            let p = if i == 0 {
                Vec3::Y
            } else if i == r {
                -Vec3::Y
            } else {
                let theta = std::f64::consts::PI * i as f64 / r as f64;
                let phi = std::f64::consts::TAU * (j % s) as f64 / s as f64;
                Vec3::new(
                    (theta.sin() * phi.cos()) as f32,
                    theta.cos() as f32,
                    (theta.sin() * phi.sin()) as f32,
                )
            };
            positions.push(p);
        }
    }
    let v = |i: u32, j: u32| i * (s + 1) + j;
    let mut indices = Vec::with_capacity((2 * s * (r - 1)) as usize);
    for i in 0..r {
        for j in 0..s {
            let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
            if i != r - 1 {
                indices.push([a, c, b]);
            }
            if i != 0 {
                indices.push([a, d, c]);
            }
        }
    }
    Mesh {
        normals: Some(positions.clone()),
        positions,
        indices,
        polygons: None,
    }
}

fn sphere(sp: &Sphere, rings: u32, segments: u32) -> Mesh {
    let mut m = uv_sphere(rings, segments);
    for p in &mut m.positions {
        *p = sp.center + sp.radius * *p;
    }
    m
}

/// A fan of `segments` triangles around the centre, one polygon.
fn disk(d: &Disk, segments: u32) -> Mesh {
    let s = segments.max(3);
    let mut positions = vec![d.center];
    positions
        .extend((0..s).map(|k| d.point(d.radius, std::f32::consts::TAU * k as f32 / s as f32)));
    let mut indices: Vec<[u32; 3]> = (0..s).map(|k| [0, 1 + k, 1 + (k + 1) % s]).collect();
    // Wind the fan so that its face normal is the disk's.
    let [p0, p1, p2] = [positions[0], positions[1], positions[2]];
    if (p1 - p0).cross(p2 - p0).dot(d.normal) < 0.0 {
        for t in &mut indices {
            t.swap(1, 2);
        }
    }
    Mesh {
        normals: Some(vec![d.normal; positions.len()]),
        positions,
        polygons: Some(vec![0; indices.len()]),
        indices,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_uv_sphere_has_the_peers_counts_and_outward_winding() {
        for (r, s) in [(36, 72), (4, 6)] {
            let m = uv_sphere(r, s);
            assert_eq!(m.triangle_count(), (2 * s * (r - 1)) as usize);
            assert_eq!(m.positions.len(), ((r + 1) * (s + 1)) as usize);
            for i in 0..m.triangle_count() {
                let [p0, p1, p2] = m.triangle(i);
                let c = (p0 + p1 + p2) / 3.0;
                assert!(m.face_normal(i).dot(c) > 0.0, "triangle {i} faces inwards");
            }
        }
    }

    #[test]
    fn a_quad_is_one_polygon_at_its_centre() {
        let mut rm = RasterMesh::default();
        rm.append(&Mesh::quad(Vec3::ZERO, 2.0 * Vec3::X, Vec3::Z), 3);
        assert_eq!(rm.polygons.len(), 1);
        assert_eq!(rm.triangle_polygon, vec![0, 0]);
        let p = rm.polygons[0];
        assert!((p.centroid - Vec3::new(1.0, 0.0, 0.5)).length() < 1e-6);
        assert_eq!(p.normal, -Vec3::Y); // (2x) × z = −2y
        assert_eq!(p.material, 3);
        assert!(rm.normals.iter().all(|&n| n == -Vec3::Y));
    }
}
