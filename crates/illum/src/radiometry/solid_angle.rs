//! The solid angle Ω \[sr\] a shape subtends at a point: the area of its
//! central projection onto the unit sphere about the point.
//!
//! | shape | Ω | how |
//! |---|---|---|
//! | small patch, area A, tilted α | A cos α / r² | first order in A / r² |
//! | sphere of radius R at distance d | 2π (1 − cos θ), sin θ = R/d | exact |
//! | sphere, far | π R² / d² | first order in (R/d)² |
//! | disk, on its axis | 2π (1 − d / √(d² + R²)) | exact |
//! | disk, anywhere | ∮ (1 − z/a) dψ over the rim | numerical |
//! | triangle | tan(Ω/2) = \|a·(b×c)\| / (abc + (a·b)c + (a·c)b + (b·c)a) | exact |
//! | planar polygon | Σ of signed fan triangles | exact |
//!
//! The caps use 1 − cos θ = sin²θ / (1 + cos θ), which keeps full relative
//! precision for tiny angles (where 1 − cos θ would round to 0).

use std::f64::consts::{PI, TAU};

use glam::DVec3;

use super::{area_to_solid_angle, cosine, finite, non_negative, positive, unit};
use crate::error::{Error, Result};

/// Ω = A cos α / r² \[sr\]: a small flat patch of area A \[m²\] at distance
/// r \[m\], its normal at α from the line of sight (first order in A / r²;
/// either side of the patch counts).
pub fn patch(area: f64, cos_alpha: f64, distance: f64) -> Result<f64> {
    let area = non_negative("area", area)?;
    let cos_alpha = cosine("cos_alpha", cos_alpha)?;
    let distance = positive("distance", distance)?;
    Ok(area_to_solid_angle(area, cos_alpha, distance * distance))
}

/// Ω = 2π (1 − cos θ) \[sr\], sin θ = R / d: a sphere of radius R \[m\] seen
/// from a point at distance d ≥ R \[m\] from its centre (the cap of its
/// cone of tangents; d = R gives 2π). An error if the point is inside.
pub fn sphere(radius: f64, distance: f64) -> Result<f64> {
    let sin_theta = sphere_sine(radius, distance)?;
    let cos_theta = ((1.0 - sin_theta) * (1.0 + sin_theta)).sqrt();
    Ok(cap(sin_theta, cos_theta))
}

/// Ω ≈ π R² / d² \[sr\]: the small-angle form of [`sphere`], the area of the
/// sphere's silhouette disk over d²; its relative error (1 − cos θ) / 2 is
/// below (R/d)².
pub fn sphere_small_angle(radius: f64, distance: f64) -> Result<f64> {
    Ok(PI * sphere_sine(radius, distance)?.powi(2))
}

/// sin θ = R / d for a sphere of radius R seen from distance d ≥ R.
pub(super) fn sphere_sine(radius: f64, distance: f64) -> Result<f64> {
    let radius = non_negative("radius", radius)?;
    let distance = positive("distance", distance)?;
    if distance < radius {
        return Err(Error::invalid(
            "distance",
            format!(
                "{distance} is out of range: the point is inside the sphere of radius {radius}"
            ),
        ));
    }
    Ok(radius / distance)
}

/// Ω = 2π (1 − d / √(d² + R²)) \[sr\]: a disk of radius R \[m\] seen from a
/// point on its axis at distance d \[m\] from its centre (d = 0 gives 2π).
pub fn disk_on_axis(radius: f64, distance: f64) -> Result<f64> {
    let radius = non_negative("radius", radius)?;
    let distance = non_negative("distance", distance)?;
    let hypotenuse = radius.hypot(distance);
    if radius == 0.0 {
        return Ok(0.0);
    }
    Ok(cap(radius / hypotenuse, distance / hypotenuse))
}

/// 2π (1 − cos θ) = 2π sin²θ / (1 + cos θ), for θ ∈ [0, π/2].
fn cap(sin_theta: f64, cos_theta: f64) -> f64 {
    TAU * sin_theta * sin_theta / (1.0 + cos_theta)
}

/// The finest rim sampling of [`disk`].
const DISK_MAX_POINTS: usize = 1 << 20;

