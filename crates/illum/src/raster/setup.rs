//! Triangle setup: world → clip space with the scene's pinhole camera,
//! clipping against the near plane and a guard band, and the viewport
//! transform to fixed-point screen coordinates (8 sub-pixel bits).
//!
//! Clip coordinates of a point p, with the camera's frame R, U, F and
//! t = tan(fov/2): x_c = (p − e)·R / (t · W/H), y_c = (p − e)·U / t,
//! w = (p − e)·F. Screen: x = W/2 (1 + x_c/w), y = H/2 (1 − y_c/w), y down.
//! A triangle crossing w = near or leaving the guard band |x_c|, |y_c| ≤ G w
//! is clipped (Sutherland–Hodgman) into a polygon whose vertices carry
//! their barycentric weights in the original triangle, then fanned.

use glam::{Vec3, Vec4};
use rayon::prelude::*;

use crate::scene::Camera;

/// Sub-pixel precision: screen coordinates are multiples of 1/256 pixel.
pub const SUBPIXEL: i64 = 256;

/// The guard band: clip coordinates beyond ±G·w are clipped away, which
/// keeps fixed-point screen coordinates below 2^28 for any image size.
const GUARD: f32 = 32.0;

/// The camera as a projection.
#[derive(Clone, Copy, Debug)]
pub struct Projection {
    eye: Vec3,
    sx: Vec3,
    sy: Vec3,
    forward: Vec3,
    pub width: u32,
    pub height: u32,
    /// The near plane's distance along F.
    pub near: f32,
}

impl Projection {
    pub fn new(camera: &Camera, near: f32) -> Self {
        let (right, up, forward, tan_half) = camera.frame();
        let aspect = camera.width as f32 / camera.height as f32;
        Self {
            eye: camera.eye,
            sx: right / (tan_half * aspect),
            sy: up / tan_half,
            forward,
            width: camera.width,
            height: camera.height,
            near,
        }
    }

    /// (x_c, y_c, w) of a world point, in a Vec4 with 0 last.
    #[inline(always)]
    pub fn clip(&self, p: Vec3) -> Vec4 {
        let d = p - self.eye;
        Vec4::new(d.dot(self.sx), d.dot(self.sy), d.dot(self.forward), 0.0)
    }
}

/// A vertex after the vertex stage: its fixed-point screen position and
/// 1/w where it lies inside the near plane and the guard band, and which of
/// those planes it is outside of (bit k: plane k of `PLANES`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ScreenVertex {
    pub x: i32,
    pub y: i32,
    pub inv_w: f32,
    pub outcode: u32,
}

/// The clipping planes as signed distances (≥ 0 inside): w = near, then
/// x_c = ±G w, y_c = ±G w.
const PLANES: [fn(Vec4, f32) -> f32; 5] = [
    |c, near| c.z - near,
    |c, _| GUARD * c.z - c.x,
    |c, _| GUARD * c.z + c.x,
    |c, _| GUARD * c.z - c.y,
    |c, _| GUARD * c.z + c.y,
];

/// Rounds to the nearest integer, halves away from zero, without a libm call.
#[inline]
fn round(v: f32) -> i32 {
    (v + 0.5f32.copysign(v)) as i32
}

impl Projection {
    /// The vertex stage for clip-space point `c`: without branches (the
    /// point is projected whatever its outcode, and what a point outside
    /// gives is not kept), so that [`Projection::vertices`] goes eight
    /// points at a time.
    #[inline(always)]
    pub fn vertex(&self, c: Vec4) -> ScreenVertex {
        let mut outcode = 0;
        for (k, plane) in PLANES.iter().enumerate() {
            outcode |= ((plane(c, self.near) < 0.0) as u32) << k;
        }
        let s = self.project(c);
        let inside = outcode == 0;
        ScreenVertex {
            x: if inside { s.x } else { 0 },
            y: if inside { s.y } else { 0 },
            inv_w: if inside { s.inv_w } else { 0.0 },
            outcode,
        }
    }

    /// [`Projection::vertex`] of every world point of `positions` (its
    /// clip coordinates), into `out`, in parallel chunks.
    pub fn vertices(&self, positions: &[Vec3], out: &mut Vec<ScreenVertex>) {
        // Every element is written below: resized, not cleared.
        out.resize(positions.len(), ScreenVertex::default());
        const CHUNK: usize = 8192;
        out.par_chunks_mut(CHUNK)
            .zip(positions.par_chunks(CHUNK))
            .for_each(|(out, positions)| self.vertices_in(positions, out));
    }

