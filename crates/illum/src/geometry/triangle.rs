//! Watertight ray–triangle intersection (Woop, Benthin and Wald, "Watertight
//! Ray/Triangle Intersection", JCGT 2013).
//!
//! The ray is made the +z axis of a sheared space (a permutation of the axes
//! so that the largest direction component is z, then a shear that maps d to
//! (0, 0, 1)). The triangle's 2-D edge functions U, V, W about the origin
//! then decide the hit. They are computed from the same vertex values in
//! both triangles that share an edge, so a ray can never slip between them.
//! Where an edge function is exactly zero it is recomputed in double
//! precision; if it is still zero the ray passes exactly through the edge and
//! a tie-break rule (as the top-left rule of rasterizers) gives the edge to
//! exactly one of the two triangles of a consistently wound mesh.

use glam::Vec3;

use super::f4::{F4, F4x2, Lanes};
use super::{Ray, gamma};

/// A triangle (p0, p1, p2) stored by coordinate: row a holds the a
/// coordinates of p0, p1, p2 (and p0's again, padding), so that the test
/// transforms the three vertices together.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    rows: [[f32; 4]; 3],
}

impl Triangle {
    pub fn new(p: [Vec3; 3]) -> Self {
        let row = |a: usize| [p[0][a], p[1][a], p[2][a], p[0][a]];
        Self {
            rows: [row(0), row(1), row(2)],
        }
    }

    /// The vertices p0, p1, p2.
    pub fn points(&self) -> [Vec3; 3] {
        let [x, y, z] = self.rows;
        std::array::from_fn(|i| Vec3::new(x[i], y[i], z[i]))
    }
}

impl From<[Vec3; 3]> for Triangle {
    fn from(p: [Vec3; 3]) -> Self {
        Self::new(p)
    }
}

/// A coordinate axis: an index the compiler knows to be below 3.
#[derive(Clone, Copy, Debug)]
#[repr(u8)]
enum Axis {
    X,
    Y,
    Z,
}

const AXES: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

/// (kx, ky) for each kz: the two axes after kz in cyclic order, swapped
/// in the second row (kx = kz + 1 + swap, ky = kz + 2 − swap, modulo 3).
const NEXT_TWO: [[[Axis; 2]; 3]; 2] = {
    use Axis::*;
    [[[Y, Z], [Z, X], [X, Y]], [[Z, Y], [X, Z], [Y, X]]]
};

/// Per-ray constants of the watertight test: the axis permutation
/// (kx, ky, kz) and the shear (Sx, Sy, Sz) that map a point p relative to
/// the origin to its sheared coordinates x' = p_kx − Sx p_kz,
/// y' = p_ky − Sy p_kz, z' = Sz p_kz.
#[derive(Clone, Copy, Debug)]
pub struct RayPrecomp {
    /// The permutation (kx, ky, kz).
    k: [Axis; 3],
    /// The origin's coordinates o_kx, o_ky, o_kz.
    o: [f32; 3],
    /// −Sx, −Sy and Sz: x' = p_kx + (−Sx) p_kz, y' = p_ky + (−Sy) p_kz,
    /// z' = Sz p_kz.
    shear: [f32; 3],
}

impl RayPrecomp {
    pub fn new(ray: &Ray) -> Self {
        // Without branches (the ray's direction is random): kz is the axis
        // of the largest |d|, the first of equals.
        let a = ray.d.abs();
        let x_largest = (a.x > a.y) & (a.x > a.z);
        let y_larger = a.y > a.z;
        let kz = (!x_largest as usize) * (2 - y_larger as usize);
        let (d, o) = (ray.d.to_array(), ray.o.to_array());
        let dz = d[kz];
        // Keep the winding of the sheared triangle: swap kx, ky if d_kz < 0.
        let [kx, ky] = NEXT_TWO[(dz < 0.0) as usize][kz];
        let k = [kx, ky, AXES[kz]];
        let (kx, ky) = (kx as usize, ky as usize);
        Self {
            k,
            o: [o[kx], o[ky], o[kz]],
            shear: [-(d[kx] / dz), -(d[ky] / dz), 1.0 / dz],
        }
    }

