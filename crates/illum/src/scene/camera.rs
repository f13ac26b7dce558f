//! The pinhole camera.
//!
//! A film point (x, y) in pixels (x to the right, y down, (0, 0) the top-left
//! corner) maps to the direction
//! d = normalize(F + u·R + v·U), u = (2x/W − 1)·tan(fov/2)·W/H,
//! v = (1 − 2y/H)·tan(fov/2),
//! with F the unit vector from eye to look_at, R = normalize(F × up) and
//! U = R × F. `fov` is the vertical field of view.

use glam::{Vec2, Vec3};

use crate::error::{Error, Result};
use crate::geometry::Ray;

/// The largest image side and pixel count the renderers accept.
pub const MAX_SIDE: u32 = 16384;
pub const MAX_PIXELS: u64 = 8192 * 8192;

#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    pub eye: Vec3,
    pub look_at: Vec3,
    pub up: Vec3,
    /// Vertical field of view \[degrees\].
    pub fov_deg: f32,
    pub width: u32,
    pub height: u32,
    forward: Vec3,
    right: Vec3,
    up_ortho: Vec3,
    tan_half: f32,
}

impl Camera {
    /// Checks the parameters and precomputes the frame.
    pub fn new(
        eye: Vec3,
        look_at: Vec3,
        up: Vec3,
        fov_deg: f32,
        width: u32,
        height: u32,
    ) -> Result<Self> {
        check_resolution(width, height).map_err(|m| Error::invalid("camera.resolution", m))?;
        let forward = (look_at - eye)
            .try_normalize()
            .ok_or_else(|| Error::invalid("camera.look_at", "must differ from camera.eye"))?;
        let right = forward.cross(up).try_normalize().ok_or_else(|| {
            Error::invalid(
                "camera.up",
                "must not be zero or parallel to the viewing direction",
            )
        })?;
        if !(fov_deg > 0.0 && fov_deg < 180.0) {
            return Err(Error::invalid("camera.fov", "must be in (0, 180) degrees"));
        }
        Ok(Self {
            eye,
            look_at,
            up,
            fov_deg,
            width,
            height,
            forward,
            right,
            up_ortho: right.cross(forward),
            tan_half: (0.5 * fov_deg.to_radians()).tan(),
        })
    }

    /// The same camera with another resolution.
    pub fn with_resolution(&self, width: u32, height: u32) -> Result<Self> {
        Self::new(self.eye, self.look_at, self.up, self.fov_deg, width, height)
    }

    /// The camera's frame: right R, up U and forward F (unit, orthogonal;
    /// R = F × up), and tan(fov/2). A point p is at film position
    /// x = W/2 · (1 + ((p − eye)·R) / ((p − eye)·F · tan(fov/2) · W/H)),
    /// y = H/2 · (1 − ((p − eye)·U) / ((p − eye)·F · tan(fov/2))).
    pub fn frame(&self) -> (Vec3, Vec3, Vec3, f32) {
        (self.right, self.up_ortho, self.forward, self.tan_half)
    }

    /// The primary ray through film point `film` (pixels).
    #[inline]
    pub fn ray(&self, film: Vec2) -> Ray {
        let aspect = self.width as f32 / self.height as f32;
        let u = (2.0 * film.x / self.width as f32 - 1.0) * self.tan_half * aspect;
        let v = (1.0 - 2.0 * film.y / self.height as f32) * self.tan_half;
        let d = (self.forward + u * self.right + v * self.up_ortho).normalize();
        Ray::new(self.eye, d)
    }
}

/// Rejects empty and absurdly large images; the error is a message.
pub fn check_resolution(width: u32, height: u32) -> Result<(), String> {
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
        return Err(format!(
            "{width}x{height}: each side must be in 1..={MAX_SIDE}"
        ));
    }
    if width as u64 * height as u64 > MAX_PIXELS {
        return Err(format!("{width}x{height}: at most {MAX_PIXELS} pixels"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_ray_points_at_look_at() {
        let eye = Vec3::new(278.0, 273.0, -800.0);
        let look_at = Vec3::new(300.0, 250.0, 0.0);
        for (w, h) in [(65, 65), (64, 48), (1, 1)] {
            let cam = Camera::new(eye, look_at, Vec3::Y, 39.3077, w, h).unwrap();
            let r = cam.ray(Vec2::new(w as f32 / 2.0, h as f32 / 2.0));
            assert_eq!(r.o, eye);
            assert!((r.d - (look_at - eye).normalize()).length() < 1e-6);
        }
    }

    #[test]
    fn image_edges_span_the_field_of_view() {
        // Looking down −z with a 90° vertical fov: the top edge centre is 45° up.
        let cam = Camera::new(Vec3::ZERO, -Vec3::Z, Vec3::Y, 90.0, 200, 100).unwrap();
        let top = cam.ray(Vec2::new(100.0, 0.0)).d;
        assert!((top - Vec3::new(0.0, 1.0, -1.0).normalize()).length() < 1e-6);
        // The right edge: u = tan 45° · 2 = 2, so d ∝ (2, 0, −1).
        let right = cam.ray(Vec2::new(200.0, 50.0)).d;
        assert!((right - Vec3::new(2.0, 0.0, -1.0).normalize()).length() < 1e-6);
        // Looking along +z with y up, +x is on the left (as in the Cornell box).
        let cam = Camera::new(Vec3::ZERO, Vec3::Z, Vec3::Y, 40.0, 10, 10).unwrap();
        assert!(cam.ray(Vec2::new(0.0, 5.0)).d.x > 0.0);
    }

    #[test]
    fn bad_parameters_are_rejected() {
        assert!(Camera::new(Vec3::ZERO, Vec3::ZERO, Vec3::Y, 40.0, 8, 8).is_err());
        assert!(Camera::new(Vec3::ZERO, Vec3::Y, Vec3::Y, 40.0, 8, 8).is_err());
        assert!(Camera::new(Vec3::ZERO, Vec3::Z, Vec3::Y, 180.0, 8, 8).is_err());
        assert!(Camera::new(Vec3::ZERO, Vec3::Z, Vec3::Y, 40.0, 0, 8).is_err());
        assert!(Camera::new(Vec3::ZERO, Vec3::Z, Vec3::Y, 40.0, 100_000, 8).is_err());
        assert!(Camera::new(Vec3::ZERO, Vec3::Z, Vec3::Y, 40.0, 16384, 16384).is_err());
    }
}
