//! A bounding volume hierarchy over every primitive of a scene (triangles
//! and spheres together), built with the binned surface area heuristic
//! (`build`) as a binary tree, then collapsed into a wide tree (each
//! node holds the boxes of up to eight children, tested against a ray
//! together) and flattened into depth-first order for traversal
//! (`traverse`).

mod build;
mod traverse;

use glam::Vec3;

use crate::geometry::{
    Bounds3, Disk, Ray, RayPrecomp, Sphere, Triangle, TriangleHit, TriangleRef, intersect_triangle,
    intersect_triangle_pair,
};

/// The geometric shape of a primitive, stored by value in leaf order so that
/// traversal touches contiguous memory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    Triangle(Triangle),
    Sphere(Sphere),
    Disk(Disk),
}

/// A primitive with the ids that lead back to the scene: `geometry` is the
/// scene's shape (mesh or sphere) number, `index` the triangle within it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Primitive {
    pub shape: Shape,
    pub geometry: u32,
    pub index: u32,
}

impl Primitive {
    pub fn bounds(&self) -> Bounds3 {
        match &self.shape {
            Shape::Triangle(t) => Bounds3::from_points(&t.points()),
            Shape::Sphere(s) => Bounds3 {
                min: s.center - Vec3::splat(s.radius),
                max: s.center + Vec3::splat(s.radius),
            },
            Shape::Disk(d) => d.bounds(),
        }
    }

    /// Whether this is triangle `id`.
    #[inline(always)]
    fn is(&self, id: TriangleRef) -> bool {
        self.geometry == id.geometry && self.index == id.index
    }

    /// The hit with 0 < t < t_max, if any.
    #[inline(always)]
    pub fn intersect(&self, ray: &Ray, pre: &RayPrecomp, t_max: f32) -> Option<Hit> {
        let (t, b) = match &self.shape {
            Shape::Triangle(p) => {
                let h = intersect_triangle(pre, p, t_max)?;
                (h.t, h.b)
            }
            Shape::Sphere(s) => (s.intersect(ray, t_max)?, [1.0, 0.0, 0.0]),
            Shape::Disk(d) => (d.intersect(ray, t_max)?, [1.0, 0.0, 0.0]),
        };
        Some(self.hit(t, b))
    }

    /// This primitive's hit record at t (barycentric weights b).
    #[inline(always)]
    fn hit(&self, t: f32, b: [f32; 3]) -> Hit {
        Hit {
            t,
            geometry: self.geometry,
            index: self.index,
            b,
        }
    }
}

/// Hands each hit with t < t_max of a leaf's primitives, in order, to
/// `found`, two triangles at a time where two follow each other
/// (`intersect_triangle_pair`), without testing the triangle the ray
/// leaves (`ray.from`); after a hit t_max is its t. `found` returns whether
/// to go on; returns whether it stopped the search.
#[inline(always)]
fn leaf_hits(
    mut prims: &[Primitive],
    ray: &Ray,
    pre: &RayPrecomp,
    mut t_max: f32,
    mut found: impl FnMut(Hit) -> bool,
) -> bool {
    let from = ray.from;
    loop {
        let (hits, rest) = match prims {
            [
                p @ Primitive {
                    shape: Shape::Triangle(a),
                    ..
                },
                q @ Primitive {
                    shape: Shape::Triangle(b),
                    ..
                },
                rest @ ..,
            ] => {
                // (b's hit is found with t_max lowered to a's.)
                let skip = [p.is(from), q.is(from)];
                let [ha, hb] = intersect_triangle_pair(pre, a, b, t_max, skip);
                let hit = |p: &Primitive, h: Option<TriangleHit>| h.map(|h| p.hit(h.t, h.b));
                ([hit(p, ha), hit(q, hb)], rest)
            }
            [p, rest @ ..] if p.is(from) => ([None, None], rest),
            [p, rest @ ..] => ([p.intersect(ray, pre, t_max), None], rest),
            [] => return false,
        };
        for h in hits.into_iter().flatten() {
            t_max = h.t;
            if !found(h) {
                return true;
            }
        }
        prims = rest;
    }
}