    /// The sheared coordinates x', y', z' of p − o for the three vertices
    /// at once (lanes 0–2), from the lanes of a triangle's rows (`row(a)`:
    /// the a coordinates), one triangle's or two's.
    #[inline(always)]
    fn shear<L: Lanes>(&self, row: impl Fn(Axis) -> L) -> [L; 3] {
        let [kx, ky, kz] = self.k;
        let [ox, oy, oz] = self.o;
        let [sx, sy, sz] = self.shear;
        let z = row(kz) - L::splat(oz);
        [
            row(kx) - L::splat(ox) + L::splat(sx) * z,
            row(ky) - L::splat(oy) + L::splat(sy) * z,
            L::splat(sz) * z,
        ]
    }
}

/// A hit: the ray parameter t and the barycentric weights (b0, b1, b2) of the
/// three vertices, b0 + b1 + b2 = 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    pub t: f32,
    pub b: [f32; 3],
}

/// Whether an edge lying exactly on the ray belongs to this triangle. The
/// edge runs from `a` to `b` in the sheared 2-D space; `positive` is the
/// triangle's orientation there. The two triangles that share an edge see it
/// in opposite directions with the same orientation, so exactly one of them
/// takes it.
fn owns_edge(ax: f32, ay: f32, bx: f32, by: f32, positive: bool) -> bool {
    let (mut dx, mut dy) = (bx - ax, by - ay);
    if !positive {
        dx = -dx;
        dy = -dy;
    }
    dy > 0.0 || (dy == 0.0 && dx > 0.0)
}

/// The lanes of the three vertices (the fourth is padding).
const VERTICES: u32 = 0b111;

/// Intersects the ray with triangle (p0, p1, p2); hits with 0 < t < t_max.
/// Both faces are hit (no culling).
///
/// With the sheared vertices a = p0', b = p1', c = p2', the edge functions
/// are U = c_x b_y − c_y b_x, V = a_x c_y − a_y c_x, W = b_x a_y − b_y a_x:
/// lane i of the vertices' lanes combined with those of the next and the
/// previous vertex gives the edge function opposite vertex i.
#[inline(always)]
pub fn intersect_triangle(r: &RayPrecomp, tri: &Triangle, t_max: f32) -> Option<TriangleHit> {
    let [x, y, z] = r.shear(|a| F4::load(&tri.rows[a as usize]));
    decide(x, y, z, edge_functions(x, y), t_max)
}

/// The edge functions U, V, W from the sheared x' and y' of the vertices
/// (see [`intersect_triangle`]).
#[inline(always)]
fn edge_functions<L: Lanes>(x: L, y: L) -> L {
    x.previous() * y.next() - y.previous() * x.next()
}

/// [`intersect_triangle`] of a and of b (with t_max lowered to a's hit, as
/// when b is tested after a), both triangles in one register: a ray that
/// misses both (the common case) is rejected by one branch. A triangle
/// whose `skip` is set is taken as missed.
#[inline(always)]
pub fn intersect_triangle_pair(
    r: &RayPrecomp,
    a: &Triangle,
    b: &Triangle,
    t_max: f32,
    skip: [bool; 2],
) -> [Option<TriangleHit>; 2] {
    let [x, y, z] = r.shear(|k| F4x2::load(&a.rows[k as usize], &b.rows[k as usize]));
    let e = edge_functions(x, y);
    let zero = F4x2::splat(0.0);
    let (lt, gt, eq) = (e.lt(zero), e.gt(zero), e.eq(zero));
    // As `decide` rejects a triangle: edge functions of both signs, none
    // zero (a zero one is recomputed first).
    let misses = |k: usize| {
        let half = |bits: u32| bits >> (4 * k) & VERTICES;
        (half(eq) == 0) & (half(lt) != 0) & (half(gt) != 0)
    };
    let (miss_a, miss_b) = (misses(0) | skip[0], misses(1) | skip[1]);
    if miss_a & miss_b {
        return [None, None];
    }
    // (`decide` written out twice rather than in a closure, which the
    // optimizer may leave a call when the caller grows.)
    let hit_a = if miss_a {
        None
    } else {
        decide(x.half(0), y.half(0), z.half(0), e.half(0), t_max)
    };
    let hit_b = if miss_b {
        None
    } else {
        let t_max = hit_a.map_or(t_max, |h| h.t);
        decide(x.half(1), y.half(1), z.half(1), e.half(1), t_max)
    };
    [hit_a, hit_b]
}

