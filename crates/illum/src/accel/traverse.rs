//! Closest-hit and any-hit traversal of the wide hierarchy.
//!
//! Each node's child boxes are slab-tested against the ray together
//! (structure-of-arrays layout, so the compiler vectorizes the test). The
//! far distance is enlarged by 1 + 2γ₃, which makes the box test
//! conservative under floating-point rounding (Ize, "Robust BVH Ray
//! Traversal", JCGT 2013); a NaN from 0 · ∞ (a ray in a slab's plane)
//! fails every comparison and so never widens the interval. Closest-hit
//! traversal descends into the nearest hit child of a node first; the
//! others wait on the stack, and any whose entry distance lies beyond the
//! closest hit found by the time it is popped is skipped.

use std::hint::select_unpredictable;
use std::mem::MaybeUninit;

use super::{Bvh, Hit, Node, WIDTH, leaf_hits};
use crate::geometry::{Ray, RayPrecomp};

/// Traversal stack entries: each visited node pushes at most WIDTH − 1 more
/// than it pops, and the builder bounds the depth (`build::MAX_SAH_DEPTH`).
pub(super) const STACK: usize = 544;

const ROBUST_FAR: f32 = 1.0 + 2.0 * (3.0 * f32::EPSILON * 0.5) / (1.0 - 3.0 * f32::EPSILON * 0.5);

struct RayBox {
    o: [f32; 3],
    inv: [f32; 3],
    /// Per axis, whether the near plane is the max plane (d < 0).
    from_max: [bool; 3],
}

impl RayBox {
    fn new(ray: &Ray) -> Self {
        let inv = ray.d.recip();
        Self {
            o: ray.o.into(),
            inv: inv.into(),
            from_max: [inv.x < 0.0, inv.y < 0.0, inv.z < 0.0],
        }
    }

    /// The rows of `Node::bounds` holding the near and the far plane of
    /// `axis` (min rows 0–2, max rows 3–5).
    #[inline(always)]
    fn rows(&self, axis: usize) -> (usize, usize) {
        let max = self.from_max[axis] as usize;
        (axis + 3 * max, axis + 3 * (1 - max))
    }

    /// Entry distances of the ray into the child boxes (0 inside), and the
    /// children hit before t_max as bits. (A build with AVX2 tests the
    /// boxes with [`RayBox::hits_avx2`] and this only against it.)
    #[cfg_attr(
        all(target_arch = "x86_64", target_feature = "avx2", not(test)),
        allow(dead_code)
    )]
    #[inline(always)]
    fn hits(&self, n: &Node, t_max: f32) -> ([f32; WIDTH], u32) {
        let mut t0 = [0.0f32; WIDTH];
        let mut t1 = [t_max; WIDTH];
        for axis in 0..3 {
            let (near, far) = self.rows(axis);
            let (near, far) = (&n.bounds[near], &n.bounds[far]);
            let (o, inv) = (self.o[axis], self.inv[axis]);
            for i in 0..WIDTH {
                let a = (near[i] - o) * inv;
                let b = (far[i] - o) * inv * ROBUST_FAR;
                t0[i] = if a > t0[i] { a } else { t0[i] };
                t1[i] = if b < t1[i] { b } else { t1[i] };
            }
        }
        let hit = (0..WIDTH).fold(0u32, |m, i| m | ((t0[i] <= t1[i]) as u32) << i);
        (t0, hit)
    }

    /// [`RayBox::hits`] in AVX registers, the same operations in the same
    /// order: max(a, t0) and min(b, t1) return their second operand when the
    /// first is NaN, as the comparisons above do. (In builds with AVX2, as
    /// the default x86-64-v3 build.)
    #[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
    #[target_feature(enable = "avx2")]
    #[inline]
    fn hits_avx2(&self, n: &Node, t_max: f32) -> ([f32; WIDTH], u32) {
        use std::arch::x86_64::*;
        let mut t0 = _mm256_setzero_ps();
        let mut t1 = _mm256_set1_ps(t_max);
        let robust = _mm256_set1_ps(ROBUST_FAR);
        let load = |row: &[f32; WIDTH]| {
            // SAFETY: a row holds eight f32 values.
            unsafe { _mm256_loadu_ps(row.as_ptr()) }
        };
        let [o, inv] = broadcast(self);
        for axis in 0..3 {
            let (near, far) = self.rows(axis);
            let (near, far) = (load(&n.bounds[near]), load(&n.bounds[far]));
            let (o, inv) = (o[axis], inv[axis]);
            let a = _mm256_mul_ps(_mm256_sub_ps(near, o), inv);
            let b = _mm256_mul_ps(_mm256_mul_ps(_mm256_sub_ps(far, o), inv), robust);
            t0 = _mm256_max_ps(a, t0);
            t1 = _mm256_min_ps(b, t1);
        }
        let hit = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(t0, t1)) as u32;
        let mut t = [0.0; WIDTH];
        // SAFETY: t holds eight f32 values.
        unsafe { _mm256_storeu_ps(t.as_mut_ptr(), t0) };
        (t, hit)
    }
}