/// Ω = ∫ dA cos θ / r² \[sr\] over a disk (centre \[m\], normal, radius R \[m\])
/// seen from any point \[m\].
///
/// Method: in polar coordinates about the foot of the perpendicular from
/// the point (height z above the plane), the radial integral of
/// z ρ dρ / (ρ² + z²)^{3/2} is done in closed form, which leaves the line
/// integral Ω = |∮ (1 − z/a) dψ| over the rim, with a the distance from the
/// point to a rim point and ψ the rim point's angle about the foot. With
/// the rim parametrised by its angle t about the centre (t = 0 nearest the
/// point) and ρ the point's distance from the axis,
/// dψ/dt = R (R − ρ cos t) / (a² − z²). When the point lies outside the
/// disk's cylinder and below 45° over its rim (ρ − R > z), ∮ dψ = 0 and
/// Ω = |∮ (z/a) dψ| instead, which avoids the cancellation of the two
/// nearly equal halves of the first form for a disk seen nearly edge-on.
///
/// Either integrand is smooth and periodic, so the trapezoidal rule
/// converges exponentially (Trefethen and Weideman, "The Exponentially
/// Convergent Trapezoidal Rule", SIAM Review 56(3), 2014), at a rate set by
/// the complex singularities near t = 0, which come close when the point
/// nears the rim. The periodic substitution tan(t/2) = κ tan(τ/2) spreads
/// that peak over many points; κ = (1 + 4Rρ / δ²)^(−1/4), δ the distance
/// from the point to the rim, balances the singularity's image against the
/// substitution's own, so the error falls as exp(−2N√(δ/2R)) or faster for
/// N points. N doubles from 16 until two estimates agree to 1e-13 of
/// ∫|integrand|: 1e-12 relative or better (against 30-digit quadrature),
/// also edge-on and down to about 1e-7 R from the rim. A point in the plane
/// gets the limit along the normal: 2π inside the disk, 0 outside and π on
/// the rim. An error if the estimates do not converge within 2^20 points
/// (a point within about 1e-8 R of the rim, but not on it).
pub fn disk(center: DVec3, normal: DVec3, radius: f64, point: DVec3) -> Result<f64> {
    let n = unit("normal", normal)?;
    let radius = non_negative("radius", radius)?;
    let w = finite("point", point)? - finite("center", center)?;
    if radius == 0.0 {
        return Ok(0.0);
    }
    let height = w.dot(n);
    let (z, rho) = (height.abs(), (w - height * n).length());
    let rim_distance_squared = (radius - rho).powi(2) + z * z;
    if rim_distance_squared == 0.0 {
        return Ok(PI); // on the rim: locally a half-plane
    }
    let outside = rho - radius > z;
    let kappa = (1.0 + 4.0 * radius * rho / rim_distance_squared).powf(-0.25);
    let integrand = |tau: f64| {
        let (sh, ch) = (0.5 * tau).sin_cos();
        let d = ch * ch + kappa * kappa * sh * sh; // κ / d = dt/dτ
        let s2 = kappa * kappa * sh * sh / d; // sin²(t/2)
        // a² − z² = (R − ρ)² + 4Rρ sin²(t/2); R − ρ cos t = R − ρ + 2ρ sin²(t/2).
        let planar2 = (radius - rho).powi(2) + 4.0 * radius * rho * s2;
        let a = (planar2 + z * z).sqrt();
        let cross = radius * (radius - rho + 2.0 * rho * s2);
        // (1 − z/a) / (a² − z²) = 1 / (a (a + z)).
        let f = if outside {
            z * cross / (a * planar2)
        } else {
            cross / (a * (a + z))
        };
        f * kappa / d
    };
    // Σ f and Σ |f| at τ = (k + offset) 2π / count, k < count.
    let samples = |offset: f64, count: usize| {
        let step = TAU / count as f64;
        (0..count)
            .map(|k| integrand((k as f64 + offset) * step))
            .fold((0.0, 0.0), |(s, s_abs), f| (s + f, s_abs + f.abs()))
    };
    let mut points = 16;
    let (mut sum, mut sum_abs) = samples(0.0, points);
    let mut omega = TAU * sum / points as f64;
    while points < DISK_MAX_POINTS {
        // Doubling the points adds the midpoints of the previous ones.
        let (s, s_abs) = samples(0.5, points);
        (sum, sum_abs, points) = (sum + s, sum_abs + s_abs, 2 * points);
        let refined = TAU * sum / points as f64;
        let converged = (refined - omega).abs() <= 1e-13 * TAU * sum_abs / points as f64;
        omega = refined;
        if converged && omega.is_finite() {
            return Ok(omega.abs());
        }
    }
    Err(Error::invalid(
        "point",
        format!(
            "{point} is out of range: at {:e} from the rim of the disk, too close for the integration to converge",
            rim_distance_squared.sqrt()
        ),
    ))
}

