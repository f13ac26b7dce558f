//! The scene as the rasterizer draws it: one list of triangles in world
//! space with vertex normals, and for each triangle its material and the
//! polygon it belongs to (flat shading lights a polygon once, at its
//! centroid, with its face normal).
//!
//! Spheres become UV spheres of `rings` × `segments` (the layout of the
//! llvmpipe peer's `uv_sphere()`: rings of latitude from the north pole,
//! the seam column repeated, the poles' degenerate triangles left out),
//! disks fans of `segments` triangles. A mesh without vertex normals gets
//! angle-weighted averages of the face normals around each vertex, over the
//! faces of the same OBJ smoothing group within the crease angle of the
//! face at hand: a vertex on an edge sharper than that, or between two
//! groups, is split, so a box keeps its flat faces.

use std::collections::HashMap;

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
    /// vertices' worth of tessellation, disks with `segments` triangles;
    /// meshes without normals smoothed within the scene's crease angle.
    pub fn of_scene(scene: &Scene, rings: u32, segments: u32) -> Self {
        let cos_crease = scene.settings.raster.crease_angle.to_radians().cos();
        let mut out = Self::default();
        for obj in &scene.objects {
            let mesh = match &obj.geometry {
                Geometry::Mesh(m) if m.normals.is_none() => smooth(m, cos_crease),
                Geometry::Mesh(m) => m.clone(),
                Geometry::Sphere(s) => sphere(s, rings, segments),
                Geometry::Disk(d) => disk(d, segments),
            };
            out.append(&mesh, obj.material);
        }
        out
    }

    /// Adds a mesh drawn with `material` (without normals: smoothed at any
    /// angle).
    pub fn append(&mut self, mesh: &Mesh, material: u32) {
        if mesh.normals.is_none() {
            return self.append(&smooth(mesh, -1.0), material);
        }
        let base = self.positions.len() as u32;
        let normals = mesh.normals.clone().expect("normals");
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

/// The mesh with vertex normals: at each corner of a triangle t, the
/// normalized Σ α_f n_f over the faces f around the vertex in the same
/// smoothing group as t with n_f · n_t ≥ cos(crease), α_f the face's angle
/// at the vertex (angle weighting: a quad counts the same however it is
/// cut); a face with smoothing off (group 0) keeps its face normal. Corners
/// of one vertex that get different normals become separate vertices.
/// Vertices at the same position count as one (a mesh need not share them).
pub fn smooth(mesh: &Mesh, cos_crease: f32) -> Mesh {
    let mut weld: HashMap<[u32; 3], u32> = HashMap::new();
    let canonical: Vec<u32> = mesh
        .positions
        .iter()
        .enumerate()
        .map(|(i, p)| {
            *weld
                .entry(p.to_array().map(f32::to_bits))
                .or_insert(i as u32)
        })
        .collect();
    let indices: Vec<[u32; 3]> = mesh
        .indices
        .iter()
        .map(|t| t.map(|v| canonical[v as usize]))
        .collect();
    let unit: Vec<Vec3> = (0..mesh.triangle_count())
        .map(|i| mesh.face_normal(i))
        .collect();
    // The faces around each vertex (compressed rows).
    let mut start = vec![0usize; mesh.positions.len() + 1];
    for t in &indices {
        for &v in t {
            start[v as usize + 1] += 1;
        }
    }
    for k in 1..start.len() {
        start[k] += start[k - 1];
    }
    let mut faces = vec![0u32; start[mesh.positions.len()]];
    let mut next = start.clone();
    for (f, t) in indices.iter().enumerate() {
        for &v in t {
            faces[next[v as usize]] = f as u32;
            next[v as usize] += 1;
        }
    }
    let mut out = Mesh {
        positions: Vec::with_capacity(mesh.positions.len()),
        normals: Some(Vec::with_capacity(mesh.positions.len())),
        indices: Vec::with_capacity(mesh.indices.len()),
        polygons: mesh.polygons.clone(),
        smoothing: None,
    };
    let mut seen: HashMap<(u32, [u32; 3]), u32> = HashMap::new();
    // The normal at vertex v for a face of smoothing group g and unit normal
    // n depends on (v, g, n) only: computed once per such triple, so that a
    // vertex shared by many faces of one plane costs its faces once, not
    // once per face (a fan of 100,000 triangles, or 20,000 copies of one).
    let mut normal_at: HashMap<(u32, u32, [u32; 3]), Vec3> = HashMap::new();
    for (t, tri) in indices.iter().enumerate() {
        let group = mesh.smoothing.as_ref().map_or(u32::MAX, |g| g[t]);
        let corner = tri.map(|v| {
            let angle = |f: usize| corner_angle(&mesh.positions, &indices[f], v);
            let n = if group == 0 {
                // Smoothing off: its own face alone (within the crease
                // angle of itself, as the sum below would test it).
                let own = if unit[t].dot(unit[t]) >= cos_crease {
                    unit[t] * angle(t)
                } else {
                    Vec3::ZERO
                };
                (Vec3::ZERO + own).normalize_or_zero()
            } else {
                let key = (v, group, unit[t].to_array().map(f32::to_bits));
                *normal_at.entry(key).or_insert_with(|| {
                    let around = &faces[start[v as usize]..start[v as usize + 1]];
                    around
                        .iter()
                        .map(|&f| f as usize)
                        .filter(|&f| {
                            let same = mesh.smoothing.as_ref().is_none_or(|g| g[f] == group);
                            same && unit[f].dot(unit[t]) >= cos_crease
                        })
                        .map(|f| unit[f] * angle(f))
                        .sum::<Vec3>()
                        .normalize_or_zero()
                })
            };
            *seen
                .entry((v, n.to_array().map(f32::to_bits)))
                .or_insert_with(|| {
                    out.positions.push(mesh.positions[v as usize]);
                    out.normals.as_mut().expect("normals").push(n);
                    out.positions.len() as u32 - 1
                })
        });
        out.indices.push(corner);
    }
    out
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
        smoothing: None,
    }
}

