//! Radiometry: the quantities light transport is made of, the angles they
//! are measured in, and the relations between them (f64 throughout; these
//! are reference computations, not render loops).
//!
//! | quantity | symbol | definition | unit |
//! |---|---|---|---|
//! | radiant power (flux) | P (Φ) | energy per unit time | W |
//! | radiant intensity | I | dP / dω | W/sr |
//! | radiance | L | d²P / (dA cos θ dω) | W/(m² sr) |
//! | irradiance (arriving) | E | dP / dA | W/m² |
//! | radiosity (leaving) | B | dP / dA | W/m² |
//! | solid angle | ω, Ω | A / r² | sr |
//!
//! - [`solid_angle()`] and [`planar_angle`]: the definitions of the angles;
//!   [`FULL_SPHERE`] = 4π sr and [`HEMISPHERE`] = 2π sr.
//! - [`to_cartesian`], [`from_cartesian`], [`differential_solid_angle`]
//!   (dω = sin θ dθ dφ) and the area ↔ solid angle change of variables
//!   dω = dA cos θ' / r² ([`area_to_solid_angle`], and
//!   [`solid_angle_density_from_area`] for light sampling).
//! - [`mod@solid_angle`]: the solid angle a patch, sphere, disk, triangle or
//!   polygon subtends at a point.
//! - [`irradiance`]: E = ∫ L_i cos θ_i dω_i by quadrature or Monte Carlo,
//!   and closed forms (sky, disk, sphere, rectangle, polygon, point source).
//!
//! Inputs a user could get wrong (a negative radius, a point inside a
//! sphere) give an [`crate::Error::Invalid`] naming the
//! argument. Radiometric magnitudes (L, I, P) enter the relations linearly
//! and are passed through as given.

mod angle;
pub mod irradiance;
pub mod solid_angle;
mod spherical;

pub use angle::{FULL_SPHERE, HEMISPHERE, planar_angle, solid_angle};
pub use spherical::{
    area_to_solid_angle, differential_solid_angle, from_cartesian, solid_angle_density_from_area,
    solid_angle_jacobian, to_cartesian,
};

use std::f64::consts::PI;

use glam::DVec3;

use crate::error::{Error, Result};

/// B = π L [W/m²]: the radiosity of a Lambertian emitter of radiance L
/// [W/(m² sr)], B = ∫ L cos θ dω over the hemisphere = π L.
pub fn lambertian_radiosity(l: f64) -> f64 {
    PI * l
}

/// I = P / 4π [W/sr]: the intensity of an isotropic point source of power
/// P \[W\].
pub fn point_intensity_from_power(p: f64) -> f64 {
    p / FULL_SPHERE
}

/// P = 4π I \[W\]: the power of an isotropic point source of intensity
/// I [W/sr].
pub fn point_power_from_intensity(i: f64) -> f64 {
    FULL_SPHERE * i
}

/// P = L A Ω⊥ \[W\]: the power a uniform radiance L [W/(m² sr)] carries
/// through an area A \[m²\] into directions of projected solid angle
/// Ω⊥ = ∫ cos θ dω \[sr\], in [0, π] (A Ω⊥ is the étendue, in m² sr).
pub fn power_from_radiance(l: f64, area: f64, projected_solid_angle: f64) -> Result<f64> {
    let area = non_negative("area", area)?;
    let omega = require(
        "projected_solid_angle",
        projected_solid_angle,
        (0.0..=PI).contains(&projected_solid_angle),
        "must lie in [0, π]",
    )?;
    Ok(l * area * omega)
}

/// P = π L A \[W\]: the power of a flat Lambertian emitter of radiance L
/// [W/(m² sr)] and area A \[m²\], P = L ∫dA ∫cos θ dω over the hemisphere.
pub fn lambertian_power(l: f64, area: f64) -> Result<f64> {
    power_from_radiance(l, area, PI)
}

/// I(θ) = L A cos θ [W/sr]: Lambert's cosine law, the intensity of a flat
/// uniform emitter of radiance L [W/(m² sr)] and area A \[m²\] in a direction
/// at θ from its normal, seen from far away compared to its size. It emits
/// from its front only: cos θ < 0 gives 0.
pub fn lambertian_intensity(l: f64, area: f64, cos_theta: f64) -> Result<f64> {
    Ok(l * non_negative("area", area)? * cosine("cos_theta", cos_theta)?.max(0.0))
}

