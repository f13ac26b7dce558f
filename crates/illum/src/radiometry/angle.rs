//! Plane and solid angles, by their definitions.
//!
//! An angle θ is the arc s it cuts from a circle of radius r, over r: the
//! full circle is 2π rad. A solid angle Ω is the area A it cuts from a
//! sphere of radius r, over r²: the full sphere is 4π ≈ 12.566 sr and a
//! hemisphere 2π sr.

use std::f64::consts::{PI, TAU};

use super::{non_negative, positive};
use crate::error::{Error, Result};

/// The solid angle of the whole sphere, 4π ≈ 12.566 sr.
pub const FULL_SPHERE: f64 = 4.0 * PI;

/// The solid angle of a hemisphere, 2π sr.
pub const HEMISPHERE: f64 = TAU;

/// θ = s / r \[rad\]: the angle that an arc of length s \[m\] on a circle of
/// radius r \[m\] subtends at its centre (s = 2πr gives 2π).
pub fn planar_angle(arc_length: f64, radius: f64) -> Result<f64> {
    Ok(non_negative("arc_length", arc_length)? / positive("radius", radius)?)
}

/// Ω = A / r² \[sr\]: the solid angle that a region of area A \[m²\] on a
/// sphere of radius r \[m\] subtends at its centre. A is at most the whole
/// sphere, 4πr² (which gives [`FULL_SPHERE`]).
pub fn solid_angle(area: f64, distance: f64) -> Result<f64> {
    let area = non_negative("area", area)?;
    let distance = positive("distance", distance)?;
    // Divided twice so that a small r does not underflow r² to 0.
    let omega = area / distance / distance;
    // Tolerate the rounding of a caller's 4πr².
    if omega > FULL_SPHERE * (1.0 + 4.0 * f64::EPSILON) {
        return Err(Error::invalid(
            "area",
            format!("{area} is out of range: more than the whole sphere of radius {distance}"),
        ));
    }
    Ok(omega.min(FULL_SPHERE))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_circle_is_two_pi_and_full_sphere_four_pi() {
        for r in [0.5, 1.0, 3.0, 1e6] {
            let full_circle = planar_angle(TAU * r, r).unwrap();
            assert!((full_circle - TAU).abs() < 1e-15, "{full_circle}");
            let full_sphere = solid_angle(4.0 * PI * r * r, r).unwrap();
            assert!((full_sphere - 12.566_370_614_359_172).abs() < 1e-14);
            let hemisphere = solid_angle(TAU * r * r, r).unwrap();
            assert!((hemisphere - HEMISPHERE).abs() < 1e-14);
        }
        assert!((FULL_SPHERE - 12.566).abs() < 1e-3);
        // A right angle: a quarter of the circumference.
        assert!((planar_angle(TAU / 4.0, 1.0).unwrap() - PI / 2.0).abs() < 1e-15);
    }

    #[test]
    fn invalid_inputs_are_errors() {
        assert!(planar_angle(1.0, 0.0).is_err());
        assert!(planar_angle(-1.0, 1.0).is_err());
        assert!(solid_angle(1.0, -2.0).is_err());
        assert!(solid_angle(f64::INFINITY, 2.0).is_err());
        assert!(solid_angle(13.0, 1.0).is_err()); // more than 4π r²
        assert_eq!(solid_angle(0.0, 1e-200).unwrap(), 0.0);
    }
}
