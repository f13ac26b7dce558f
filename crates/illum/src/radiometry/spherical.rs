//! Spherical coordinates and the measures of directions.
//!
//! A direction or point is (r, θ, φ): θ the polar angle from +z (the normal
//! N in a shading frame), φ the azimuth from +x towards +y. A patch of the
//! unit sphere dθ by dφ has dω = sin θ dθ dφ, and a surface element dA at
//! distance r, tilted by θ' from the line of sight, subtends
//! dω = dA cos θ' / r².

use glam::DVec3;

use crate::lanes::Lane;

/// (x, y, z) \[m\] of the point (r \[m\], θ \[rad\], φ \[rad\]):
/// x = r cos φ sin θ, y = r sin φ sin θ, z = r cos θ.
///
/// The course slides print y = r sin φ cos θ, a typo: with it
/// x² + y² + z² = r² (cos²φ sin²θ + sin²φ cos²θ + cos²θ) ≠ r², so the point
/// would not lie on the sphere of radius r.
pub fn to_cartesian(r: f64, theta: f64, phi: f64) -> DVec3 {
    let (sin_theta, cos_theta) = theta.sin_cos();
    let (sin_phi, cos_phi) = phi.sin_cos();
    r * DVec3::new(cos_phi * sin_theta, sin_phi * sin_theta, cos_theta)
}

/// (r \[m\], θ \[rad\], φ \[rad\]) of the point p: r = |p|,
/// θ = atan2(√(x² + y²), z) ∈ [0, π], φ = atan2(y, x) ∈ [−π, π];
/// the origin gives (0, 0, 0).
pub fn from_cartesian(p: DVec3) -> (f64, f64, f64) {
    (p.length(), p.x.hypot(p.y).atan2(p.z), p.y.atan2(p.x))
}

/// dω = sin θ dθ dφ \[sr\]: the solid angle of the patch of directions
/// [θ, θ + dθ] × [φ, φ + dφ] (to first order in dθ).
pub fn differential_solid_angle(theta: f64, d_theta: f64, d_phi: f64) -> f64 {
    theta.sin() * d_theta * d_phi
}

/// dω = dA |cos θ| / r² \[sr\]: the solid angle that a surface element of
/// area dA \[m²\] at squared distance r² \[m²\] subtends, θ being the angle
/// between its normal and the line of sight (either side of it counts).
/// Domain: r² > 0 (outside it the result is not finite);
/// [`solid_angle::patch`](super::solid_angle::patch) checks its arguments.
pub fn area_to_solid_angle(d_area: f64, cos_theta: f64, distance_squared: f64) -> f64 {
    d_area * cos_theta.abs() / distance_squared
}

/// The Jacobian r² / |cos θ'| [m²/sr] that turns a density per unit area
/// p_A [1/m²] into a density per unit solid angle p_ω = p_A · r² / |cos θ'|
/// [1/sr], from dω = dA cos θ' / r². This is the one light sampling uses: a
/// point y sampled on an area light with density p_A, at squared distance r²
/// from the shaded point x, where θ' is the angle between the light's normal
/// at y and the direction from y to x. f32, like the renderer.
///
/// `None` when the density is not finite: cos θ' = 0 (the light is seen
/// edge-on, p_ω = ∞), r² = 0 (y is x) or non-finite input. A renderer
/// skips such a sample; it contributes nothing.
pub fn solid_angle_density_from_area(cos_theta: f32, distance_squared: f32) -> Option<f32> {
    let (jacobian, finite) = solid_angle_jacobian(cos_theta, distance_squared);
    finite.then_some(jacobian)
}

