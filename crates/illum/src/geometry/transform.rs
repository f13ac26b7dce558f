use glam::{Mat3, Mat4, Vec3};

/// The smallest |det M| of a transform: its inverse stays well within f32.
pub const DET_MIN: f32 = 1e-15;

/// An affine transform M = T · R · S (scale first, then rotate, then
/// translate), with its inverse and the normal matrix (M⁻¹)ᵀ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    pub m: Mat4,
    normal: Mat3,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Transform {
    pub const IDENTITY: Self = Self {
        m: Mat4::IDENTITY,
        normal: Mat3::IDENTITY,
    };

    /// The matrix, if invertible: |det M| at least [`DET_MIN`] and finite.
    pub fn from_matrix(m: Mat4) -> Option<Self> {
        let det = m.determinant();
        if !det.is_finite() || det.abs() < DET_MIN {
            return None;
        }
        let normal = Mat3::from_mat4(m).inverse().transpose();
        Some(Self { m, normal })
    }

    /// T · R · S with `rotate_deg` the rotation angles about x, then y, then z
    /// (in degrees, right-handed), and `scale` per axis.
    pub fn from_trs(translate: Vec3, rotate_deg: Vec3, scale: Vec3) -> Option<Self> {
        let r = Mat4::from_rotation_z(rotate_deg.z.to_radians())
            * Mat4::from_rotation_y(rotate_deg.y.to_radians())
            * Mat4::from_rotation_x(rotate_deg.x.to_radians());
        Self::from_matrix(Mat4::from_translation(translate) * r * Mat4::from_scale(scale))
    }

    pub fn point(&self, p: Vec3) -> Vec3 {
        self.m.transform_point3(p)
    }

    pub fn vector(&self, v: Vec3) -> Vec3 {
        self.m.transform_vector3(v)
    }

    /// A normal transforms with (M⁻¹)ᵀ; the result is normalized.
    pub fn normal(&self, n: Vec3) -> Vec3 {
        (self.normal * n).normalize()
    }

    /// The scale factor if M scales all directions equally (a similarity
    /// transform), which is what a sphere needs to stay a sphere.
    pub fn uniform_scale(&self) -> Option<f32> {
        let a = Mat3::from_mat4(self.m);
        let (sx, sy, sz) = (a.x_axis.length(), a.y_axis.length(), a.z_axis.length());
        let orthogonal = a.x_axis.dot(a.y_axis).abs() <= 1e-5 * sx * sy
            && a.y_axis.dot(a.z_axis).abs() <= 1e-5 * sy * sz
            && a.x_axis.dot(a.z_axis).abs() <= 1e-5 * sx * sz;
        let equal = (sx - sy).abs() <= 1e-5 * sx && (sx - sz).abs() <= 1e-5 * sx;
        (orthogonal && equal).then_some(sx)
    }

    /// Whether M flips orientation (negative determinant), which reverses
    /// the winding, and so the facing, of triangles.
    pub fn flips_orientation(&self) -> bool {
        self.m.determinant() < 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trs_applies_scale_then_rotation_then_translation() {
        let t = Transform::from_trs(
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(0.0, 90.0, 0.0),
            Vec3::splat(2.0),
        )
        .unwrap();
        // x axis → scaled to 2 → rotated 90° about y to (0, 0, −2) → moved.
        let p = t.point(Vec3::X);
        assert!((p - Vec3::new(1.0, 2.0, 1.0)).length() < 1e-5, "{p}");
        assert_eq!(t.uniform_scale().map(|s| (s * 1e4).round()), Some(2e4));
    }

    #[test]
    fn normals_stay_perpendicular_under_non_uniform_scale() {
        let t = Transform::from_trs(
            Vec3::ZERO,
            Vec3::new(10.0, 20.0, 30.0),
            Vec3::new(1.0, 4.0, 0.5),
        )
        .unwrap();
        // A plane spanned by u and v with normal u × v.
        let (u, v) = (Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 1.0));
        let n = t.normal(u.cross(v));
        assert!(n.dot(t.vector(u)).abs() < 1e-5);
        assert!(n.dot(t.vector(v)).abs() < 1e-5);
        assert!(t.uniform_scale().is_none());
        assert!(Transform::from_trs(Vec3::ZERO, Vec3::ZERO, Vec3::new(1.0, 0.0, 1.0)).is_none());
    }
}