/// The angle of triangle `t` at its vertex `v`.
fn corner_angle(positions: &[Vec3], t: &[u32; 3], v: u32) -> f32 {
    let k = t.iter().position(|&i| i == v).expect("v is a corner of t");
    let p = |j: usize| positions[t[(k + j) % 3] as usize];
    let (a, b) = (
        (p(1) - p(0)).normalize_or_zero(),
        (p(2) - p(0)).normalize_or_zero(),
    );
    a.dot(b).clamp(-1.0, 1.0).acos()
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
    positions.extend((0..s).map(|k| d.point(d.radius, k as f32 / s as f32)));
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
        smoothing: None,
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

    #[test]
    fn a_box_keeps_flat_faces_below_its_crease_angle_and_rounds_above() {
        let cube = Mesh::cuboid(Vec3::ZERO, Vec3::ONE);
        // 60°: every corner takes its own face's normal; 24 vertices.
        let sharp = smooth(&cube, 60f32.to_radians().cos());
        assert_eq!(sharp.positions.len(), 24);
        for i in 0..sharp.triangle_count() {
            let n = sharp.face_normal(i);
            for &v in &sharp.indices[i] {
                assert!((sharp.normals.as_ref().unwrap()[v as usize] - n).length() < 1e-6);
            }
        }
        // 180°: one normal per corner of the cube, along its diagonal
        // (each face counts its 90° at the corner, however it is cut).
        let round = smooth(&cube, -1.0);
        assert_eq!(round.positions.len(), 8);
        for (p, n) in round.positions.iter().zip(round.normals.as_ref().unwrap()) {
            let diagonal = (*p - Vec3::splat(0.5)).normalize();
            assert!((*n - diagonal).length() < 1e-6, "{p}: {n}");
        }
    }

    #[test]
    fn faces_in_one_plane_around_a_vertex_share_its_normal() {
        // 5,000 copies of one triangle and a fan of 2,000 triangles in the
        // plane z = 0 (both took time quadratic in the faces at a vertex):
        // every vertex normal is the plane's, +z.
        let tri = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let copies = Mesh {
            positions: tri.to_vec(),
            normals: None,
            indices: vec![[0, 1, 2]; 5000],
            polygons: None,
            smoothing: None,
        };
        let n = 2000;
        let rim = (0..n).map(|i| {
            let a = std::f32::consts::TAU * i as f32 / n as f32;
            Vec3::new(a.cos(), a.sin(), 0.0)
        });
        let fan = Mesh {
            positions: std::iter::once(Vec3::ZERO).chain(rim).collect(),
            normals: None,
            indices: (0..n).map(|i| [0, 1 + i, 1 + (i + 1) % n]).collect(),
            polygons: None,
            smoothing: None,
        };
        for mesh in [copies, fan] {
            let smooth = smooth(&mesh, 0.5);
            let normals = smooth.normals.unwrap();
            assert!(normals.iter().all(|n| (*n - Vec3::Z).length() < 1e-6));
            assert_eq!(smooth.positions.len(), mesh.positions.len());
        }
    }

    #[test]
    fn smoothing_groups_decide_which_faces_share_a_normal() {
        // The cube at any crease angle: with all faces in one group the
        // corners are rounded (8 vertices); with each face its own group,
        // or with smoothing off, every corner keeps its face normal (24).
        let cube = Mesh::cuboid(Vec3::ZERO, Vec3::ONE);
        let groups = |g: &dyn Fn(usize) -> u32| Mesh {
            smoothing: Some((0..cube.triangle_count()).map(g).collect()),
            ..cube.clone()
        };
        let vertices = |m: &Mesh| smooth(m, -1.0).positions.len();
        assert_eq!(vertices(&groups(&|_| 7)), 8);
        let polygons = cube.polygon_ids();
        assert_eq!(vertices(&groups(&|t| polygons[t] + 1)), 24);
        assert_eq!(vertices(&groups(&|_| 0)), 24);
        // The same from an OBJ file: two faces of a roof in group 1 share
        // the ridge's normal, a third in group 2 does not.
        let obj = "v 0 0 0\nv 1 0 0\nv 1 1 1\nv 0 1 1\nv 1 0 2\nv 0 0 2\n\
            s 1\nf 1 2 3 4\nf 4 3 5 6\n";
        let parse = |text: &str| crate::scene::parse_obj(text.as_bytes()).unwrap();
        let roof = smooth(&parse(obj), -1.0);
        assert_eq!(roof.positions.len(), 6, "one normal along the ridge");
        let split = obj.replace("f 1 2 3 4\nf", "f 1 2 3 4\ns 2\nf");
        assert_eq!(smooth(&parse(&split), -1.0).positions.len(), 8);
    }
}