/// The closest hit of a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter: the hit point is o + t·d.
    pub t: f32,
    pub geometry: u32,
    pub index: u32,
    /// Barycentric weights of the triangle's vertices (unused for spheres and disks).
    pub b: [f32; 3],
}

impl Hit {
    /// The primitive hit, as a [`TriangleRef`] (which names a triangle
    /// only where the hit is on one).
    pub fn triangle(&self) -> TriangleRef {
        TriangleRef {
            geometry: self.geometry,
            index: self.index,
        }
    }
}

/// Children per node of the flattened hierarchy.
const WIDTH: usize = 8;

/// A node of the flattened wide hierarchy: the boxes of up to [`WIDTH`]
/// children in structure-of-arrays layout (so one ray is tested against all
/// of them at once). An empty slot has an empty box, which no ray hits.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
struct Node {
    /// min x, min y, min z, max x, max y, max z of the children.
    bounds: [[f32; WIDTH]; 6],
    /// Inner child: its node index; leaf child: its first primitive.
    child: [u32; WIDTH],
    /// Leaf child: its number of primitives; inner child or empty slot: 0.
    count: [u32; WIDTH],
}

/// The hierarchy: nodes in depth-first order and the primitives in leaf order.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    primitives: Vec<Primitive>,
}

impl Bvh {
    pub fn primitives(&self) -> &[Primitive] {
        &self.primitives
    }

    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bytes of nodes and primitives.
    pub fn memory_bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Node>()
            + self.primitives.len() * std::mem::size_of::<Primitive>()
    }

    /// The box around everything.
    pub fn bounds(&self) -> Bounds3 {
        let Some(root) = self.nodes.first() else {
            return Bounds3::EMPTY;
        };
        (0..WIDTH).fold(Bounds3::EMPTY, |b, i| {
            let c = Bounds3 {
                min: Vec3::new(root.bounds[0][i], root.bounds[1][i], root.bounds[2][i]),
                max: Vec3::new(root.bounds[3][i], root.bounds[4][i], root.bounds[5][i]),
            };
            if c.is_empty() { b } else { b.union(c) }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::Rng;

    fn soup(rng: &mut Rng, n: usize) -> Vec<Primitive> {
        let mut prims: Vec<Primitive> = (0..n)
            .map(|i| {
                let c = rng.vec3(-1.0, 1.0);
                let p = [
                    c + rng.vec3(-0.08, 0.08),
                    c + rng.vec3(-0.08, 0.08),
                    c + rng.vec3(-0.08, 0.08),
                ];
                Primitive {
                    shape: Shape::Triangle(p.into()),
                    geometry: 0,
                    index: i as u32,
                }
            })
            .collect();
        for i in 0..20 {
            let s = Sphere {
                center: rng.vec3(-1.0, 1.0),
                radius: rng.range(0.01, 0.1),
            };
            prims.push(Primitive {
                shape: Shape::Sphere(s),
                geometry: 1,
                index: i,
            });
        }
        prims
    }

    fn random_ray(rng: &mut Rng) -> Ray {
        Ray::new(rng.vec3(-1.5, 1.5), rng.unit_vector())
    }

    #[test]
    fn closest_hit_and_any_hit_agree_with_brute_force() {
        let mut rng = Rng::new(1);
        let prims = soup(&mut rng, 3000);
        let bvh = Bvh::build(prims.clone());
        assert_eq!(bvh.primitives().len(), prims.len());
        let mut hits = 0;
        for _ in 0..10_000 {
            let ray = random_ray(&mut rng);
            let t_max = rng.range(0.2, 4.0);
            let pre = RayPrecomp::new(&ray);
            let brute = prims
                .iter()
                .filter_map(|p| p.intersect(&ray, &pre, t_max))
                .min_by(|a, b| a.t.total_cmp(&b.t));
            let got = bvh.intersect(&ray, t_max);
            match (brute, got) {
                (None, None) => {}
                (Some(a), Some(b)) => {
                    hits += 1;
                    assert_eq!(a.t, b.t);
                    // Distinct primitives at the very same t are a tie.
                    assert!((a.geometry, a.index) == (b.geometry, b.index) || a.t == b.t);
                }
                _ => panic!("BVH {got:?} vs brute force {brute:?}"),
            }
            assert_eq!(bvh.occluded(&ray, t_max), brute.is_some());
        }
        assert!(hits > 1000, "too few hits ({hits}) to test anything");
    }

    #[test]
    fn a_ray_leaving_a_triangle_never_hits_it_so_skipping_it_changes_nothing() {
        use crate::geometry::{barycentric_point, offset_ray_origin};
        let mut rng = Rng::new(9);
        let prims = soup(&mut rng, 3000);
        let bvh = Bvh::build(prims.clone());
        let (mut hits, mut blocked) = (0, 0);
        for k in 0..20_000 {
            let i = (rng.u64() % 3000) as usize;
            let Shape::Triangle(tri) = prims[i].shape else {
                unreachable!("the first 3000 are triangles")
            };
            // A point of the triangle and its error bound, as the scene's
            // hit record computes them, and a ray leaving it to one side
            // (a fifth of them at grazing angles), from the offset origin.
            let [p0, p1, p2] = tri.points();
            let (u, v) = (rng.f32(), rng.f32());
            let (u, v) = if u + v > 1.0 {
                (1.0 - u, 1.0 - v)
            } else {
                (u, v)
            };
            let (p, p_error) = barycentric_point([p0, p1, p2], [1.0 - u - v, u, v]);
            let mut n = (p1 - p0).cross(p2 - p0).normalize();
            if rng.f32() < 0.5 {
                n = -n;
            }
            let w = rng.unit_vector();
            let mut d = w - w.dot(n) * n; // in the plane
            let lift = if k % 5 == 0 { 1e-4 } else { 1.0 };
            d = (d.normalize_or_zero() + rng.range(1e-3, 1.0) * lift * n).normalize();
            let ray = Ray::new(offset_ray_origin(p, p_error, n), d);
            let from = TriangleRef {
                geometry: 0,
                index: i as u32,
            };
            let t_max = rng.range(0.05, 3.0);
            let hit = bvh.intersect(&ray, t_max);
            assert!(
                hit.is_none_or(|h| h.triangle() != from),
                "ray {k} hit its own triangle"
            );
            let leaving = Ray::leaving(ray.o, ray.d, from);
            let skipping = bvh.intersect(&leaving, t_max);
            assert_eq!(
                hit.map(|h| (h.t, h.index)),
                skipping.map(|h| (h.t, h.index))
            );
            let occluded = bvh.occluded(&ray, t_max);
            assert_eq!(occluded, bvh.occluded(&leaving, t_max));
            hits += hit.is_some() as u32;
            blocked += occluded as u32;
        }
        assert!(
            hits > 1000 && blocked > 1000,
            "{hits} hits, {blocked} blocked"
        );
    }

    #[test]
    fn degenerate_inputs_build_valid_trees() {
        // All primitives at the same place, plus an empty hierarchy.
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let prims: Vec<Primitive> = (0..1000)
            .map(|i| Primitive {
                shape: Shape::Triangle(p.into()),
                geometry: 0,
                index: i,
            })
            .collect();
        let bvh = Bvh::build(prims);
        let ray = Ray::new(Vec3::new(0.2, 0.2, 1.0), -Vec3::Z);
        assert_eq!(bvh.intersect(&ray, f32::INFINITY).map(|h| h.t), Some(1.0));
        let empty = Bvh::build(Vec::new());
        assert!(empty.intersect(&ray, f32::INFINITY).is_none());
        assert!(!empty.occluded(&ray, f32::INFINITY));
    }
}
