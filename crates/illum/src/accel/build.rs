//! Top-down construction with the binned surface area heuristic (Wald,
//! "On fast Construction of SAH-based Bounding Volume Hierarchies", 2007).
//!
//! At each node the primitive centroids are binned along each axis; the split
//! minimising C = C_trav + C_isect (N_L A_L + N_R A_R) / A is taken unless a
//! leaf is cheaper. Subtrees above a size are built in parallel.

use glam::Vec3;

use super::{Bvh, Node, Primitive, WIDTH};
use crate::geometry::Bounds3;

const BINS: usize = 16;
const TRAVERSAL_COST: f32 = 1.0;
const INTERSECTION_COST: f32 = 1.0;
const MAX_LEAF: usize = 8;
/// Nodes this deep are split at the median, so that the tree stays shallow
/// enough for the traversal stack ([`super::traverse::STACK`]).
const MAX_SAH_DEPTH: usize = 48;
const PARALLEL_THRESHOLD: usize = 16 * 1024;

#[derive(Clone, Copy)]
struct Item {
    bounds: Bounds3,
    centroid: Vec3,
    index: u32,
}

enum BuildNode {
    Leaf {
        bounds: Bounds3,
        start: usize,
        count: usize,
    },
    Interior {
        bounds: Bounds3,
        children: Box<[BuildNode; 2]>,
    },
}

impl Bvh {
    /// Builds the hierarchy over `primitives` (in parallel on the current
    /// rayon pool; the result does not depend on the number of threads).
    ///
    /// At most 2²⁸ primitives (traversal packs a primitive index and a leaf
    /// size into 32 bits); more would not fit in memory anyway.
    pub fn build(primitives: Vec<Primitive>) -> Self {
        if primitives.is_empty() {
            return Self::default();
        }
        assert!(
            primitives.len() < 1 << 28,
            "too many primitives for one BVH"
        );
        let mut items: Vec<Item> = primitives
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let bounds = p.bounds();
                Item {
                    bounds,
                    centroid: bounds.centroid(),
                    index: i as u32,
                }
            })
            .collect();
        let root = build_node(&mut items, 0, 0);
        let mut nodes = Vec::with_capacity(2 * primitives.len() / MAX_LEAF.max(2) + 1);
        flatten(&root, &mut nodes);
        let primitives = items
            .iter()
            .map(|it| primitives[it.index as usize])
            .collect();
        Self { nodes, primitives }
    }
}

fn build_node(items: &mut [Item], start: usize, depth: usize) -> BuildNode {
    let bounds = items
        .iter()
        .fold(Bounds3::EMPTY, |b, it| b.union(it.bounds));
    let count = items.len();
    let leaf = BuildNode::Leaf {
        bounds,
        start,
        count,
    };
    if count == 1 {
        return leaf;
    }
    let centroids = items
        .iter()
        .fold(Bounds3::EMPTY, |b, it| b.union_point(it.centroid));
    let split = if depth < MAX_SAH_DEPTH {
        sah_split(items, &bounds, &centroids)
    } else {
        None
    };
    let mid = match split {
        Some((axis, cost, position)) => {
            if count <= MAX_LEAF && cost >= INTERSECTION_COST * count as f32 {
                return leaf;
            }
            let (lo, scale) = bin_mapping(&centroids, axis);
            partition(items, |it| bin_of(it.centroid[axis], lo, scale) < position)
        }
        None if count <= MAX_LEAF => return leaf,
        None => {
            // No useful SAH split (coincident centroids, or too deep): halve.
            let axis = centroids.max_axis();
            let mid = count / 2;
            items.select_nth_unstable_by(mid, |a, b| a.centroid[axis].total_cmp(&b.centroid[axis]));
            mid
        }
    };
    let (left, right) = items.split_at_mut(mid);
    let (l, r) = if count > PARALLEL_THRESHOLD {
        rayon::join(
            || build_node(left, start, depth + 1),
            || build_node(right, start + mid, depth + 1),
        )
    } else {
        (
            build_node(left, start, depth + 1),
            build_node(right, start + mid, depth + 1),
        )
    };
    BuildNode::Interior {
        bounds,
        children: Box::new([l, r]),
    }
}

/// The bin index mapping along `axis`: bin = (c − lo) · scale.
fn bin_mapping(centroids: &Bounds3, axis: usize) -> (f32, f32) {
    let lo = centroids.min[axis];
    let extent = centroids.max[axis] - lo;
    (lo, BINS as f32 * (1.0 - 1e-6) / extent)
}

#[inline]
fn bin_of(c: f32, lo: f32, scale: f32) -> usize {
    (((c - lo) * scale) as usize).min(BINS - 1)
}