/// L = I / (A cos θ) [W/(m² sr)]: the radiance of a flat uniform emitter of
/// area A \[m²\] whose intensity in a direction at θ from its normal is
/// I [W/sr]; cos θ must lie in (0, 1].
pub fn radiance_from_intensity(i: f64, area: f64, cos_theta: f64) -> Result<f64> {
    let area = positive("area", area)?;
    let cos_theta = require(
        "cos_theta",
        cos_theta,
        cos_theta > 0.0 && cos_theta <= 1.0,
        "must lie in (0, 1]: the emitter must face the viewer",
    )?;
    Ok(i / (area * cos_theta))
}

/// `value` if it is finite and `valid`, else an error naming `field` that
/// says what is `required`.
fn require(field: &str, value: f64, valid: bool, required: &str) -> Result<f64> {
    if value.is_finite() && valid {
        Ok(value)
    } else {
        Err(Error::invalid(
            field,
            format!("{value} is out of range: {required}"),
        ))
    }
}

fn non_negative(field: &str, value: f64) -> Result<f64> {
    require(field, value, value >= 0.0, "must be at least 0")
}

fn positive(field: &str, value: f64) -> Result<f64> {
    require(field, value, value > 0.0, "must be greater than 0")
}

fn cosine(field: &str, value: f64) -> Result<f64> {
    require(
        field,
        value,
        value.abs() <= 1.0,
        "a cosine must lie in [-1, 1]",
    )
}

fn finite(field: &str, v: DVec3) -> Result<DVec3> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::invalid(field, format!("{v} must be finite")))
    }
}

fn unit(field: &str, v: DVec3) -> Result<DVec3> {
    v.try_normalize()
        .ok_or_else(|| Error::invalid(field, format!("{v} must be a non-zero finite vector")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lambertian_emitter_of_unit_radiance_has_radiosity_pi() {
        assert_eq!(lambertian_radiosity(1.0), PI);
        assert_eq!(lambertian_power(1.0, 1.0).unwrap(), PI);
        assert!((lambertian_power(2.0, 3.0).unwrap() - 6.0 * PI).abs() < 1e-15);
    }

    #[test]
    fn point_source_of_4pi_watts_has_unit_intensity() {
        assert!((point_intensity_from_power(4.0 * PI) - 1.0).abs() < 1e-15);
        assert!((point_power_from_intensity(1.0) - 4.0 * PI).abs() < 1e-15);
        assert!((point_power_from_intensity(2.5) - 10.0 * PI).abs() < 1e-14);
    }

    #[test]
    fn cosine_law_intensity_integrates_to_the_lambertian_power() {
        // ∫ I(θ) dω over the hemisphere = L A ∫ cos θ sin θ dθ dφ = π L A,
        // by the midpoint rule in θ (I does not depend on φ).
        let (l, area, n) = (3.0, 0.5, 4000);
        let dt = std::f64::consts::FRAC_PI_2 / n as f64;
        let total: f64 = (0..n)
            .map(|k| {
                let theta = (k as f64 + 0.5) * dt;
                let i = lambertian_intensity(l, area, theta.cos()).unwrap();
                i * differential_solid_angle(theta, dt, std::f64::consts::TAU)
            })
            .sum();
        assert!((total - PI * l * area).abs() < 1e-6, "{total}");
        assert_eq!(lambertian_intensity(l, area, -0.5).unwrap(), 0.0);
    }

    #[test]
    fn radiance_from_intensity_inverts_the_cosine_law() {
        // A 2 m² panel that sends 10 W/sr at 60° from its normal: L = 10 / (2 · ½).
        assert!((radiance_from_intensity(10.0, 2.0, 0.5).unwrap() - 10.0).abs() < 1e-15);
        assert!(radiance_from_intensity(10.0, 2.0, 0.0).is_err());
        assert!(radiance_from_intensity(10.0, 0.0, 0.5).is_err());
    }

    #[test]
    fn power_through_a_cone_uses_its_projected_solid_angle() {
        // A cone of half-angle 30° has Ω⊥ = π sin² 30° = π/4.
        let p = power_from_radiance(4.0, 2.0, PI / 4.0).unwrap();
        assert!((p - 2.0 * PI).abs() < 1e-15);
        assert!(power_from_radiance(1.0, 1.0, 4.0).is_err());
        assert!(lambertian_power(1.0, -1.0).is_err());
        assert!(lambertian_power(1.0, f64::NAN).is_err());
    }

    #[test]
    fn errors_name_the_argument() {
        let e = lambertian_power(1.0, -1.0).unwrap_err().to_string();
        assert_eq!(e, "area: -1 is out of range: must be at least 0");
    }
}