/// The ray's origin and 1/d, each component in the eight lanes of an AVX
/// register, loaded from `rb` at each use (six `vbroadcastss` from memory,
/// one load each). Written as `asm!` (without `pure`) so that the compiler
/// cannot hoist them out of the traversal loop: hoisted, the six registers
/// are more than the loop has free, so they were stored to the stack for
/// every ray and loaded from there at every node, and the pointers to the
/// scalars would take six general registers (docs/benchmarks.md, "The box
/// test's broadcasts").
#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
#[target_feature(enable = "avx")]
#[inline]
fn broadcast(rb: &RayBox) -> [[std::arch::x86_64::__m256; 3]; 2] {
    let (ox, oy, oz, ix, iy, iz);
    // SAFETY: the function requires AVX, and the asm reads the six f32 of
    // `o` and `inv` behind a reference to the struct that holds them.
    unsafe {
        std::arch::asm!(
            "vbroadcastss {ox}, dword ptr [{p} + {o}]",
            "vbroadcastss {oy}, dword ptr [{p} + {o} + 4]",
            "vbroadcastss {oz}, dword ptr [{p} + {o} + 8]",
            "vbroadcastss {ix}, dword ptr [{p} + {i}]",
            "vbroadcastss {iy}, dword ptr [{p} + {i} + 4]",
            "vbroadcastss {iz}, dword ptr [{p} + {i} + 8]",
            p = in(reg) rb,
            o = const std::mem::offset_of!(RayBox, o),
            i = const std::mem::offset_of!(RayBox, inv),
            ox = out(ymm_reg) ox,
            oy = out(ymm_reg) oy,
            oz = out(ymm_reg) oz,
            ix = out(ymm_reg) ix,
            iy = out(ymm_reg) iy,
            iz = out(ymm_reg) iz,
            options(readonly, nostack, preserves_flags),
        );
    }
    [[ox, oy, oz], [ix, iy, iz]]
}

/// A stack entry: a child slot's target (node index or first primitive)
/// and primitive count (0 for an inner node), packed as index · 16 + count,
/// and its entry distance.
#[derive(Clone, Copy)]
struct Entry {
    target: u32,
    t: f32,
}

/// A fixed traversal stack that is not cleared before use: zeroing its
/// few kilobytes for every ray costs more than a short traversal.
struct Stack<T: Copy> {
    items: [MaybeUninit<T>; STACK],
    len: usize,
}

impl<T: Copy> Stack<T> {
    /// Built in place (an initialized array moved into the struct would be
    /// copied, kilobytes per ray).
    #[inline(always)]
    fn new(first: T) -> Self {
        let mut stack = Self {
            items: [const { MaybeUninit::uninit() }; STACK],
            len: 0,
        };
        stack.push(first);
        stack
    }

    #[inline(always)]
    fn pop(&mut self) -> Option<T> {
        self.len = self.len.checked_sub(1)?;
        // SAFETY: slots below `len` have all been written (by `new` or
        // `push`), and `len` only shrinks here.
        Some(unsafe { self.items[self.len].assume_init() })
    }

    #[inline(always)]
    fn push(&mut self, v: T) {
        self.items[self.len].write(v);
        self.len += 1;
    }
}

/// The test of a node's eight boxes: in AVX registers where the build has
/// AVX2 (the default x86-64-v3 build), else in portable code; the same bits.
#[inline(always)]
fn node_test(rb: &RayBox, n: &Node, t_max: f32) -> ([f32; WIDTH], u32) {
    #[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
    // SAFETY: the build enables AVX2 (the cfg above), so the processor
    // that runs it has AVX2.
    return unsafe { rb.hits_avx2(n, t_max) };
    #[cfg(not(all(target_arch = "x86_64", target_feature = "avx2")))]
    rb.hits(n, t_max)
}