/// [`solid_angle_density_from_area`] for any lanes: r² / |cos θ'| and
/// where it is finite.
#[inline(always)]
pub fn solid_angle_jacobian<L: Lane>(cos_theta: L, distance_squared: L) -> (L, L::Mask) {
    let jacobian = distance_squared / cos_theta.abs();
    let finite = L::and(distance_squared.gt(L::splat(0.0)), jacobian.is_finite());
    (jacobian, finite)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, PI, TAU};

    use super::*;

    #[test]
    fn points_lie_on_the_sphere_and_round_trip() {
        // θ = 60°, φ = 45°, r = 2: (2 · √2/2 · √3/2, same, 2 · ½) = (√6/2, √6/2, 1).
        let p = to_cartesian(2.0, PI / 3.0, PI / 4.0);
        let h = 6f64.sqrt() / 2.0;
        assert!((p - DVec3::new(h, h, 1.0)).length() < 1e-15, "{p}");
        // The slides' y = r sin φ cos θ would give |p|² = r² · 3/4 here.
        let (s, c) = ((PI / 3.0).sin(), (PI / 3.0).cos());
        let typo = DVec3::new(s * 0.5f64.sqrt(), c * 0.5f64.sqrt(), c);
        assert!((typo.length_squared() - 0.75).abs() < 1e-15);
        for i in 0..20 {
            for j in 0..20 {
                let (r, theta, phi) = (
                    0.1 + i as f64,
                    (i as f64 + 0.5) * PI / 20.0,
                    -PI + (j as f64 + 0.5) * TAU / 20.0,
                );
                let p = to_cartesian(r, theta, phi);
                assert!((p.length() - r).abs() < 1e-14 * r);
                let (r2, theta2, phi2) = from_cartesian(p);
                assert!((r2 - r).abs() < 1e-14 * r && (theta2 - theta).abs() < 1e-14);
                assert!((phi2 - phi).abs() < 1e-14, "{phi} {phi2}");
            }
        }
        assert_eq!(from_cartesian(DVec3::ZERO), (0.0, 0.0, 0.0));
    }

    /// Σ sin θ dθ dφ over θ ∈ [0, θ_max], midpoint rule (the integrand does
    /// not depend on φ, so one φ step of 2π).
    fn directions_up_to(theta_max: f64) -> f64 {
        let n = 4000;
        let dt = theta_max / n as f64;
        (0..n)
            .map(|k| differential_solid_angle((k as f64 + 0.5) * dt, dt, TAU))
            .sum()
    }

    #[test]
    fn hemisphere_is_two_pi_and_sphere_four_pi() {
        assert!((directions_up_to(FRAC_PI_2) - 2.0 * PI).abs() < 1e-6);
        assert!((directions_up_to(PI) - 4.0 * PI).abs() < 1e-6);
    }

    #[test]
    fn area_elements_of_a_disk_add_up_to_its_solid_angle() {
        // A disk of radius R facing a point at distance d on its axis, in
        // rings of radius ρ: dA = 2πρ dρ, cos θ = d / r, r² = ρ² + d².
        // Closed form: Ω = 2π (1 − d / √(d² + R²)).
        let (radius, d, n) = (1.5, 2.0, 4000);
        let dr = radius / n as f64;
        let omega: f64 = (0..n)
            .map(|k| {
                let rho = (k as f64 + 0.5) * dr;
                let r2 = rho * rho + d * d;
                area_to_solid_angle(TAU * rho * dr, d / r2.sqrt(), r2)
            })
            .sum();
        let exact = TAU * (1.0 - d / (d * d + radius * radius).sqrt());
        assert!((omega - exact).abs() < 1e-6 * exact, "{omega} {exact}");
        assert_eq!(area_to_solid_angle(2.0, -0.5, 4.0), 0.25);
    }

    #[test]
    fn area_sampling_a_disk_light_estimates_its_solid_angle() {
        // Points uniform on a disk light (p_A = 1/πR², stratified in the
        // radial coordinate; the azimuth does not matter on the axis) at
        // height d above the shaded point, facing it: E[1/p_ω] = ∫ dω = Ω,
        // the closed form 2π (1 − d / √(d² + R²)).
        let (radius, d, n) = (1.0f32, 2.0f32, 4096);
        let area = std::f32::consts::PI * radius * radius;
        let sum: f64 = (0..n)
            .map(|i| {
                let rho = radius * ((i as f32 + 0.5) / n as f32).sqrt();
                let r2 = rho * rho + d * d;
                let jacobian = solid_angle_density_from_area(d / r2.sqrt(), r2).unwrap();
                1.0 / (jacobian / area) as f64
            })
            .sum();
        let omega = sum / n as f64;
        let exact = TAU * (1.0 - 2.0 / 5f64.sqrt());
        assert!((omega - exact).abs() < 1e-4 * exact, "{omega} {exact}");
    }

    #[test]
    fn edge_on_or_coincident_samples_have_no_density() {
        assert_eq!(solid_angle_density_from_area(0.5, 2.0), Some(4.0));
        assert_eq!(solid_angle_density_from_area(-0.5, 2.0), Some(4.0));
        assert_eq!(solid_angle_density_from_area(0.0, 2.0), None);
        assert_eq!(solid_angle_density_from_area(-0.0, 2.0), None);
        assert_eq!(solid_angle_density_from_area(0.5, 0.0), None);
        assert_eq!(solid_angle_density_from_area(f32::NAN, 2.0), None);
        assert_eq!(solid_angle_density_from_area(0.5, f32::INFINITY), None);
        assert_eq!(solid_angle_density_from_area(1e-40, 1e3), None); // overflows
    }
}
