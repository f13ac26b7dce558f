//! `illum radiometry`: the radiometric quantities of the course, computed by
//! the library's `illum::radiometry` and printed with their units.

use std::f64::consts::PI;
use std::path::PathBuf;

use anyhow::Result;
use glam::DVec3;
use illum::radiometry::{irradiance, solid_angle};

use crate::args::parse_magnitude;
use crate::plot::{Chart, Series};

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
    /// Print machine-readable JSON instead of text.
    #[arg(long, global = true)]
    json: bool,
}

#[derive(clap::Subcommand)]
enum Command {
    /// The course's sun example: the irradiance the sun delivers on Earth and Mars.
    Sun(SunArgs),
    /// The solid angle an object subtends at a point [sr].
    #[command(subcommand)]
    SolidAngle(SolidAngle),
    /// The irradiance a source delivers to a surface element [W/m²].
    #[command(subcommand)]
    Irradiance(Irradiance),
    /// Write a figure of docs/radiometry.md (SVG or PNG).
    Figure(FigureArgs),
}

#[derive(clap::Args)]
struct SunArgs {
    /// Radiance of the sun's surface L [W/(m² sr)].
    #[arg(long, value_parser = parse_magnitude, default_value_t = 2.05e7)]
    radiance: f64,
    /// Radius of the sun R [m].
    #[arg(long, default_value_t = 6.957e8)]
    radius: f64,
    /// Mean distance sun–Earth [m].
    #[arg(long, default_value_t = 1.496e11)]
    earth_distance: f64,
    /// Mean distance sun–Mars [m].
    #[arg(long, default_value_t = 2.279e11)]
    mars_distance: f64,
    /// Zenith angle of the sun [degrees]: the receiving surface gets E cos θ.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    zenith: f64,
}

#[derive(clap::Subcommand)]
enum SolidAngle {
    /// A sphere of radius R at distance d (centre): 2π(1 − cos θ), sin θ = R/d.
    Sphere {
        #[arg(long)]
        radius: f64,
        #[arg(long)]
        distance: f64,
    },
    /// A disk of radius R whose centre is at distance d along its axis, seen
    /// from a point moved sideways by OFFSET (exact on the axis, else by
    /// numerical integration).
    Disk {
        #[arg(long)]
        radius: f64,
        #[arg(long)]
        distance: f64,
        #[arg(long, default_value_t = 0.0)]
        offset: f64,
    },
    /// A planar polygon seen from a point (Van Oosterom–Strackee, exact).
    Polygon {
        /// The vertices in order, as x,y,z (at least three).
        #[arg(long = "vertex", value_name = "X,Y,Z", value_parser = parse_point, required = true, allow_hyphen_values = true)]
        vertices: Vec<DVec3>,
        /// The point the polygon is seen from.
        #[arg(long, value_name = "X,Y,Z", value_parser = parse_point, default_value = "0,0,0", allow_hyphen_values = true)]
        from: DVec3,
    },
    /// A small patch of area A at distance r, tilted by α: A cos α / r².
    Patch {
        #[arg(long)]
        area: f64,
        #[arg(long)]
        distance: f64,
        /// Angle α between the patch normal and the direction to the point [degrees].
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        angle: f64,
    },
}

#[derive(clap::Subcommand)]
enum Irradiance {
    /// A uniform sky of radiance L over the whole hemisphere: E = π L.
    Sky {
        #[arg(long, value_parser = parse_magnitude)]
        radiance: f64,
    },
    /// A uniform disk of radiance L and angular radius θ on the normal: E = π L sin² θ.
    Disk {
        #[arg(long, value_parser = parse_magnitude)]
        radiance: f64,
        /// Angular radius θ [degrees].
        #[arg(long)]
        angular_radius: f64,
    },
    /// A uniform sphere of radiance L, radius R, centre at distance d on the normal: E = π L (R/d)².
    Sphere {
        #[arg(long, value_parser = parse_magnitude)]
        radiance: f64,
        #[arg(long)]
        radius: f64,
        #[arg(long)]
        distance: f64,
    },
    /// A uniform rectangle a × b parallel to the surface at height h, one corner on the normal.
    Rectangle {
        #[arg(long, value_parser = parse_magnitude)]
        radiance: f64,
        #[arg(long)]
        width: f64,
        #[arg(long)]
        depth: f64,
        #[arg(long)]
        height: f64,
    },
    /// A point source of intensity I at distance d, at angle θ from the normal: E = I cos θ / d².
    Point {
        /// Intensity I [W/sr].
        #[arg(long, value_parser = parse_magnitude)]
        intensity: f64,
        #[arg(long)]
        distance: f64,
        /// Angle θ between the normal and the direction to the source [degrees].
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        angle: f64,
    },
}

