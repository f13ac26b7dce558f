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
    #[inline]
    pub fn clip(&self, p: Vec3) -> Vec4 {
        let d = p - self.eye;
        Vec4::new(d.dot(self.sx), d.dot(self.sy), d.dot(self.forward), 0.0)
    }

    /// Fixed-point screen position of a clip-space point with w > 0.
    #[inline]
    fn screen(&self, c: Vec4) -> (i32, i32) {
        let inv = 1.0 / c.z;
        let x = 0.5 * self.width as f32 * (1.0 + c.x * inv);
        let y = 0.5 * self.height as f32 * (1.0 - c.y * inv);
        (
            (x * SUBPIXEL as f32).round() as i32,
            (y * SUBPIXEL as f32).round() as i32,
        )
    }
}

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
    /// Barycentric weights in the scene triangle of each of the three
    /// vertices (rows): the identity, permuted, unless clipped.
    pub weights: [Vec3; 3],
}

/// Sets up scene triangle `triangle` with clip-space vertices `c`, pushing
/// zero, one or (clipped) several screen triangles. `cull` drops triangles
/// facing away from the camera (clockwise on screen).
pub fn setup(
    proj: &Projection,
    c: [Vec4; 3],
    triangle: u32,
    cull: bool,
    out: &mut Vec<ScreenTriangle>,
) {
    let g = GUARD;
    let planes: [fn(Vec4, f32, f32) -> f32; 5] = [
        |c, near, _| c.z - near,
        |c, _, g| g * c.z - c.x,
        |c, _, g| g * c.z + c.x,
        |c, _, g| g * c.z - c.y,
        |c, _, g| g * c.z + c.y,
    ];
    let near = proj.near;
    let outside = |p: &fn(Vec4, f32, f32) -> f32, v: Vec4| p(v, near, g) < 0.0;
    // Trivially rejected: all three vertices outside one plane.
    if planes.iter().any(|p| c.iter().all(|&v| outside(p, v))) {
        return;
    }
    let identity = [Vec3::X, Vec3::Y, Vec3::Z];
    if !planes.iter().any(|p| c.iter().any(|&v| outside(p, v))) {
        emit(proj, c, identity, triangle, cull, out);
        return;
    }
    // Sutherland–Hodgman against the planes a vertex violates.
    let mut poly: Vec<(Vec4, Vec3)> = c.iter().copied().zip(identity).collect();
    for p in &planes {
        if poly.iter().all(|&(v, _)| !outside(p, v)) {
            continue;
        }
        let mut next = Vec::with_capacity(poly.len() + 1);
        for k in 0..poly.len() {
            let (a, wa) = poly[k];
            let (b, wb) = poly[(k + 1) % poly.len()];
            let (da, db) = (p(a, near, g), p(b, near, g));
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
        let (v, w): (Vec<Vec4>, Vec<Vec3>) = [poly[0], poly[k], poly[k + 1]].into_iter().unzip();
        emit(
            proj,
            [v[0], v[1], v[2]],
            [w[0], w[1], w[2]],
            triangle,
            cull,
            out,
        );
    }
}

fn emit(
    proj: &Projection,
    c: [Vec4; 3],
    mut weights: [Vec3; 3],
    triangle: u32,
    cull: bool,
    out: &mut Vec<ScreenTriangle>,
) {
    let s = c.map(|v| proj.screen(v));
    let mut x = s.map(|p| p.0);
    let mut y = s.map(|p| p.1);
    let mut inv_w = c.map(|v| 1.0 / v.z);
    let area =
        (x[1] - x[0]) as i64 * (y[2] - y[0]) as i64 - (y[1] - y[0]) as i64 * (x[2] - x[0]) as i64;
    // Counter-clockwise in the world as seen by the camera is clockwise on
    // the y-down screen: negative area faces the camera.
    if area == 0 || (cull && area > 0) {
        return;
    }
    if area < 0 {
        x.swap(1, 2);
        y.swap(1, 2);
        inv_w.swap(1, 2);
        weights.swap(1, 2);
    }
    out.push(ScreenTriangle {
        x,
        y,
        inv_w,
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
            let (x, y) = proj.screen(proj.clip(p));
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
        let mut out = Vec::new();
        setup(&proj, tri.map(|p| proj.clip(p)), 7, false, &mut out);
        assert_eq!(out.len(), 2, "a quad after clipping, two triangles");
        for t in &out {
            assert_eq!(t.triangle, 7);
            for k in 0..3 {
                // Every vertex is in front of the near plane, and its
                // weights reproduce its position on the original triangle.
                assert!(1.0 / t.inv_w[k] >= 0.1 - 1e-5);
                let w = t.weights[k];
                assert!((w.x + w.y + w.z - 1.0).abs() < 1e-5);
                let p = w.x * tri[0] + w.y * tri[1] + w.z * tri[2];
                assert!(p.z <= -0.1 + 1e-4, "{p}");
            }
        }
        // Entirely behind: nothing.
        out.clear();
        let behind = tri.map(|p| Vec3::new(p.x, p.y, 5.0));
        setup(&proj, behind.map(|p| proj.clip(p)), 0, false, &mut out);
        assert!(out.is_empty());
    }
}
