//! Irradiance E [W/m²] at a point with normal N = z, from the radiance L_i
//! [W/(m² sr)] arriving over the hemisphere above it:
//! E = ∫ L_i(θ_i, φ_i) cos θ_i dω_i, dω = sin θ dθ dφ.
//!
//! | source | E | |
//! |---|---|---|
//! | any L_i(θ, φ) | [`quadrature`], [`monte_carlo`] | numerical |
//! | uniform sky | π L | |
//! | disk or sphere of angular radius θ, centred on N | π L sin²θ | the projected cap |
//! | sphere of radius R at distance d on N | π L (R/d)² | |
//! | small source of solid angle Ω at θ | L Ω cos θ | first order in Ω |
//! | point source | I cos θ / d² | |
//! | parallel rectangle over a corner | π L F, F the form factor | exact |
//! | any polygon | (L/2) Σ Γ_i · N (Lambert) | exact |

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use glam::DVec3;

use super::solid_angle::sphere_sine;
use super::{cosine, differential_solid_angle, finite, non_negative, positive, require, unit};
use crate::error::{Error, Result};
use crate::sampling::hash4;

/// A Monte Carlo estimate and its standard error (same unit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MonteCarlo {
    pub value: f64,
    pub standard_error: f64,
}

/// E = Σ L(θ_i, φ_j) cos θ_i sin θ_i Δθ Δφ [W/m²]: the midpoint rule on an
/// n_θ × n_φ grid over θ ∈ [0, π/2], φ ∈ [0, 2π), for a radiance
/// L(θ, φ) [W/(m² sr)]. The error is O(Δθ² + Δφ²) for a smooth radiance,
/// O(Δθ) across a discontinuity unless it lies on a cell boundary.
pub fn quadrature(radiance: impl Fn(f64, f64) -> f64, n_theta: usize, n_phi: usize) -> Result<f64> {
    let (d_theta, d_phi) = (
        FRAC_PI_2 / steps("n_theta", n_theta)?,
        TAU / steps("n_phi", n_phi)?,
    );
    let mut sum = 0.0;
    for i in 0..n_theta {
        let theta = (i as f64 + 0.5) * d_theta;
        let weight = theta.cos() * differential_solid_angle(theta, d_theta, d_phi);
        for j in 0..n_phi {
            sum += radiance(theta, (j as f64 + 0.5) * d_phi) * weight;
        }
    }
    Ok(sum)
}