/// Ω ∈ [0, 2π] \[sr\]: a triangle seen from a point, exactly (Van Oosterom
/// and Strackee, "The Solid Angle of a Plane Triangle", IEEE Trans. Biomed.
/// Eng. 30(2), 1983):
/// tan(Ω/2) = |a·(b×c)| / (abc + (a·b)c + (a·c)b + (b·c)a),
/// with a, b, c the vectors from the point to the vertices \[m\] and a, b, c
/// their lengths, evaluated with atan2. A point in the triangle's plane sees
/// 0 (outside it) or 2π (inside it). Finite coordinates give a finite result.
pub fn triangle(vertices: [DVec3; 3], point: DVec3) -> f64 {
    let [a, b, c] = vertices.map(|v| v - point);
    signed_triangle(a, b, c).abs()
}

/// Ω \[sr\]: a planar polygon (vertices \[m\] in order, either orientation,
/// convex or not) seen from a point: the sum of the signed solid angles of
/// the triangles of its fan from the first vertex, whose overlaps outside a
/// non-convex polygon cancel. Fewer than three vertices give 0.
pub fn polygon(vertices: &[DVec3], point: DVec3) -> f64 {
    let Some((&first, rest)) = vertices.split_first() else {
        return 0.0;
    };
    let a = first - point;
    let signed: f64 = rest
        .windows(2)
        .map(|w| signed_triangle(a, w[0] - point, w[1] - point))
        .sum();
    signed.abs()
}