/// The best (axis, SAH cost, first bin of the right side), if any axis has
/// centroids spread out.
fn sah_split(items: &[Item], bounds: &Bounds3, centroids: &Bounds3) -> Option<(usize, f32, usize)> {
    let area = bounds.surface_area();
    let mut best: Option<(usize, f32, usize)> = None;
    for axis in 0..3 {
        let extent = centroids.max[axis] - centroids.min[axis];
        if extent <= 0.0 || !extent.is_finite() {
            continue;
        }
        let (lo, scale) = bin_mapping(centroids, axis);
        let mut counts = [0usize; BINS];
        let mut boxes = [Bounds3::EMPTY; BINS];
        for it in items {
            let b = bin_of(it.centroid[axis], lo, scale);
            counts[b] += 1;
            boxes[b] = boxes[b].union(it.bounds);
        }
        // Sweep from the right: suffix areas and counts.
        let mut right_area = [0.0f32; BINS];
        let mut right_count = [0usize; BINS];
        let (mut acc, mut n) = (Bounds3::EMPTY, 0);
        for b in (1..BINS).rev() {
            acc = acc.union(boxes[b]);
            n += counts[b];
            right_area[b] = acc.surface_area();
            right_count[b] = n;
        }
        let (mut acc, mut n) = (Bounds3::EMPTY, 0);
        for split in 1..BINS {
            acc = acc.union(boxes[split - 1]);
            n += counts[split - 1];
            if n == 0 || right_count[split] == 0 {
                continue;
            }
            let cost = TRAVERSAL_COST
                + INTERSECTION_COST
                    * (n as f32 * acc.surface_area()
                        + right_count[split] as f32 * right_area[split])
                    / area;
            if best.is_none_or(|(_, c, _)| cost < c) {
                best = Some((axis, cost, split));
            }
        }
    }
    best
}

/// Moves the items for which `left` holds to the front; returns their number.
fn partition(items: &mut [Item], left: impl Fn(&Item) -> bool) -> usize {
    let mut mid = 0;
    for i in 0..items.len() {
        if left(&items[i]) {
            items.swap(i, mid);
            mid += 1;
        }
    }
    mid
}

impl BuildNode {
    fn bounds(&self) -> &Bounds3 {
        match self {
            BuildNode::Leaf { bounds, .. } | BuildNode::Interior { bounds, .. } => bounds,
        }
    }
}

/// Up to [`WIDTH`] descendants that replace an interior node: its children,
/// with the interior one of largest surface area opened up while there is
/// room (the usual collapse of a binary tree into a wide one).
fn gather(node: &BuildNode) -> Vec<&BuildNode> {
    let BuildNode::Interior { children, .. } = node else {
        return vec![node];
    };
    let mut out: Vec<&BuildNode> = vec![&children[0], &children[1]];
    while out.len() < WIDTH {
        let widest = out
            .iter()
            .enumerate()
            .filter(|(_, n)| matches!(n, BuildNode::Interior { .. }))
            .max_by(|a, b| {
                a.1.bounds()
                    .surface_area()
                    .total_cmp(&b.1.bounds().surface_area())
            })
            .map(|(i, _)| i);
        let Some(i) = widest else { break };
        let BuildNode::Interior { children, .. } = out[i] else {
            unreachable!()
        };
        out[i] = &children[0];
        out.insert(i + 1, &children[1]);
    }
    out
}

/// Appends the wide node for `node` (and its subtree) to `nodes`;
/// returns its index.
fn flatten(node: &BuildNode, nodes: &mut Vec<Node>) -> usize {
    let at = nodes.len();
    let empty = Bounds3::EMPTY;
    nodes.push(Node {
        bounds: [
            [empty.min.x; WIDTH],
            [empty.min.y; WIDTH],
            [empty.min.z; WIDTH],
            [empty.max.x; WIDTH],
            [empty.max.y; WIDTH],
            [empty.max.z; WIDTH],
        ],
        child: [0; WIDTH],
        count: [0; WIDTH],
    });
    for (slot, child) in gather(node).into_iter().enumerate() {
        let b = *child.bounds();
        let (index, count) = match child {
            BuildNode::Leaf { start, count, .. } => (*start as u32, *count as u32),
            BuildNode::Interior { .. } => (flatten(child, nodes) as u32, 0),
        };
        let n = &mut nodes[at];
        for (axis, v) in [b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z]
            .into_iter()
            .enumerate()
        {
            n.bounds[axis][slot] = v;
        }
        n.child[slot] = index;
        n.count[slot] = count;
    }
    at
}