#[derive(clap::Args)]
struct FigureArgs {
    /// Which figure.
    #[arg(value_enum)]
    name: Figure,
    /// Output file, .svg or .png.
    #[arg(short, long)]
    output: PathBuf,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Figure {
    /// Relative error of the small-angle solid angle π R²/d² of a sphere against the exact cap, over d/R.
    SmallAngleError,
    /// Irradiance of the sun on Earth and Mars against the zenith angle.
    SunZenith,
}

fn parse_point(s: &str) -> Result<DVec3, String> {
    crate::args::parse_triple(s).map(DVec3::from)
}

/// Named values with units, printed as text or as one JSON object.
#[derive(Default)]
struct Report {
    rows: Vec<(String, f64, &'static str, String)>,
}

impl Report {
    fn add(&mut self, key: &str, value: f64, unit: &'static str, label: impl Into<String>) {
        self.rows.push((key.to_owned(), value, unit, label.into()));
    }

    fn print(&self, json: bool) -> anyhow::Result<()> {
        if json {
            let body: Vec<String> = self
                .rows
                .iter()
                .map(|(k, v, _, _)| format!("  \"{k}\": {v:e}"))
                .collect();
            outln!("{{\n{}\n}}", body.join(",\n"));
            return Ok(());
        }
        let width = self
            .rows
            .iter()
            .map(|r| r.3.chars().count())
            .max()
            .unwrap_or(0);
        for (_, v, unit, label) in &self.rows {
            outln!(
                "{}",
                format!("{label:<width$}  {} {unit}", format_value(*v)).trim_end()
            );
        }
        Ok(())
    }
}

/// Five significant digits, in plain notation where that stays short.
fn format_value(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if v.abs() < 1e-2 || v.abs() >= 1e6 {
        return format!("{v:.4e}");
    }
    let decimals = (4 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.decimals$}")
}

pub fn run(args: Args) -> Result<()> {
    let mut r = Report::default();
    match args.command {
        Command::Sun(a) => sun(&a, &mut r, args.json)?,
        Command::SolidAngle(c) => solid_angle_command(c, &mut r)?,
        Command::Irradiance(c) => irradiance_command(c, &mut r)?,
        Command::Figure(f) => return figure(&f),
    }
    r.print(args.json)
}

fn sun(a: &SunArgs, r: &mut Report, json: bool) -> Result<()> {
    let zenith = check_angle("--zenith", a.zenith, 90.0)?;
    let l = a.radiance;
    let cos_z = zenith.to_radians().cos();
    if !json {
        outln!("The sun example: E = L · Ω (course: cos θ = 1, sun in the zenith)");
        outln!(
            "L = {} W/(m² sr), R_sun = {} m, zenith angle θ = {zenith}°\n",
            format_value(l),
            format_value(a.radius)
        );
    }
    r.add("radiance", l, "W/(m² sr)", "radiance L");
    for (key, name, course_omega, d) in [
        ("earth", "Earth", 6.7e-5, a.earth_distance),
        ("mars", "Mars", 2.92e-5, a.mars_distance),
    ] {
        let small = solid_angle::sphere_small_angle(a.radius, d)?;
        let cap = solid_angle::sphere(a.radius, d)?;
        let exact = irradiance::sphere_source(l, a.radius, d)?;
        r.add(
            &format!("{key}_course_solid_angle"),
            course_omega,
            "sr",
            format!("{name}: course's Ω"),
        );
        r.add(
            &format!("{key}_course_irradiance"),
            l * course_omega,
            "W/m²",
            format!("{name}: E = L·Ω (course's Ω)"),
        );
        r.add(
            &format!("{key}_distance"),
            d,
            "m",
            format!("{name}: distance d"),
        );
        r.add(
            &format!("{key}_solid_angle_small"),
            small,
            "sr",
            format!("{name}: Ω = πR²/d² (small angle)"),
        );
        r.add(
            &format!("{key}_solid_angle_cap"),
            cap,
            "sr",
            format!("{name}: Ω = 2π(1 − cos θ) (exact cap)"),
        );
        r.add(
            &format!("{key}_solid_angle_relative_difference"),
            (small - cap) / cap,
            "",
            format!("{name}: (small − cap) / cap"),
        );
        r.add(
            &format!("{key}_irradiance_small"),
            l * small,
            "W/m²",
            format!("{name}: E = L·Ω (small-angle Ω)"),
        );
        r.add(
            &format!("{key}_irradiance_cap"),
            l * cap,
            "W/m²",
            format!("{name}: E = L·Ω (cap Ω)"),
        );
        r.add(
            &format!("{key}_irradiance_exact"),
            exact,
            "W/m²",
            format!("{name}: E = π L sin²θ (exact ∫ L cos dω)"),
        );
        r.add(
            &format!("{key}_irradiance_at_zenith"),
            exact * cos_z,
            "W/m²",
            format!("{name}: E cos θ at θ = {zenith}°"),
        );
    }
    Ok(())
}

fn check_angle(name: &str, deg: f64, max: f64) -> Result<f64> {
    if !deg.is_finite() || deg.abs() > max {
        return Err(illum::Error::invalid(name, format!("{deg}°: must be within ±{max}°")).into());
    }
    Ok(deg)
}

fn solid_angle_command(c: SolidAngle, r: &mut Report) -> Result<()> {
    match c {
        SolidAngle::Sphere { radius, distance } => {
            r.add(
                "solid_angle",
                solid_angle::sphere(radius, distance)?,
                "sr",
                "Ω = 2π(1 − cos θ)",
            );
            r.add(
                "solid_angle_small_angle",
                solid_angle::sphere_small_angle(radius, distance)?,
                "sr",
                "Ω ≈ πR²/d²",
            );
        }
        SolidAngle::Disk {
            radius,
            distance,
            offset,
        } => {
            let omega = if offset == 0.0 {
                solid_angle::disk_on_axis(radius, distance)?
            } else {
                solid_angle::disk(
                    DVec3::new(0.0, 0.0, distance),
                    DVec3::Z,
                    radius,
                    DVec3::new(offset, 0.0, 0.0),
                )?
            };
            r.add("solid_angle", omega, "sr", "Ω");
        }
        SolidAngle::Polygon { vertices, from } => {
            if vertices.len() < 3 {
                return Err(illum::Error::invalid(
                    "--vertex",
                    "a polygon needs at least three vertices",
                )
                .into());
            }
            r.add(
                "solid_angle",
                solid_angle::polygon(&vertices, from),
                "sr",
                "Ω",
            );
        }
        SolidAngle::Patch {
            area,
            distance,
            angle,
        } => {
            let angle = check_angle("--angle", angle, 90.0)?;
            r.add(
                "solid_angle",
                solid_angle::patch(area, angle.to_radians().cos(), distance)?,
                "sr",
                "Ω = A cos α / r²",
            );
        }
    }
    Ok(())
}

fn irradiance_command(c: Irradiance, r: &mut Report) -> Result<()> {
    let e = match c {
        Irradiance::Sky { radiance } => irradiance::uniform_sky(radiance),
        Irradiance::Disk {
            radiance,
            angular_radius,
        } => irradiance::disk_source(
            radiance,
            check_angle("--angular-radius", angular_radius, 90.0)?.to_radians(),
        )?,
        Irradiance::Sphere {
            radiance,
            radius,
            distance,
        } => irradiance::sphere_source(radiance, radius, distance)?,
        Irradiance::Rectangle {
            radiance,
            width,
            depth,
            height,
        } => irradiance::rectangle(radiance, width, depth, height)?,
        Irradiance::Point {
            intensity,
            distance,
            angle,
        } => {
            let angle = check_angle("--angle", angle, 180.0)?;
            irradiance::point_source(intensity, distance, angle.to_radians().cos())?
        }
    };
    r.add("irradiance", e, "W/m²", "E");
    Ok(())
}

fn figure(f: &FigureArgs) -> Result<()> {
    let chart = match f.name {
        Figure::SmallAngleError => {
            // d/R from 1.01 to 10^4, log-spaced.
            let points: Vec<(f64, f64)> = (0..=200)
                .map(|i| 1.01f64 * (1e4f64 / 1.01).powf(i as f64 / 200.0))
                .map(|q| {
                    let cap = solid_angle::sphere(1.0, q).expect("valid");
                    let small = solid_angle::sphere_small_angle(1.0, q).expect("valid");
                    (q, (small - cap).abs() / cap)
                })
                .collect();
            let bound = points.iter().map(|&(q, _)| (q, 1.0 / (q * q))).collect();
            Chart {
                title: "Solid angle of a sphere: small-angle πR²/d² against the exact cap".into(),
                x_label: "distance / radius, d/R".into(),
                y_label: "relative error |πR²/d² − 2π(1 − cos θ)| / 2π(1 − cos θ)".into(),
                log_x: true,
                log_y: true,
                series: vec![
                    Series {
                        label: "relative error".into(),
                        points,
                    },
                    Series {
                        label: "(R/d)²".into(),
                        points: bound,
                    },
                ],
            }
        }
        Figure::SunZenith => {
            let series = [("Earth", 1.496e11), ("Mars", 2.279e11)]
                .into_iter()
                .map(|(name, d)| {
                    let e = irradiance::sphere_source(2.05e7, 6.957e8, d).expect("valid");
                    let points = (0..=90)
                        .map(|z| (z as f64, e * (z as f64 * PI / 180.0).cos()))
                        .collect();
                    Series {
                        label: format!("{name}, E cos θ"),
                        points,
                    }
                })
                .collect();
            Chart {
                title: "Irradiance from the sun against its zenith angle".into(),
                x_label: "zenith angle θ [degrees]".into(),
                y_label: "irradiance E [W/m²]".into(),
                log_x: false,
                log_y: false,
                series,
            }
        }
    };
    crate::plot::save(&chart.to_svg(), &f.output)?;
    Ok(())
}
