use glam::Vec3;

use super::{Bounds3, Transform};

/// A triangle mesh in world space: positions, optional per-vertex shading
/// normals, and triangles as index triples (counter-clockwise seen from the
/// side the geometric normal (p1 − p0) × (p2 − p0) points to).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub positions: Vec<Vec3>,
    pub normals: Option<Vec<Vec3>>,
    pub indices: Vec<[u32; 3]>,
    /// For each triangle, the polygon of the source it was cut from (a quad
    /// is two triangles of one polygon, an OBJ face of n vertices n − 2);
    /// `None`: each triangle is its own polygon. Flat shading gives a
    /// polygon one colour.
    pub polygons: Option<Vec<u32>>,
    /// For each triangle, its OBJ smoothing group (0: smoothing off), for
    /// the rasterizer's vertex normals of a mesh without them; `None`: one
    /// group for all.
    pub smoothing: Option<Vec<u32>>,
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    /// The three corner positions of triangle `i`.
    #[inline]
    pub fn triangle(&self, i: usize) -> [Vec3; 3] {
        let [a, b, c] = self.indices[i];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// The unit geometric normal of triangle `i`, (p1 − p0) × (p2 − p0).
    #[inline]
    pub fn face_normal(&self, i: usize) -> Vec3 {
        let [p0, p1, p2] = self.triangle(i);
        (p1 - p0).cross(p2 - p0).normalize_or_zero()
    }

    /// The shading normal at barycentric weights `b` of triangle `i`, whose
    /// face normal is `face`: the interpolated vertex normal where the mesh
    /// has them, else the face normal.
    #[inline]
    pub fn shading_normal(&self, i: usize, b: [f32; 3], face: Vec3) -> Vec3 {
        match &self.normals {
            Some(n) => {
                let [i0, i1, i2] = self.indices[i];
                let v = b[0] * n[i0 as usize] + b[1] * n[i1 as usize] + b[2] * n[i2 as usize];
                v.try_normalize().unwrap_or(face)
            }
            None => face,
        }
    }

    pub fn bounds(&self) -> Bounds3 {
        Bounds3::from_points(&self.positions)
    }

    /// The mesh moved by `t`. A transform that mirrors (negative determinant)
    /// reverses the winding so that face normals keep pointing outwards.
    pub fn transformed(mut self, t: &Transform) -> Self {
        for p in &mut self.positions {
            *p = t.point(*p);
        }
        if let Some(normals) = &mut self.normals {
            for n in normals {
                *n = t.normal(*n);
            }
        }
        if t.flips_orientation() {
            for tri in &mut self.indices {
                tri.swap(1, 2);
            }
        }
        self
    }

    /// Appends another mesh. Normals are kept only if both meshes have them.
    /// The polygon of each triangle (`polygons`, or each triangle its own).
    pub fn polygon_ids(&self) -> Vec<u32> {
        match &self.polygons {
            Some(p) => p.clone(),
            None => (0..self.indices.len() as u32).collect(),
        }
    }

    /// The number of polygons.
    pub fn polygon_count(&self) -> usize {
        match &self.polygons {
            Some(p) => p.iter().max().map_or(0, |&m| m as usize + 1),
            None => self.indices.len(),
        }
    }

    pub fn append(&mut self, other: Mesh) {
        let base = self.positions.len() as u32;
        self.polygons = if self.polygons.is_none() && other.polygons.is_none() {
            None
        } else {
            let first = self.polygon_count() as u32;
            let mut ids = self.polygon_ids();
            ids.extend(other.polygon_ids().into_iter().map(|i| i + first));
            Some(ids)
        };
        self.smoothing = if self.smoothing.is_none() && other.smoothing.is_none() {
            None
        } else {
            let groups = |m: &Mesh, n: usize| m.smoothing.clone().unwrap_or_else(|| vec![1; n]);
            let mut g = groups(self, self.indices.len());
            g.extend(groups(&other, other.indices.len()));
            Some(g)
        };
        self.normals = if self.positions.is_empty() {
            other.normals
        } else {
            match (self.normals.take(), other.normals) {
                (Some(mut a), Some(b)) => {
                    a.extend(b);
                    Some(a)
                }
                _ => None,
            }
        };
        self.positions.extend(other.positions);
        self.indices
            .extend(other.indices.into_iter().map(|t| t.map(|i| i + base)));
    }

    /// A parallelogram with corner `c` and edges `u`, `v`: two triangles
    /// (c, c+u, c+u+v) and (c, c+u+v, c+v), normal u × v.
    pub fn quad(c: Vec3, u: Vec3, v: Vec3) -> Self {
        Self {
            positions: vec![c, c + u, c + u + v, c + v],
            normals: None,
            indices: vec![[0, 1, 2], [0, 2, 3]],
            polygons: Some(vec![0, 0]),
            smoothing: None,
        }
    }

    /// The axis-aligned box [min, max] as 12 triangles with outward normals.
    pub fn cuboid(min: Vec3, max: Vec3) -> Self {
        let e = max - min;
        let (x, y, z) = (
            Vec3::new(e.x, 0.0, 0.0),
            Vec3::new(0.0, e.y, 0.0),
            Vec3::new(0.0, 0.0, e.z),
        );
        let faces = [
            (min, z, y),     // x = min.x, normal −x
            (min + x, y, z), // x = max.x, normal +x
            (min, x, z),     // y = min.y, normal −y
            (min + y, z, x), // y = max.y, normal +y
            (min, y, x),     // z = min.z, normal −z
            (min + z, x, y), // z = max.z, normal +z
        ];
        let mut m = Mesh::default();
        for (c, u, v) in faces {
            m.append(Mesh::quad(c, u, v));
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cuboid_faces_point_outwards() {
        let m = Mesh::cuboid(Vec3::ZERO, Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(m.triangle_count(), 12);
        let c = Vec3::new(0.5, 1.0, 1.5);
        for i in 0..12 {
            let [p0, p1, p2] = m.triangle(i);
            let centroid = (p0 + p1 + p2) / 3.0;
            assert!(
                m.face_normal(i).dot(centroid - c) > 0.0,
                "face {i} points inwards"
            );
        }
    }

    #[test]
    fn mirroring_keeps_normals_outwards() {
        let t = Transform::from_trs(Vec3::ZERO, Vec3::ZERO, Vec3::new(-1.0, 1.0, 1.0)).unwrap();
        let m = Mesh::cuboid(Vec3::ZERO, Vec3::ONE).transformed(&t);
        let c = Vec3::new(-0.5, 0.5, 0.5);
        for i in 0..12 {
            let [p0, p1, p2] = m.triangle(i);
            assert!(m.face_normal(i).dot((p0 + p1 + p2) / 3.0 - c) > 0.0);
        }
    }
}