impl Bvh {
    /// The closest hit with 0 < t < t_max (not testing the triangle the ray
    /// leaves, `ray.from`).
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        self.intersect_in(ray, t_max, node_test)
    }

    /// Whether anything lies on the ray with 0 < t < t_max (shadow rays;
    /// not testing the triangle the ray leaves, `ray.from`).
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        self.occluded_in(ray, t_max, node_test)
    }

    /// The closest-hit traversal with `hits` as the node test.
    #[inline(always)]
    fn intersect_in(
        &self,
        ray: &Ray,
        t_max: f32,
        hits: impl Fn(&RayBox, &Node, f32) -> ([f32; WIDTH], u32),
    ) -> Option<Hit> {
        if self.nodes.is_empty() {
            return None;
        }
        let rb = RayBox::new(ray);
        let pre = RayPrecomp::new(ray);
        let mut t_max = t_max;
        let mut closest = None;
        let mut stack = Stack::new(Entry { target: 0, t: 0.0 });
        // The entry visited next: the nearest hit child of the last node
        // visited, else the top of the stack.
        let mut next = stack.pop();
        while let Some(e) = next.take().or_else(|| stack.pop()) {
            if e.t >= t_max {
                continue;
            }
            let (index, count) = ((e.target >> 4) as usize, (e.target & 15) as usize);
            if count > 0 {
                let leaf = &self.primitives[index..index + count];
                leaf_hits(leaf, ray, &pre, t_max, |h| {
                    (t_max, closest) = (h.t, Some(h));
                    true
                });
                continue;
            }
            let node = &self.nodes[index];
            let (t, mut hit) = hits(&rb, node, t_max);
            if hit == 0 {
                continue;
            }
            // Descend into the nearest hit child and push the others
            // unsorted: whichever of them lies beyond the closest hit
            // found by then is skipped when it is popped. The choice is a
            // select, not a branch (the distances are random).
            let entry = |i: usize| Entry {
                target: node.child[i] << 4 | node.count[i],
                t: t[i],
            };
            let mut nearest = hit.trailing_zeros() as usize;
            hit &= hit - 1;
            while hit != 0 {
                let i = hit.trailing_zeros() as usize;
                hit &= hit - 1;
                let nearer = t[i] < t[nearest];
                stack.push(entry(select_unpredictable(nearer, nearest, i)));
                nearest = select_unpredictable(nearer, i, nearest);
            }
            next = Some(entry(nearest));
        }
        closest
    }

    /// The any-hit traversal with `hits` as the node test.
    #[inline(always)]
    fn occluded_in(
        &self,
        ray: &Ray,
        t_max: f32,
        hits: impl Fn(&RayBox, &Node, f32) -> ([f32; WIDTH], u32),
    ) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let rb = RayBox::new(ray);
        let pre = RayPrecomp::new(ray);
        let mut stack = Stack::new(0u32);
        while let Some(index) = stack.pop() {
            let node = &self.nodes[index as usize];
            let (_, mut hit) = hits(&rb, node, t_max);
            while hit != 0 {
                let i = hit.trailing_zeros() as usize;
                hit &= hit - 1;
                let count = node.count[i] as usize;
                if count == 0 {
                    stack.push(node.child[i]);
                    continue;
                }
                let start = node.child[i] as usize;
                let leaf = &self.primitives[start..start + count];
                if leaf_hits(leaf, ray, &pre, t_max, |_| false) {
                    return true;
                }
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::{Primitive, Shape};
    use crate::test_support::Rng;
    use glam::Vec3;

    #[test]
    fn the_node_test_of_the_build_and_the_portable_one_give_the_same_hits() {
        // `intersect` and `occluded` test the boxes in AVX registers in a
        // build with AVX2; the portable test must find the same hits.
        let mut rng = Rng::new(5);
        let prims: Vec<Primitive> = (0..2000)
            .map(|i| {
                let c = rng.vec3(-1.0, 1.0);
                let p = [0; 3].map(|_| c + rng.vec3(-0.1, 0.1));
                Primitive {
                    shape: Shape::Triangle(p.into()),
                    geometry: 0,
                    index: i,
                }
            })
            .collect();
        let bvh = Bvh::build(prims);
        let (mut hits, mut blocked) = (0, 0);
        for k in 0..20_000 {
            // Every fifth ray axis-aligned: zero direction components, infinite
            // reciprocals and NaN slab distances.
            let mut d = rng.unit_vector();
            if k % 5 == 0 {
                d = Vec3::AXES[k / 5 % 3] * d.x.signum();
            }
            let ray = Ray::new(rng.vec3(-1.5, 1.5), d);
            let t_max = rng.range(0.1, 4.0);
            let base = bvh.intersect_in(&ray, t_max, RayBox::hits);
            let wide = bvh.intersect(&ray, t_max);
            assert_eq!(
                base.map(|h| (h.t.to_bits(), h.index)),
                wide.map(|h| (h.t.to_bits(), h.index))
            );
            let occluded = bvh.occluded_in(&ray, t_max, RayBox::hits);
            assert_eq!(occluded, bvh.occluded(&ray, t_max));
            hits += base.is_some() as u32;
            blocked += occluded as u32;
        }
        assert!(
            hits > 2000 && blocked > 2000,
            "{hits} hits, {blocked} blocked"
        );
    }
}