/// E ≈ (1/n) Σ π L(θ_k, φ_k) [W/m²], with directions drawn with density
/// cos θ / π (Malley's method: uniform on the unit disk, lifted to the
/// hemisphere), so a uniform sky is estimated without variance. The random
/// numbers are the library's hash of (sample, dimension, seed), so the
/// estimate is a pure function of its arguments; n ≥ 2 samples.
pub fn monte_carlo(
    radiance: impl Fn(f64, f64) -> f64,
    samples: usize,
    seed: u64,
) -> Result<MonteCarlo> {
    if samples < 2 {
        return Err(Error::invalid(
            "samples",
            format!("{samples} is out of range: at least 2 are needed for an error estimate"),
        ));
    }
    let uniform = |k: usize, dimension: u64| {
        (hash4(0, k as u64, dimension, seed) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    };
    // Welford's running mean and sum of squared deviations.
    let (mut mean, mut m2) = (0.0, 0.0);
    for k in 0..samples {
        let theta = uniform(k, 0).sqrt().asin(); // sin²θ uniform on [0, 1)
        let x = PI * radiance(theta, TAU * uniform(k, 1));
        let delta = x - mean;
        mean += delta / (k + 1) as f64;
        m2 += delta * (x - mean);
    }
    let n = samples as f64;
    Ok(MonteCarlo {
        value: mean,
        standard_error: (m2 / ((n - 1.0) * n)).sqrt(),
    })
}

/// E = π L [W/m²]: a uniform sky of radiance L [W/(m² sr)] over the whole
/// hemisphere.
pub fn uniform_sky(l: f64) -> f64 {
    PI * l
}

/// E = π L sin²θ [W/m²]: a uniform disk or sphere of radiance L
/// [W/(m² sr)] and angular radius θ ∈ [0, π/2] \[rad\], centred on the
/// normal (π sin²θ is the projected solid angle of the cap).
pub fn disk_source(l: f64, angular_radius: f64) -> Result<f64> {
    let theta = require(
        "angular_radius",
        angular_radius,
        (0.0..=FRAC_PI_2).contains(&angular_radius),
        "must lie in [0, π/2]",
    )?;
    Ok(projected_cap(l, theta.sin()))
}

/// E = π L (R/d)² [W/m²]: a uniform sphere of radiance L [W/(m² sr)] and
/// radius R \[m\] whose centre lies on the normal at distance d ≥ R \[m\]
/// ([`disk_source`] with sin θ = R/d; exact, not a small-angle form).
pub fn sphere_source(l: f64, radius: f64, distance: f64) -> Result<f64> {
    Ok(projected_cap(l, sphere_sine(radius, distance)?))
}

/// π L sin²θ.
fn projected_cap(l: f64, sin_theta: f64) -> f64 {
    PI * l * sin_theta * sin_theta
}

/// E ≈ L Ω cos θ [W/m²]: a small source of radiance L [W/(m² sr)] and solid
/// angle Ω \[sr\] in a direction at θ from the normal (cos θ constant over
/// it); a source below the horizon (cos θ < 0) gives 0.
pub fn small_source(l: f64, solid_angle: f64, cos_theta: f64) -> Result<f64> {
    let omega = require(
        "solid_angle",
        solid_angle,
        (0.0..=super::HEMISPHERE).contains(&solid_angle),
        "must lie in [0, 2π]",
    )?;
    Ok(l * omega * cosine("cos_theta", cos_theta)?.max(0.0))
}

/// E = I cos θ / d² [W/m²]: a point source of intensity I [W/sr] at
/// distance d \[m\], in a direction at θ from the normal (inverse-square and
/// cosine laws); a source below the horizon (cos θ < 0) gives 0.
pub fn point_source(intensity: f64, distance: f64, cos_theta: f64) -> Result<f64> {
    let distance = positive("distance", distance)?;
    Ok(intensity * cosine("cos_theta", cos_theta)?.max(0.0) / distance / distance)
}

/// E = π L F [W/m²]: a uniform rectangle of radiance L [W/(m² sr)] and
/// sides a (`width`), b (`depth`) \[m\], parallel to the receiving element at
/// height h \[m\], with one corner on the element's normal. F is the classic
/// form factor
/// F = (1/2π) [X/√(1+X²) atan(Y/√(1+X²)) + Y/√(1+Y²) atan(X/√(1+Y²))],
/// X = a/h, Y = b/h. Any parallel rectangle is a signed sum of four such.
pub fn rectangle(l: f64, width: f64, depth: f64, height: f64) -> Result<f64> {
    let a = non_negative("width", width)?;
    let b = non_negative("depth", depth)?;
    let h = positive("height", height)?;
    // X/√(1+X²) atan(Y/√(1+X²)) = a/√(h²+a²) atan(b/√(h²+a²)).
    let term = |a: f64, b: f64| {
        let ha = h.hypot(a);
        a / ha * (b / ha).atan()
    };
    Ok(0.5 * l * (term(a, b) + term(b, a)))
}

/// E = (L/2) |Σ_i Γ_i · N| [W/m²] (Lambert's formula, 1760): a uniform
/// polygon of radiance L [W/(m² sr)] towards the receiver at `point` with
/// normal N, where Γ_i = unit(R_i × R_{i+1}) · ∠(R_i, R_{i+1}) and R_i runs
/// over the vertices relative to the point. The polygon (vertices \[m\] in
/// order, either orientation) is first clipped to the receiver's upper
/// half-space: the part below the horizon sends nothing.
pub fn polygon(l: f64, vertices: &[DVec3], point: DVec3, normal: DVec3) -> Result<f64> {
    let n = unit("normal", normal)?;
    let point = finite("point", point)?;
    let relative = vertices
        .iter()
        .map(|&v| Ok(finite("vertices", v)? - point))
        .collect::<Result<Vec<_>>>()?;
    let r = clip_to_upper_half_space(&relative, n);
    let sum: f64 = r
        .iter()
        .zip(r.iter().cycle().skip(1))
        .map(|(&a, &b)| {
            let c = a.cross(b);
            c.length().atan2(a.dot(b)) * c.normalize_or_zero().dot(n)
        })
        .sum();
    Ok(0.5 * l * sum.abs())
}

/// The part of the closed polygon `r` with r · n ≥ 0 (Sutherland–Hodgman).
fn clip_to_upper_half_space(r: &[DVec3], n: DVec3) -> Vec<DVec3> {
    let mut clipped = Vec::with_capacity(r.len() + 2);
    for (&a, &b) in r.iter().zip(r.iter().cycle().skip(1)) {
        let (ha, hb) = (a.dot(n), b.dot(n));
        if ha >= 0.0 {
            clipped.push(a);
        }
        if (ha >= 0.0) != (hb >= 0.0) {
            clipped.push(a + (b - a) * (ha / (ha - hb)));
        }
    }
    clipped
}

/// A number of quadrature steps, at least 1, as f64.
fn steps(field: &str, n: usize) -> Result<f64> {
    if n == 0 {
        return Err(Error::invalid(
            field,
            "0 is out of range: at least one step is needed",
        ));
    }
    Ok(n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, relative: f64) -> bool {
        (a - b).abs() <= relative * b.abs()
    }

    /// L inside the cone of half-angle `angular_radius` about the normal.
    fn cone(l: f64, angular_radius: f64) -> impl Fn(f64, f64) -> f64 {
        move |theta, _| if theta < angular_radius { l } else { 0.0 }
    }

    #[test]
    fn uniform_sky_is_pi_l_by_quadrature_and_monte_carlo() {
        let l = 2.5;
        assert!(close(uniform_sky(l), 7.853_981_633_974_483, 1e-15));
        let e = quadrature(|_, _| l, 1000, 1).unwrap();
        assert!(close(e, PI * l, 1e-6), "{e}");
        let e = quadrature(|_, _| l, 300, 7).unwrap();
        assert!(close(e, PI * l, 1e-5), "{e}");
        // Cosine-weighted sampling has no variance for a constant radiance.
        let mc = monte_carlo(|_, _| l, 10_000, 1).unwrap();
        assert!(
            (mc.value - PI * l).abs() <= 4.0 * mc.standard_error + 1e-12,
            "{mc:?}"
        );
        assert!(mc.standard_error < 1e-12);
    }

    #[test]
    fn disk_of_angular_radius_theta_gives_pi_l_sin_squared_theta() {
        // θ = 30° on a cell boundary of the 900-step grid (300 · π/1800), so
        // the midpoint rule keeps its second order.
        let (l, theta) = (4.0, PI / 6.0);
        let exact = PI * l * 0.25;
        assert!(close(disk_source(l, theta).unwrap(), exact, 1e-15));
        let e = quadrature(cone(l, theta), 900, 1).unwrap();
        assert!(close(e, exact, 3e-6), "{e} {exact}");
        for seed in 0..4 {
            let mc = monte_carlo(cone(l, theta), 100_000, seed).unwrap();
            assert!(mc.standard_error > 0.0);
            assert!(
                (mc.value - exact).abs() <= 4.0 * mc.standard_error,
                "{mc:?} {exact}"
            );
        }
        assert!(disk_source(l, 2.0).is_err());
        assert!(disk_source(l, -0.1).is_err());
    }

    #[test]
    fn sphere_source() {
        // R = 1 at d = 4: π L / 16.
        assert!(close(
            super::sphere_source(2.0, 1.0, 4.0).unwrap(),
            PI / 8.0,
            1e-15
        ));
        // On its surface the sphere fills the sky.
        assert!(close(
            super::sphere_source(2.0, 1.0, 1.0).unwrap(),
            uniform_sky(2.0),
            1e-15
        ));
        assert!(super::sphere_source(2.0, 1.0, 0.5).is_err());
    }

    #[test]
    fn the_sun_from_the_course_values() {
        // L = 2.05e7 W/(m² sr) over 6.7e-5 sr (Earth) and 2.92e-5 sr (Mars).
        let l = 2.05e7;
        assert!(close(small_source(l, 6.7e-5, 1.0).unwrap(), 1373.5, 1e-3));
        assert!(close(small_source(l, 2.92e-5, 1.0).unwrap(), 598.6, 1e-3));
        assert!(close(small_source(l, 6.7e-5, 0.5).unwrap(), 686.75, 1e-3));
        assert_eq!(small_source(l, 6.7e-5, -0.5).unwrap(), 0.0);
        assert!(small_source(l, -1.0, 1.0).is_err());
    }

    #[test]
    fn point_source_inverse_square_and_cosine() {
        // 8 W/sr at 2 m, 60° off the normal: 8 · ½ / 4.
        assert!(close(point_source(8.0, 2.0, 0.5).unwrap(), 1.0, 1e-15));
        assert_eq!(point_source(8.0, 2.0, -0.5).unwrap(), 0.0);
        assert!(point_source(8.0, 0.0, 0.5).is_err());
        assert!(point_source(8.0, 2.0, 1.5).is_err());
    }

    #[test]
    fn rectangle_closed_form_agrees_with_lambert_and_quadrature() {
        let (l, a, b, h) = (3.0, 2.0, 0.7, 1.3);
        let closed = rectangle(l, a, b, h).unwrap();
        let corners = [(0.0, 0.0), (a, 0.0), (a, b), (0.0, b)].map(|(x, y)| DVec3::new(x, y, h));
        let lambert = polygon(l, &corners, DVec3::ZERO, DVec3::Z).unwrap();
        assert!(close(lambert, closed, 1e-13), "{lambert} {closed}");
        // The rectangle's directions: (h tan θ cos φ, h tan θ sin φ) in [0, a] × [0, b];
        // φ ∈ [0, π/2] falls on cell boundaries.
        let inside = |theta: f64, phi: f64| {
            let (x, y) = (h * theta.tan() * phi.cos(), h * theta.tan() * phi.sin());
            if (0.0..=a).contains(&x) && (0.0..=b).contains(&y) {
                l
            } else {
                0.0
            }
        };
        let e = quadrature(inside, 2000, 2000).unwrap();
        assert!(close(e, closed, 3e-5), "{e} {closed}");
        // A quarter of an infinite ceiling: F = 1/4.
        assert!(close(
            rectangle(l, 1e12, 1e12, 1.0).unwrap(),
            PI * l / 4.0,
            1e-9
        ));
        assert!(rectangle(l, a, b, 0.0).is_err());
    }

    #[test]
    fn lambert_formula_for_a_huge_ceiling_and_a_clipped_ground() {
        // A square ceiling of half-size S at height 1 fills the sky, up to
        // O(1/S).
        let s = 1e6;
        let square = [(-s, -s), (s, -s), (s, s), (-s, s)].map(|(x, y)| DVec3::new(x, y, 0.0));
        let above = DVec3::new(0.0, 0.0, -1.0);
        assert!(close(
            polygon(2.0, &square, above, DVec3::Z).unwrap(),
            uniform_sky(2.0),
            1e-5
        ));
        // A receiver 1 above the ground, facing down and tilted by β, sees
        // the ground over F = (1 + cos β)/2 of its hemisphere: the part of the
        // ground behind its horizon must be clipped away.
        let above = DVec3::new(0.0, 0.0, 1.0);
        for beta in [0.3f64, PI / 3.0, 1.2] {
            let n = DVec3::new(beta.sin(), 0.0, -beta.cos());
            let exact = PI * (1.0 + beta.cos()) / 2.0;
            let mut ground = square.to_vec();
            for _ in 0..2 {
                let e = polygon(1.0, &ground, above, n).unwrap();
                assert!(close(e, exact, 5e-6), "{beta}: {e} {exact}");
                ground.reverse();
            }
        }
        // Entirely below the horizon, or fewer than three vertices: nothing.
        assert_eq!(polygon(1.0, &square, above, DVec3::Z).unwrap(), 0.0);
        assert_eq!(
            polygon(1.0, &square[..2], DVec3::ZERO, DVec3::Z).unwrap(),
            0.0
        );
        assert!(polygon(1.0, &square, above, DVec3::ZERO).is_err());
        assert!(polygon(1.0, &[DVec3::NAN; 3], above, DVec3::Z).is_err());
    }

    #[test]
    fn numerical_methods_reject_empty_grids() {
        assert!(quadrature(|_, _| 1.0, 0, 1).is_err());
        assert!(quadrature(|_, _| 1.0, 1, 0).is_err());
        assert!(monte_carlo(|_, _| 1.0, 1, 0).is_err());
    }
}