/// The watertight test from the sheared vertices x, y, z and the edge
/// functions e.
#[inline(always)]
fn decide(x: F4, y: F4, z: F4, mut e: F4, t_max: f32) -> Option<TriangleHit> {
    let zero = F4::splat(0.0);
    // The conditions below are combined with `&` and `|` rather than the
    // short-circuit operators: one hard-to-predict branch per decision.
    // The lanes whose edge function is exactly zero (a ray through an edge
    // or a vertex, or one to be recomputed more precisely).
    let mut zeros = e.eq(zero) & VERTICES;
    if zeros != 0 {
        let (x, y) = (x.to_array(), y.to_array());
        let edge = |i: usize| {
            let (p, q) = ((i + 2) % 3, (i + 1) % 3);
            (x[p] as f64 * y[q] as f64 - y[p] as f64 * x[q] as f64) as f32
        };
        e = F4::load(&[edge(0), edge(1), edge(2), 0.0]);
        zeros = e.eq(zero) & VERTICES;
    }
    if (e.lt(zero) & VERTICES != 0) & (e.gt(zero) & VERTICES != 0) {
        return None;
    }
    let [u, v, w, _] = e.to_array();
    let det = u + v + w;
    if zeros != 0 {
        let (x, y) = (x.to_array(), y.to_array());
        let pos = det > 0.0;
        // The edge opposite vertex i runs from vertex i + 1 to i + 2.
        let owns = |i: usize| {
            let (p, q) = ((i + 1) % 3, (i + 2) % 3);
            owns_edge(x[p], y[p], x[q], y[q], pos)
        };
        if (u == 0.0 && !owns(0)) || (v == 0.0 && !owns(1)) || (w == 0.0 && !owns(2)) {
            return None;
        }
    }
    // 0 < t < t_max, compared as T = t · det against 0 and t_max · det
    // (false for det = 0).
    let [tu, tv, tw, _] = (e * z).to_array();
    let t_scaled = tu + tv + tw;
    let end = t_max * det;
    let ahead = ((det < 0.0) & (t_scaled < 0.0) & (t_scaled > end))
        | ((det > 0.0) & (t_scaled > 0.0) & (t_scaled < end));
    if !ahead {
        return None;
    }
    let inv = 1.0 / det;
    let t = t_scaled * inv;
    // Reject hits whose t cannot be told from 0 under rounding: a ray that
    // starts on this very triangle (pbrt, 3rd ed., §3.9.6, with the bounds
    // γ_n of the sheared coordinates, edge functions and t).
    // (No NaN gets this far: it would have made det or T NaN.)
    let largest = |c: F4| {
        let a = c.abs();
        a.max(a.next()).max(a.previous()).first()
    };
    let (max_x, max_y, max_z) = (largest(x), largest(y), largest(z));
    let delta_x = gamma(5) * (max_x + max_z);
    let delta_y = gamma(5) * (max_y + max_z);
    let delta_z = gamma(3) * max_z;
    let delta_e = 2.0 * (gamma(2) * max_x * max_y + delta_y * max_x + delta_x * max_y);
    let max_e = largest(e);
    let delta_t = 3.0 * (gamma(3) * max_e * max_z + delta_e * max_z + delta_z * max_e) * inv.abs();
    if t <= delta_t {
        return None;
    }
    Some(TriangleHit {
        t,
        b: [u * inv, v * inv, w * inv],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::Rng;

    fn hit(o: Vec3, d: Vec3, p: &[Vec3; 3]) -> Option<TriangleHit> {
        intersect_triangle(
            &RayPrecomp::new(&Ray::new(o, d)),
            &Triangle::new(*p),
            f32::INFINITY,
        )
    }

    #[test]
    fn hit_distance_barycentrics_match_hand_computation() {
        // Triangle in the plane z = −2.
        let p = [
            Vec3::new(0.0, 0.0, -2.0),
            Vec3::new(1.0, 0.0, -2.0),
            Vec3::new(0.0, 1.0, -2.0),
        ];
        let h = hit(Vec3::new(0.25, 0.5, 0.0), -Vec3::Z, &p).unwrap();
        assert_eq!(h.t, 2.0);
        // x = b1·1, y = b2·1 → b1 = 0.25, b2 = 0.5, b0 = 0.25.
        for (got, want) in h.b.iter().zip([0.25, 0.25, 0.5]) {
            assert!((got - want).abs() < 1e-6, "{:?}", h.b);
        }
        // Oblique, unnormalized direction towards the same point: t = 1.
        let target = Vec3::new(0.25, 0.5, -2.0);
        let o = Vec3::new(3.0, -1.0, 4.0);
        let h = hit(o, target - o, &p).unwrap();
        assert!((h.t - 1.0).abs() < 1e-6);
        // From behind: still a hit (no culling).
        assert!(hit(Vec3::new(0.25, 0.5, -5.0), Vec3::Z, &p).is_some());
        // Outside the triangle, behind the origin, beyond t_max.
        assert!(hit(Vec3::new(0.6, 0.6, 0.0), -Vec3::Z, &p).is_none());
        assert!(hit(Vec3::new(0.25, 0.5, 0.0), Vec3::Z, &p).is_none());
        let r = RayPrecomp::new(&Ray::new(Vec3::new(0.25, 0.5, 0.0), -Vec3::Z));
        assert!(intersect_triangle(&r, &Triangle::new(p), 1.999).is_none());
        // Parallel to the plane.
        assert!(hit(Vec3::new(-1.0, 0.2, -2.0), Vec3::X, &p).is_none());
    }

    /// An octahedron subdivided into a closed, consistently wound mesh.
    fn closed_mesh() -> (Vec<Vec3>, Vec<[usize; 3]>) {
        let v = vec![Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        let f = vec![
            [0, 2, 4],
            [2, 1, 4],
            [1, 3, 4],
            [3, 0, 4],
            [2, 0, 5],
            [1, 2, 5],
            [3, 1, 5],
            [0, 3, 5],
        ];
        // Perturb the vertices so that the edges are not axis-aligned.
        let v = v
            .into_iter()
            .enumerate()
            .map(|(i, p)| p * (1.0 + 0.1 * i as f32) + Vec3::new(0.013, -0.027, 0.031))
            .collect();
        (v, f)
    }

    #[test]
    fn rays_through_shared_edges_hit_exactly_one_of_the_two_triangles() {
        let (v, f) = closed_mesh();
        // Every edge and the pair of faces that share it.
        let mut edges = Vec::new();
        for (i, fi) in f.iter().enumerate() {
            for e in 0..3 {
                let (a, b) = (fi[e], fi[(e + 1) % 3]);
                let twin = f
                    .iter()
                    .position(|fj| (0..3).any(|k| fj[k] == b && fj[(k + 1) % 3] == a));
                if let Some(j) = twin.filter(|&j| i < j) {
                    edges.push((a, b, i, j));
                }
            }
        }
        assert_eq!(edges.len(), 12);
        let mut rng = Rng::new(7);
        let points = |i: usize| [v[f[i][0]], v[f[i][1]], v[f[i][2]]];
        let tri = |i: usize| Triangle::new(points(i));
        for n in 0..20_000 {
            let (a, b, i, j) = edges[n % edges.len()];
            // A point on the edge (as exactly as f32 allows) and an origin
            // outside the mesh; every fourth ray is axis-aligned, which makes
            // exact edge ties frequent.
            let s = if n % 8 == 0 { 0.5 } else { rng.f32() };
            let target = v[a] + s * (v[b] - v[a]);
            let o = if n % 4 == 0 {
                let axis = [Vec3::X, Vec3::Y, Vec3::Z][n / 4 % 3];
                target + 5.0 * axis * if n % 3 == 0 { 1.0 } else { -1.0 }
            } else {
                5.0 * rng.unit_vector()
            };
            let d = target - o;
            let r = RayPrecomp::new(&Ray::new(o, d));
            let hi = intersect_triangle(&r, &tri(i), 2.0);
            let hj = intersect_triangle(&r, &tri(j), 2.0);
            // Near t = 1 the ray crosses the edge; a hit on both or neither
            // of the two triangles there would be a double hit or a hole.
            let near = |h: Option<TriangleHit>| h.is_some_and(|h| (h.t - 1.0).abs() < 1e-3);
            // A ray that grazes the silhouette sees one face from the front
            // and one from behind: it may clip the edge (both) or pass it
            // (neither). Every other ray crosses into the mesh there.
            let normal = |[a, b, c]: [Vec3; 3]| (b - a).cross(c - a);
            let (ni, nj) = (normal(points(i)), normal(points(j)));
            let grazing = (ni.dot(d) > 0.0) != (nj.dot(d) > 0.0);
            if grazing {
                assert_eq!(near(hi), near(hj), "ray {n}: edge ({a}, {b})");
            } else {
                assert_ne!(
                    near(hi),
                    near(hj),
                    "ray {n}: edge ({a}, {b}) hit {hi:?} / {hj:?}"
                );
            }
        }
    }

    #[test]
    fn two_triangles_together_give_what_each_gives_alone() {
        let mut rng = Rng::new(3);
        let (mut hits, mut both) = (0, 0);
        for n in 0..20_000 {
            let c = rng.vec3(-1.0, 1.0);
            let tri = |rng: &mut Rng| Triangle::new([0; 3].map(|_| c + rng.vec3(-0.5, 0.5)));
            let (a, b) = (tri(&mut rng), tri(&mut rng));
            // Every fourth pair shares an edge (a quad's two halves), and
            // every eighth ray runs along an axis: edge ties and zero edge
            // functions.
            let b = if n % 4 == 0 {
                let [p0, _, p2] = a.points();
                Triangle::new([p2, p0, c + rng.vec3(-0.5, 0.5)])
            } else {
                b
            };
            let o = rng.vec3(-2.0, 2.0);
            let d = if n % 8 == 0 {
                Vec3::AXES[n / 8 % 3]
                    * if (c - o).dot(Vec3::ONE) > 0.0 {
                        1.0
                    } else {
                        -1.0
                    }
            } else {
                c + rng.vec3(-0.3, 0.3) - o
            };
            let r = RayPrecomp::new(&Ray::new(o, d));
            let t_max = rng.range(0.5, 3.0);
            let alone_a = intersect_triangle(&r, &a, t_max);
            let alone_b = intersect_triangle(&r, &b, alone_a.map_or(t_max, |h| h.t));
            let bits = |h: Option<TriangleHit>| h.map(|h| (h.t.to_bits(), h.b.map(f32::to_bits)));
            let [pa, pb] = intersect_triangle_pair(&r, &a, &b, t_max, [false; 2]);
            assert_eq!(
                (bits(pa), bits(pb)),
                (bits(alone_a), bits(alone_b)),
                "ray {n}"
            );
            hits += (alone_a.is_some() || alone_b.is_some()) as u32;
            both += (alone_a.is_some() && alone_b.is_some()) as u32;
        }
        assert!(hits > 3000 && both > 100, "{hits} hits, {both} on both");
    }

    #[test]
    fn ray_through_a_shared_vertex_hits_exactly_one_triangle_of_the_fan() {
        let (v, f) = closed_mesh();
        let mut rng = Rng::new(11);
        for vertex in 0..v.len() {
            let fan: Vec<usize> = (0..f.len()).filter(|&i| f[i].contains(&vertex)).collect();
            for _ in 0..200 {
                // From outside, through the vertex, towards a point inside
                // the (convex) mesh, so that the ray enters there.
                let inside = Vec3::new(0.013, -0.027, 0.031) + 0.2 * rng.unit_vector();
                let dir = (inside - v[vertex]).normalize();
                let o = v[vertex] - 3.0 * dir;
                let r = RayPrecomp::new(&Ray::new(o, v[vertex] - o));
                let hits = fan
                    .iter()
                    .filter(|&&i| {
                        intersect_triangle(
                            &r,
                            &Triangle::new([v[f[i][0]], v[f[i][1]], v[f[i][2]]]),
                            1.5,
                        )
                        .is_some_and(|h| (h.t - 1.0).abs() < 1e-3)
                    })
                    .count();
                assert_eq!(hits, 1, "vertex {vertex}, direction {dir}");
            }
        }
    }
}