    /// One chunk of [`Projection::vertices`].
    #[inline(always)]
    fn vertices_in(&self, positions: &[Vec3], out: &mut [ScreenVertex]) {
        for (p, v) in positions.iter().zip(out) {
            *v = self.vertex(self.clip(*p));
        }
    }

    /// The fixed-point screen position and 1/w of a clip-space point with w > 0.
    #[inline(always)]
    fn project(&self, c: Vec4) -> ScreenVertex {
        let inv_w = 1.0 / c.z;
        let x = 0.5 * self.width as f32 * (1.0 + c.x * inv_w);
        let y = 0.5 * self.height as f32 * (1.0 - c.y * inv_w);
        ScreenVertex {
            x: round(x * SUBPIXEL as f32),
            y: round(y * SUBPIXEL as f32),
            inv_w,
            outcode: 0,
        }
    }
}

/// Where a screen triangle's barycentrics map to the scene triangle's.
pub const IDENTITY: u32 = u32::MAX;
/// The identity with vertices 1 and 2 exchanged.
pub const SWAPPED: u32 = u32::MAX - 1;

/// A triangle in screen space, ready to rasterize.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenTriangle {
    /// Fixed-point vertex positions, ordered so that the signed area
    /// (x1 − x0)(y2 − y0) − (y1 − y0)(x2 − x0) is positive.
    pub x: [i32; 3],
    pub y: [i32; 3],
    /// 1/w of each vertex (perspective-correct interpolation, depth).
    pub inv_w: [f32; 3],
    /// The scene triangle it draws.
    pub triangle: u32,
    /// [`IDENTITY`], [`SWAPPED`], or the index in the clipped-weights table
    /// of the barycentric weights in the scene triangle of each vertex.
    pub weights: u32,
}

impl ScreenTriangle {
    /// The edge functions E_k(p) = a p_x + b p_y + c, as (a, b, c), of the
    /// edges opposite vertex k (from vertex k+1 to k+2): E(p) = (b_x −
    /// a_x)(p_y − a_y) − (b_y − a_y)(p_x − a_x), positive inside, exact in
    /// the fixed-point coordinates.
    #[inline]
    pub fn edges(&self) -> [[i64; 3]; 3] {
        let (x, y) = (self.x.map(|v| v as i64), self.y.map(|v| v as i64));
        [0, 1, 2].map(|k| {
            let (a, b) = ((k + 1) % 3, (k + 2) % 3);
            let (dx, dy) = (x[b] - x[a], y[b] - y[a]);
            [-dy, dx, dy * x[a] - dx * y[a]]
        })
    }
}

/// Sets up scene triangle `triangle` from its vertices `v` (clip space `c`),
/// pushing zero, one or (clipped) several screen triangles to `out` and the
/// weights of clipped ones to `table`. `cull` drops triangles facing away
/// from the camera (clockwise on screen).
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn setup(
    proj: &Projection,
    v: [ScreenVertex; 3],
    c: impl Fn() -> [Vec4; 3],
    triangle: u32,
    cull: bool,
    out: &mut Vec<ScreenTriangle>,
    table: &mut Vec<[Vec3; 3]>,
) {
    if v[0].outcode & v[1].outcode & v[2].outcode != 0 {
        return; // all three outside one plane
    }
    if v[0].outcode | v[1].outcode | v[2].outcode == 0 {
        emit(v, None, triangle, cull, out, table);
        return;
    }
    // Sutherland–Hodgman against the planes a vertex violates.
    let identity = [Vec3::X, Vec3::Y, Vec3::Z];
    let mut poly: Vec<(Vec4, Vec3)> = c().into_iter().zip(identity).collect();
    let near = proj.near;
    for p in &PLANES {
        if poly.iter().all(|&(v, _)| p(v, near) >= 0.0) {
            continue;
        }
        let mut next = Vec::with_capacity(poly.len() + 1);
        for k in 0..poly.len() {
            let (a, wa) = poly[k];
            let (b, wb) = poly[(k + 1) % poly.len()];
            let (da, db) = (p(a, near), p(b, near));
            if da >= 0.0 {
                next.push((a, wa));
            }
            if (da >= 0.0) != (db >= 0.0) {
                let t = da / (da - db);
                next.push((a + t * (b - a), wa + t * (wb - wa)));
            }
        }
        poly = next;
        if poly.len() < 3 {
            return;
        }
    }
    for k in 1..poly.len() - 1 {
        let corners = [poly[0], poly[k], poly[k + 1]];
        // Inside every plane now, up to rounding.
        let sv = corners.map(|(c, _)| proj.project(Vec4::new(c.x, c.y, c.z.max(near), 0.0)));
        emit(
            sv,
            Some(corners.map(|(_, w)| w)),
            triangle,
            cull,
            out,
            table,
        );
    }
}

