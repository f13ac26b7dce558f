use glam::Vec3;

use super::{Bounds3, Frame, Ray, unit_circle};

/// A flat disk: the points x with (x − c)·n = 0 and |x − c| ≤ r. Its front
/// side is the one its unit normal n points to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    pub center: Vec3,
    /// Unit normal.
    pub normal: Vec3,
    pub radius: f32,
}

impl Disk {
    /// The t in (0, t_max) where the ray meets the disk: the plane's
    /// t = (c − o)·n / (d·n), kept when the hit point lies within r of c.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<f32> {
        let denom = ray.d.dot(self.normal);
        if denom == 0.0 {
            return None;
        }
        let t = (self.center - ray.o).dot(self.normal) / denom;
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        let r2 = (ray.at(t) - self.center).length_squared();
        (r2 <= self.radius * self.radius).then_some(t)
    }

    /// A = π r².
    pub fn area(&self) -> f32 {
        std::f32::consts::PI * self.radius * self.radius
    }

    /// The point at polar coordinates (ρ, φ = 2π · `turn`) in the disk's
    /// own frame.
    pub fn point(&self, rho: f32, turn: f32) -> Vec3 {
        let frame = Frame::from_normal(self.normal);
        let (c, s) = unit_circle(turn);
        self.center + frame.to_world(Vec3::new(rho * c, rho * s, 0.0))
    }

    /// The tight box: the disk extends r·√(1 − n_i²) along axis i.
    pub fn bounds(&self) -> Bounds3 {
        let n2 = self.normal * self.normal;
        let e = self.radius * (Vec3::ONE - n2).max(Vec3::ZERO).sqrt();
        Bounds3 {
            min: self.center - e,
            max: self.center + e,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rays_hit_inside_the_rim_only() {
        let d = Disk {
            center: Vec3::new(0.0, 0.0, -2.0),
            normal: Vec3::Z,
            radius: 1.0,
        };
        let down = |x: f32| Ray::new(Vec3::new(x, 0.0, 0.0), -Vec3::Z);
        assert_eq!(d.intersect(&down(0.5), f32::INFINITY), Some(2.0));
        assert_eq!(d.intersect(&down(1.01), f32::INFINITY), None);
        assert_eq!(d.intersect(&down(0.5), 1.5), None, "beyond t_max");
        let parallel = Ray::new(Vec3::new(0.0, 0.0, -2.0), Vec3::X);
        assert_eq!(d.intersect(&parallel, f32::INFINITY), None);
    }

    #[test]
    fn the_box_is_tight_and_points_lie_on_the_disk() {
        let n = Vec3::new(1.0, 1.0, 0.0).normalize();
        let d = Disk {
            center: Vec3::new(1.0, 2.0, 3.0),
            normal: n,
            radius: 2.0,
        };
        let b = d.bounds();
        let e = 2.0 * (0.5f32).sqrt();
        assert!(
            (b.max - Vec3::new(1.0 + e, 2.0 + e, 5.0))
                .abs()
                .max_element()
                < 1e-5
        );
        for k in 0..16 {
            let p = d.point(2.0, k as f32 / 16.0);
            assert!((p - d.center).dot(n).abs() < 1e-5);
            assert!(((p - d.center).length() - 2.0).abs() < 1e-5);
            assert!(b.min.cmple(p + 1e-5).all() && b.max.cmpge(p - 1e-5).all());
        }
    }
}
