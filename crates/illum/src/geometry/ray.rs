use glam::Vec3;

/// A triangle of the scene, by its shape and its index in it: the one a
/// ray leaves, which the ray cannot hit again. A ray that leaves a plane
/// from a point offset to the side it goes to (`offset_ray_origin`) never
/// comes back to it, so a traversal skips that triangle rather than test
/// it and reject the hit at t ≈ 0: the same answer, less work.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TriangleRef {
    pub geometry: u32,
    pub index: u32,
}

impl TriangleRef {
    /// No triangle (a camera ray, or a ray leaving a curved surface, which
    /// it may meet again).
    pub const NONE: Self = Self {
        geometry: u32::MAX,
        index: u32::MAX,
    };
}

impl Default for TriangleRef {
    fn default() -> Self {
        Self::NONE
    }
}

/// A ray x(t) = o + t·d for t ≥ 0. `d` need not be normalized: shadow rays
/// use d = (target − origin) and t ∈ (0, 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Origin o.
    pub o: Vec3,
    /// Direction d.
    pub d: Vec3,
    /// The triangle the ray leaves, which traversals do not test
    /// (`TriangleRef::NONE`: every primitive is tested).
    pub from: TriangleRef,
}

impl Ray {
    pub fn new(o: Vec3, d: Vec3) -> Self {
        Self::leaving(o, d, TriangleRef::NONE)
    }

    /// A ray that leaves triangle `from` (from an origin offset off its
    /// plane).
    pub fn leaving(o: Vec3, d: Vec3, from: TriangleRef) -> Self {
        Self { o, d, from }
    }

    /// The point o + t·d.
    pub fn at(&self, t: f32) -> Vec3 {
        self.o + t * self.d
    }
}