#[inline(always)]
fn emit(
    v: [ScreenVertex; 3],
    weights: Option<[Vec3; 3]>,
    triangle: u32,
    cull: bool,
    out: &mut Vec<ScreenTriangle>,
    table: &mut Vec<[Vec3; 3]>,
) {
    let (x, y) = (v.map(|p| p.x), v.map(|p| p.y));
    let area =
        (x[1] - x[0]) as i64 * (y[2] - y[0]) as i64 - (y[1] - y[0]) as i64 * (x[2] - x[0]) as i64;
    // Counter-clockwise in the world as seen by the camera is clockwise on
    // the y-down screen: negative area faces the camera.
    if area == 0 || (cull && area > 0) {
        return;
    }
    let swap = area < 0;
    let order = if swap { [0, 2, 1] } else { [0, 1, 2] };
    let weights = match weights {
        None if swap => SWAPPED,
        None => IDENTITY,
        Some(w) => {
            table.push(order.map(|k| w[k]));
            table.len() as u32 - 1
        }
    };
    out.push(ScreenTriangle {
        x: order.map(|k| x[k]),
        y: order.map(|k| y[k]),
        inv_w: order.map(|k| v[k].inv_w),
        triangle,
        weights,
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> Camera {
        Camera::new(Vec3::ZERO, -Vec3::Z, Vec3::Y, 90.0, 64, 64).unwrap()
    }

    #[test]
    fn points_project_where_the_camera_ray_goes() {
        let cam = camera();
        let proj = Projection::new(&cam, 0.01);
        for film in [glam::Vec2::new(3.5, 60.25), glam::Vec2::new(40.0, 10.0)] {
            let p = cam.ray(film).at(7.0);
            let v = proj.vertex(proj.clip(p));
            let (x, y) = (v.x, v.y);
            assert!((x as f32 / 256.0 - film.x).abs() < 1e-2, "{x} vs {film}");
            assert!((y as f32 / 256.0 - film.y).abs() < 1e-2, "{y} vs {film}");
        }
    }

    #[test]
    fn a_triangle_through_the_near_plane_keeps_its_visible_part() {
        let proj = Projection::new(&camera(), 0.1);
        // One vertex behind the camera.
        let tri = [
            Vec3::new(-1.0, -1.0, -2.0),
            Vec3::new(1.0, -1.0, -2.0),
            Vec3::new(0.0, -1.0, 2.0),
        ];
        let (mut out, mut table) = (Vec::new(), Vec::new());
        let clip = tri.map(|p| proj.clip(p));
        setup(
            &proj,
            clip.map(|c| proj.vertex(c)),
            || clip,
            7,
            false,
            &mut out,
            &mut table,
        );
        assert_eq!(out.len(), 2, "a quad after clipping, two triangles");
        for t in &out {
            assert_eq!(t.triangle, 7);
            for (inv_w, w) in t.inv_w.iter().zip(table[t.weights as usize]) {
                // Every vertex is in front of the near plane, and its
                // weights reproduce its position on the original triangle.
                assert!(1.0 / inv_w >= 0.1 - 1e-5);
                assert!((w.x + w.y + w.z - 1.0).abs() < 1e-5);
                let p = w.x * tri[0] + w.y * tri[1] + w.z * tri[2];
                assert!(p.z <= -0.1 + 1e-4, "{p}");
            }
        }
        // Entirely behind: nothing.
        out.clear();
        let behind = tri.map(|p| proj.clip(Vec3::new(p.x, p.y, 5.0)));
        setup(
            &proj,
            behind.map(|c| proj.vertex(c)),
            || behind,
            0,
            false,
            &mut out,
            &mut table,
        );
        assert!(out.is_empty());
    }
}