/// The Van Oosterom–Strackee solid angle with the sign of a·(b×c), the
/// orientation of the vertices a, b, c (relative to the point) about it.
fn signed_triangle(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    let numerator = a.dot(b.cross(c));
    let denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    2.0 * numerator.atan2(denominator)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::Rng;

    fn close(a: f64, b: f64, relative: f64) -> bool {
        (a - b).abs() <= relative * b.abs()
    }

    #[test]
    fn small_patch() {
        // 1 cm² at 2 m, tilted 60°: 1e-4 · ½ / 4.
        assert!(close(patch(1e-4, 0.5, 2.0).unwrap(), 1.25e-5, 1e-15));
        assert!(close(patch(1e-4, -0.5, 2.0).unwrap(), 1.25e-5, 1e-15));
        assert!(patch(1e-4, 1.5, 2.0).is_err());
        assert!(patch(1e-4, 0.5, 0.0).is_err());
        assert!(patch(-1e-4, 0.5, 2.0).is_err());
    }

    #[test]
    fn sphere_cap_limits_and_errors() {
        assert!(close(sphere(2.0, 2.0).unwrap(), TAU, 1e-15)); // on the surface
        assert_eq!(sphere(0.0, 2.0).unwrap(), 0.0);
        // sin θ = ½: 2π (1 − √3/2).
        assert!(close(
            sphere(1.0, 2.0).unwrap(),
            TAU * (1.0 - 0.75f64.sqrt()),
            1e-14
        ));
        // Tiny angles keep their precision, where 1 − cos θ rounds to 0.
        assert!(close(sphere(1.0, 1e9).unwrap(), PI * 1e-18, 1e-15));
        assert!(sphere(2.0, 1.0).is_err()); // inside
        assert!(sphere(-1.0, 1.0).is_err());
        assert!(sphere(1.0, f64::INFINITY).is_err());
        assert!(sphere_small_angle(2.0, 1.0).is_err());
    }

    #[test]
    fn cap_approaches_the_small_angle_form_within_r_over_d_squared() {
        let radius = 3.0;
        let mut previous = f64::INFINITY;
        for k in 0..60 {
            let d = radius * 1.01 * 1.4f64.powi(k);
            let cap = sphere(radius, d).unwrap();
            let small = sphere_small_angle(radius, d).unwrap();
            let relative = (cap - small).abs() / cap;
            assert!(relative < (radius / d).powi(2), "d = {d}: {relative}");
            assert!(relative <= previous);
            previous = relative;
        }
        assert!(previous < 1e-15);
    }

    #[test]
    fn the_sun_from_earth_and_mars() {
        let r_sun = 6.957e8;
        // The distances with the course's rounded values and half their last digit.
        for (d, course, half_digit) in [(1.496e11, 6.8e-5, 0.05e-5), (2.279e11, 2.93e-5, 0.005e-5)]
        {
            let omega = sphere(r_sun, d).unwrap();
            // By hand, to first order: Ω ≈ π (R/d)², relative error < (R/d)².
            let s = r_sun / d;
            let by_hand = PI * s * s;
            assert!((omega - by_hand).abs() < s * s * omega, "{omega} {by_hand}");
            // ... and to second order, π (R/d)² (1 + (R/d)²/4).
            assert!(close(omega, by_hand * (1.0 + s * s / 4.0), 1e-8));
            assert!((omega - course).abs() < half_digit, "{omega}");
        }
    }

    #[test]
    fn disk_on_its_axis() {
        assert!(close(disk_on_axis(1.0, 0.0).unwrap(), TAU, 1e-15));
        assert!(close(
            disk_on_axis(1.0, 1.0).unwrap(),
            TAU * (1.0 - 0.5f64.sqrt()),
            1e-14
        ));
        assert!(close(disk_on_axis(1.0, 1e9).unwrap(), PI * 1e-18, 1e-15));
        assert_eq!(disk_on_axis(0.0, 0.0).unwrap(), 0.0);
        assert!(disk_on_axis(-1.0, 1.0).is_err());
    }

    #[test]
    fn disk_integration_on_the_axis_and_in_its_plane() {
        let (center, normal, radius) =
            (DVec3::new(1.0, -2.0, 0.5), DVec3::new(2.0, -1.0, 2.0), 0.7);
        let n = normal.normalize();
        for d in [0.01, 0.3, 1.0, 5.0, 1e4] {
            let exact = disk_on_axis(radius, d).unwrap();
            for side in [1.0, -1.0] {
                let omega = disk(center, normal, radius, center + side * d * n).unwrap();
                assert!(close(omega, exact, 1e-12), "{d}: {omega} {exact}");
            }
        }
        let (u, _) = n.any_orthonormal_pair();
        assert!(close(
            disk(center, normal, radius, center + 0.5 * u).unwrap(),
            TAU,
            1e-12
        ));
        assert!(disk(center, normal, radius, center + 2.0 * u).unwrap() < 1e-12);
        assert!(disk(center, DVec3::ZERO, radius, DVec3::ZERO).is_err());
        assert!(disk(center, normal, -1.0, DVec3::ZERO).is_err());
        assert!(disk(center, normal, radius, DVec3::NAN).is_err());
    }

    #[test]
    fn disk_integration_matches_an_inscribed_4096_gon_off_axis() {
        // The inscribed regular N-gon misses area πR² − (N/2) R² sin(2π/N), in
        // slivers between radii R cos(π/N) and R, where the integrand of
        // Ω = ∫ z dA / r³ lies between z / r_max³ and z / r_min³.
        let (center, normal, radius) = (
            DVec3::new(0.3, -0.2, 0.5),
            DVec3::new(1.0, 2.0, 2.0) / 3.0,
            0.8,
        );
        let (u, v) = normal.any_orthonormal_pair();
        let n = 4096;
        let gon: Vec<DVec3> = (0..n)
            .map(|k| {
                let t = TAU * k as f64 / n as f64;
                center + radius * (t.cos() * u + t.sin() * v)
            })
            .collect();
        let missing = radius * radius * (PI - 0.5 * n as f64 * (TAU / n as f64).sin());
        let inner = radius * (PI / n as f64).cos();
        for (rho, z) in [
            (0.4, 0.56),
            (0.72, 0.24),
            (1.2, 0.4),
            (2.4, 1.6),
            (0.0, 3.0),
        ] {
            let point = center + rho * (0.6 * u + 0.8 * v) + z * normal;
            let deficit = disk(center, normal, radius, point).unwrap() - polygon(&gon, point);
            let r_min = z.hypot((inner - rho).max(rho - radius).max(0.0));
            let r_max = z.hypot(rho + radius);
            let (lo, hi) = (missing * z / r_max.powi(3), missing * z / r_min.powi(3));
            assert!(
                deficit >= lo - 1e-13 && deficit <= hi + 1e-13,
                "{rho} {z}: {lo} ≤ {deficit} ≤ {hi}"
            );
        }
    }

    #[test]
    fn disk_integration_near_the_rim() {
        // References from an independent 30-digit adaptive tanh-sinh
        // quadrature of the same rim integral (mpmath 1.3, split at t = 0 and
        // at 1e-12 ... 1): points above the rim of a unit disk at height z.
        for (z, reference) in [
            (1e-6, 3.141_576_758_637_693_6),
            (1e-8, 3.141_592_448_588_570_4),
        ] {
            let omega = disk(DVec3::ZERO, DVec3::Z, 1.0, DVec3::new(1.0, 0.0, z)).unwrap();
            assert!(close(omega, reference, 1e-12), "{z}: {omega}");
        }
        // Exactly on the rim: the limit along the normal, a half-plane's π.
        assert!(close(
            disk(DVec3::ZERO, DVec3::Z, 1.0, DVec3::X).unwrap(),
            PI,
            1e-15
        ));
        // Nearer than the integration can resolve: an error, not a guess.
        assert!(disk(DVec3::ZERO, DVec3::Z, 1.0, DVec3::new(1.0, 0.0, 1e-12)).is_err());
    }

    #[test]
    fn disk_integration_nearly_edge_on() {
        // References as above, for a unit disk seen from (ρ, 0, z), far or
        // low: Ω is small, the rim integrand must not cancel.
        for (rho, z, reference) in [
            (2.0, 1e-12, 5.417_318_486_132_803e-13),
            (100.0, 1e-3, 3.141_946_119_111_233_5e-9),
            (1e4, 1.0, 3.141_592_641_808_820_3e-12),
            (3.0, 1e-6, 1.327_982_038_186_099e-7),
            (10.0, 1e-3, 3.177_307_474_397_513_4e-6),
        ] {
            let omega = disk(DVec3::ZERO, DVec3::Z, 1.0, DVec3::new(rho, 0.0, z)).unwrap();
            assert!(close(omega, reference, 1e-12), "{rho} {z}: {omega}");
        }
    }

    #[test]
    fn triangle_closed_forms() {
        // One octant of the sphere: 4π/8.
        let octant = [DVec3::X, DVec3::Y, DVec3::Z];
        assert!(close(triangle(octant, DVec3::ZERO), PI / 2.0, 1e-15));
        // Seen edge-on (from a point in its plane, outside it): 0.
        let flat = [DVec3::ZERO, DVec3::X, DVec3::Y];
        assert_eq!(triangle(flat, DVec3::new(5.0, 0.0, 0.0)), 0.0);
        assert_eq!(triangle(flat, DVec3::new(-1.0, -2.0, 0.0)), 0.0);
        // In its plane and inside it: the limit from either side, 2π.
        assert!(close(triangle(flat, DVec3::new(0.2, 0.2, 0.0)), TAU, 1e-15));
        // A point at a vertex: finite.
        assert!(triangle(flat, DVec3::ZERO).is_finite());
    }

    /// The six faces of the cube [−1, 1]³, as quads.
    fn cube_faces() -> Vec<[DVec3; 4]> {
        let mut faces = Vec::new();
        for axis in 0..3 {
            for sign in [1.0, -1.0] {
                let n = sign * DVec3::AXES[axis];
                let (u, v) = (
                    DVec3::AXES[(axis + 1) % 3],
                    sign * DVec3::AXES[(axis + 2) % 3],
                );
                faces.push([n - u - v, n + u - v, n + u + v, n - u + v]);
            }
        }
        faces
    }

    #[test]
    fn cube_faces_from_the_centre_fill_the_sphere() {
        let mut total_quads = 0.0;
        let mut total_triangles = 0.0;
        for [a, b, c, d] in cube_faces() {
            let face = polygon(&[a, b, c, d], DVec3::ZERO);
            assert!(close(face, 4.0 * PI / 6.0, 1e-14), "{face}");
            total_quads += face;
            total_triangles += triangle([a, b, c], DVec3::ZERO) + triangle([a, c, d], DVec3::ZERO);
        }
        assert!((total_quads - 4.0 * PI).abs() < 1e-12);
        assert!((total_triangles - 4.0 * PI).abs() < 1e-12);
    }

    #[test]
    fn rectangle_over_a_corner_and_a_non_convex_polygon() {
        // A rectangle a × b at height h over one corner (Gardner's closed
        // form): Ω = atan(ab / (h √(a² + b² + h²))).
        let corner = |a: f64, b: f64, h: f64| (a * b / (h * (a * a + b * b + h * h).sqrt())).atan();
        let (a, b, h) = (2.0, 3.0, 1.5);
        let rect = [
            DVec3::ZERO,
            DVec3::new(a, 0.0, 0.0),
            DVec3::new(a, b, 0.0),
            DVec3::new(0.0, b, 0.0),
        ];
        let eye = DVec3::new(0.0, 0.0, h);
        assert!(close(polygon(&rect, eye), corner(a, b, h), 1e-14));
        // The L-shape [−1, 1]² minus the quadrant (0, 1]², seen from above its
        // re-entrant corner: three unit squares over a corner. For h = 1 each
        // is atan(1/√3) = π/6. Every fan (from each vertex, both orientations)
        // must agree, though some fan triangles lie outside the shape.
        let mut shape: Vec<DVec3> = [
            (1.0, 0.0),
            (0.0, 0.0),
            (0.0, 1.0),
            (-1.0, 1.0),
            (-1.0, -1.0),
            (1.0, -1.0),
        ]
        .map(|(x, y)| DVec3::new(x, y, 0.0))
        .to_vec();
        let exact = 3.0 * corner(1.0, 1.0, 1.0);
        assert!(close(exact, PI / 2.0, 1e-15));
        for _ in 0..2 {
            for _ in 0..shape.len() {
                let omega = polygon(&shape, DVec3::Z);
                assert!(close(omega, exact, 1e-14), "{omega}");
                shape.rotate_left(1);
            }
            shape.reverse();
        }
        assert_eq!(polygon(&shape[..2], DVec3::Z), 0.0);
        assert_eq!(polygon(&[], DVec3::Z), 0.0);
    }

    #[test]
    fn triangles_agree_with_monte_carlo_hit_counting() {
        // Directions uniform on the sphere; a direction d hits the triangle
        // iff it is a positive combination of a, b, c, i.e. d·(b×c), d·(c×a)
        // and d·(a×b) all have the sign of a·(b×c). Ω ≈ 4π hits / n, with
        // standard deviation 4π √(p (1 − p) / n), p = Ω / 4π.
        let mut rng = Rng::new(7);
        let mut uniform = move || (rng.u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        let n = 1_000_000;
        for _ in 0..100 {
            let mut vertex = || {
                DVec3::new(
                    2.0 * uniform() - 1.0,
                    2.0 * uniform() - 1.0,
                    2.0 * uniform() - 1.0,
                )
            };
            let (a, b, c) = (vertex(), vertex(), vertex());
            let omega = triangle([a, b, c], DVec3::ZERO);
            let (bc, ca, ab) = (b.cross(c), c.cross(a), a.cross(b));
            let sign = a.dot(bc).signum();
            let hits = (0..n)
                .filter(|_| {
                    let z = 1.0 - 2.0 * uniform();
                    let (s, co) = (TAU * uniform()).sin_cos();
                    let r = (1.0 - z * z).max(0.0).sqrt();
                    let d = DVec3::new(r * co, r * s, z);
                    d.dot(bc) * sign >= 0.0 && d.dot(ca) * sign >= 0.0 && d.dot(ab) * sign >= 0.0
                })
                .count();
            let estimate = 4.0 * PI * hits as f64 / n as f64;
            let p = omega / (4.0 * PI);
            let sigma = 4.0 * PI * (p * (1.0 - p) / n as f64).sqrt();
            assert!(
                (estimate - omega).abs() <= 4.0 * sigma,
                "{omega} {estimate} σ = {sigma}"
            );
        }
    }
}
