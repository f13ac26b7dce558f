//! `illum brdf`: evaluate, measure and plot the lighting models.

use std::f32::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};

use anyhow::Result;
use illum::brdf::{Brdf, Model};
use illum::geometry::Vec3;
use illum::params::Spec;
use illum::scene;

use crate::BadInput;
use crate::plot::{Chart, Heatmap, Polar, Series};

#[derive(clap::Subcommand)]
pub enum Command {
    /// f_r(wi, wo) [1/sr] for direction pairs in the local frame (z = N), as CSV `r,g,b`.
    Eval(EvalArgs),
    /// Directional albedo ∫ f_r(wi, wo) cos θ_i dω_i against the view angle θ_o (the white furnace).
    Albedo(AlbedoArgs),
    /// Polar plot of f_r in the plane of incidence, several materials overlaid (SVG or PNG).
    Plot(PlotArgs),
    /// Heat map of f_r · cos θ_o over the hemisphere for one incidence direction (SVG or PNG).
    Heatmap(HeatmapArgs),
    /// Render a sphere of each material under a fixed studio light (the
    /// preview of docs/lighting-models.md), side by side, to an image.
    Sphere(SphereArgs),
    /// Every parameter of a model (or of all): type, range, default, unit
    /// and meaning, as a table or as JSON.
    Params(ParamsArgs),
}

#[derive(clap::Args)]
pub struct ParamsArgs {
    /// The model (lambert, mirror, phong, blinn-phong, cook-torrance); all if not given.
    model: Option<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
pub struct HeatmapArgs {
    #[command(flatten)]
    materials: Materials,
    /// Incidence angle θ_i [degrees] of the light (coming from −x).
    #[arg(long, default_value_t = 45.0)]
    incidence: f32,
    /// Output file, .svg or .png.
    #[arg(short, long)]
    output: PathBuf,
}

#[derive(clap::Args)]
pub struct SphereArgs {
    #[command(flatten)]
    materials: Materials,
    /// Size of each sphere's square image in pixels.
    #[arg(long, default_value_t = 256)]
    size: u32,
    /// Samples per pixel.
    #[arg(long, default_value_t = 16)]
    spp: u32,
    /// Exposure in stops for PNG output.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    exposure: f32,
    /// Output image (.png, .exr or .pfm).
    #[arg(short, long)]
    output: PathBuf,
}

/// Where the materials come from.
#[derive(clap::Args)]
struct Materials {
    /// A material as the keys of a scene file's [[material]] table, e.g.
    /// 'model = "cook-torrance", conductor = "Cu", roughness = 0.2'
    /// (`illum brdf params` lists each model's keys). Repeatable.
    #[arg(long = "material", value_name = "TOML")]
    inline: Vec<String>,
    /// A scene file to take materials from, with --name.
    #[arg(long, requires = "names")]
    scene: Option<PathBuf>,
    /// The name of a material in --scene. Repeatable.
    #[arg(long = "name", value_name = "NAME")]
    names: Vec<String>,
}

impl Materials {
    /// (label, model) for every material given.
    fn load(&self) -> Result<Vec<(String, Model)>> {
        let mut out = Vec::new();
        for (i, m) in self.inline.iter().enumerate() {
            let mat = scene::parse_material(m, Path::new(&format!("--material #{}", i + 1)))?;
            // Labelled by its name if it has one, else by its keys.
            let label = if mat.name == scene::INLINE_MATERIAL {
                m.trim().trim_matches(['{', '}']).trim().to_owned()
            } else {
                mat.name
            };
            out.push((label, mat.model));
        }
        if let Some(path) = &self.scene {
            let s = scene::load(path)?;
            for name in &self.names {
                let m = s
                    .materials
                    .iter()
                    .find(|m| &m.name == name)
                    .ok_or_else(|| {
                        let known: Vec<&str> =
                            s.materials.iter().map(|m| m.name.as_str()).collect();
                        BadInput(format!(
                            "{}: no material named `{name}` (defined: {})",
                            path.display(),
                            known.join(", ")
                        ))
                    })?;
                out.push((name.clone(), m.model.clone()));
            }
        }
        if out.is_empty() {
            return Err(BadInput(
                "give a material: --material '<TOML keys>' or --scene FILE --name NAME".into(),
            )
            .into());
        }
        Ok(out)
    }
}

#[derive(clap::Args)]
pub struct EvalArgs {
    #[command(flatten)]
    materials: Materials,
    /// A CSV file of rows wi_x,wi_y,wi_z,wo_x,wo_y,wo_z (local frame; normalized on reading; `#` comments and a header line allowed).
    #[arg(long, conflicts_with_all = ["wi", "wo"])]
    pairs: Option<PathBuf>,
    /// One incident direction L (towards the light), x,y,z.
    #[arg(long, value_parser = parse_direction, allow_hyphen_values = true, requires = "wo")]
    wi: Option<Vec3>,
    /// One outgoing direction V (towards the viewer), x,y,z.
    #[arg(long, value_parser = parse_direction, allow_hyphen_values = true, requires = "wi")]
    wo: Option<Vec3>,
}

#[derive(clap::Args)]
pub struct AlbedoArgs {
    #[command(flatten)]
    materials: Materials,
    /// View angles θ_o [degrees], comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 85.0])]
    angles: Vec<f32>,
    /// Monte Carlo samples per angle (the model's own importance sampling).
    #[arg(long, default_value_t = 100_000, value_parser = clap::value_parser!(u64).range(1..))]
    samples: u64,
    /// Also write a chart of the albedo (luminance) against θ_o (.svg or .png).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct PlotArgs {
    #[command(flatten)]
    materials: Materials,
    /// Incidence angles θ_i [degrees] of the light, comma-separated; one panel each.
    #[arg(long, value_delimiter = ',', default_values_t = [30.0, 60.0])]
    incidence: Vec<f32>,
    /// Plot f_r · cos θ_o (the reflected radiance per unit irradiance) instead of f_r.
    #[arg(long)]
    cos: bool,
    /// Output file, .svg or .png.
    #[arg(short, long)]
    output: PathBuf,
}

/// `x,y,z` of any finite size, normalized (in f64, after dividing by the
/// largest component, so that neither 1e308 nor 1e-320 loses it).
fn parse_direction(s: &str) -> Result<Vec3, String> {
    let v = glam::DVec3::from(crate::args::parse_triple(s)?);
    let largest = v.abs().max_element();
    if largest == 0.0 {
        return Err("a direction must not be zero".into());
    }
    Ok((v / largest).normalize().as_vec3())
}

pub fn run(cmd: Command) -> Result<()> {
    match cmd {
        Command::Eval(a) => eval(a),
        Command::Albedo(a) => albedo(a),
        Command::Plot(a) => plot(a),
        Command::Heatmap(a) => heatmap(a),
        Command::Sphere(a) => sphere(a),
        Command::Params(a) => params(a),
    }
}

fn params(a: ParamsArgs) -> Result<()> {
    let specs: Vec<&Spec> = match &a.model {
        None => illum::brdf::MODELS.iter().map(|m| m.spec).collect(),
        Some(name) => {
            let m = illum::brdf::model_spec(name).ok_or_else(|| {
                BadInput(format!(
                    "unknown model `{name}`; expected one of: {}",
                    illum::brdf::MODEL_NAMES.join(", ")
                ))
            })?;
            vec![m.spec]
        }
    };
    if a.json {
        let json: Vec<_> = specs.iter().map(|s| crate::params::json(s)).collect();
        let json = match &a.model {
            Some(_) => json.into_iter().next().expect("one spec"),
            None => serde_json::Value::Array(json),
        };
        outln!("{}", serde_json::to_string_pretty(&json)?);
    } else {
        let tables: Vec<String> = specs.iter().map(|s| crate::params::table(s)).collect();
        out!("{}", tables.join("\n"));
    }
    Ok(())
}

fn eval(a: EvalArgs) -> Result<()> {
    let materials = a.materials.load()?;
    if materials.len() != 1 {
        return Err(BadInput("eval takes exactly one material".into()).into());
    }
    let model = &materials[0].1;
    let pairs: Vec<(Vec3, Vec3)> = match (&a.pairs, a.wi, a.wo) {
        (Some(path), _, _) => read_pairs(path)?,
        (None, Some(wi), Some(wo)) => vec![(wi, wo)],
        _ => return Err(BadInput("give --pairs FILE.csv or --wi x,y,z --wo x,y,z".into()).into()),
    };
    outln!("r,g,b");
    for (wi, wo) in pairs {
        let f = model.eval(wi, wo);
        outln!("{},{},{}", f.r, f.g, f.b);
    }
    Ok(())
}

fn read_pairs(path: &Path) -> Result<Vec<(Vec3, Vec3)>> {
    let text = illum::files::read_text(path)?;
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let values: Result<Vec<f32>, _> =
            line.split(',').map(|c| c.trim().parse::<f32>()).collect();
        let values = match values {
            Ok(v) => v,
            Err(_) if out.is_empty() && n == 0 => continue, // a header line
            Err(_) => {
                return Err(BadInput(format!(
                    "{}:{}: not six numbers: `{line}`",
                    path.display(),
                    n + 1
                ))
                .into());
            }
        };
        let bad = |what: &str| BadInput(format!("{}:{}: {what}", path.display(), n + 1));
        let [a, b, c, d, e, f] = values[..] else {
            return Err(bad("expected wi_x,wi_y,wi_z,wo_x,wo_y,wo_z").into());
        };
        let wi = Vec3::new(a, b, c)
            .try_normalize()
            .ok_or_else(|| bad("wi is zero or not finite"))?;
        let wo = Vec3::new(d, e, f)
            .try_normalize()
            .ok_or_else(|| bad("wo is zero or not finite"))?;
        out.push((wi, wo));
    }
    Ok(out)
}

fn albedo(a: AlbedoArgs) -> Result<()> {
    let materials = a.materials.load()?;
    if let Some(bad) = a.angles.iter().find(|t| !(0.0..90.0).contains(*t)) {
        return Err(BadInput(format!("--angles: {bad}° is not in [0, 90)")).into());
    }
    outln!("material,theta_o_deg,r,g,b,standard_error");
    let mut series = Vec::new();
    for (label, model) in &materials {
        let mut points = Vec::new();
        for &deg in &a.angles {
            let t = deg.to_radians();
            let wo = Vec3::new(t.sin(), 0.0, t.cos());
            let (m, err) = illum::brdf::directional_albedo(model, wo, a.samples, 5);
            outln!(
                "\"{}\",{deg},{:.6},{:.6},{:.6},{err:.2e}",
                label.replace('"', "'"),
                m[0],
                m[1],
                m[2]
            );
            points.push((deg as f64, 0.2126 * m[0] + 0.7152 * m[1] + 0.0722 * m[2]));
        }
        series.push(Series {
            label: label.clone(),
            points,
        });
    }
    if let Some(path) = &a.plot {
        let chart = Chart {
            title: "Directional albedo (white furnace)".into(),
            x_label: "view angle θ_o [degrees]".into(),
            y_label: "albedo ∫ f_r cos θ_i dω_i (luminance)".into(),
            log_x: false,
            log_y: false,
            series,
        };
        crate::plot::save(&chart.to_svg(), path)?;
    }
    Ok(())
}

fn plot(a: PlotArgs) -> Result<()> {
    let materials = a.materials.load()?;
    if let Some(bad) = a.incidence.iter().find(|t| !(0.0..90.0).contains(*t)) {
        return Err(BadInput(format!("--incidence: {bad}° is not in [0, 90)")).into());
    }
    let panels = a
        .incidence
        .iter()
        .map(|&deg| {
            let ti = deg.to_radians();
            // The light comes from −x; the mirror direction points to +x.
            let wi = Vec3::new(-ti.sin(), 0.0, ti.cos());
            let series = materials
                .iter()
                .map(|(label, model)| {
                    let points = (0..=360)
                        .map(|k| {
                            let to = -FRAC_PI_2 + k as f32 / 360.0 * std::f32::consts::PI;
                            let wo = Vec3::new(to.sin(), 0.0, to.cos().max(0.0));
                            let f = model.eval(wi, wo).luminance() * if a.cos { wo.z } else { 1.0 };
                            (to as f64, f as f64)
                        })
                        .collect();
                    Series {
                        label: label.clone(),
                        points,
                    }
                })
                .collect();
            (deg, series)
        })
        .collect();
    let what = if a.cos {
        "f_r · cos θ_o"
    } else {
        "f_r [1/sr]"
    };
    let svg = Polar {
        title: format!("{what} in the plane of incidence"),
        panels,
    }
    .to_svg();
    crate::plot::save(&svg, &a.output)?;
    Ok(())
}

fn heatmap(a: HeatmapArgs) -> Result<()> {
    let materials = a.materials.load()?;
    if !(0.0..90.0).contains(&a.incidence) {
        return Err(BadInput(format!("--incidence: {}° is not in [0, 90)", a.incidence)).into());
    }
    let ti = a.incidence.to_radians();
    let wi = Vec3::new(-ti.sin(), 0.0, ti.cos());
    const N: usize = 96;
    // The hemisphere seen from above (orthographic: x = sin θ cos φ, y = sin θ sin φ).
    let panels = materials
        .iter()
        .map(|(label, model)| {
            let values = (0..N * N)
                .map(|i| {
                    let (x, y) = ((i % N) as f32 + 0.5, (i / N) as f32 + 0.5);
                    let (x, y) = (2.0 * x / N as f32 - 1.0, 1.0 - 2.0 * y / N as f32);
                    let r2 = x * x + y * y;
                    (r2 < 1.0).then(|| {
                        let wo = Vec3::new(x, y, (1.0 - r2).sqrt());
                        (model.eval(wi, wo).luminance() * wo.z) as f64
                    })
                })
                .collect();
            (label.clone(), values)
        })
        .collect();
    let map = Heatmap {
        title: format!(
            "f_r · cos θ_o over the hemisphere, θ_i = {}° (light from the left)",
            a.incidence
        ),
        size: N,
        panels,
    };
    crate::plot::save(&map.to_svg(), &a.output)?;
    Ok(())
}

fn sphere(a: SphereArgs) -> Result<()> {
    use illum::geometry::Sphere;
    use illum::light::{AmbientLight, PointLight, Source};
    use illum::scene::{Camera, Geometry, Material, Object, RenderSettings, Scene};
    use illum::spectrum::Spectrum;

    let materials = a.materials.load()?;
    scene::check_resolution(a.size, a.size).map_err(BadInput)?;
    if a.spp == 0 || a.spp > scene::MAX_SPP {
        return Err(BadInput(format!(
            "--spp {}: must be in 1..={}",
            a.spp,
            scene::MAX_SPP
        ))
        .into());
    }
    let n = materials.len() as u32;
    let mut film = illum::film::Film::new(a.size * n, a.size);
    for (i, (_, model)) in materials.iter().enumerate() {
        let camera = Camera::new(
            Vec3::new(0.0, 0.6, 4.2),
            Vec3::new(0.0, -0.05, 0.0),
            Vec3::Y,
            32.0,
            a.size,
            a.size,
        )?;
        let settings = RenderSettings {
            spp: a.spp,
            ..RenderSettings::default()
        };
        let material = Material {
            name: "preview".into(),
            model: model.clone(),
            emission: Spectrum::BLACK,
            two_sided: true,
        };
        let floor = Material {
            name: "floor".into(),
            model: Model::Lambert(illum::brdf::Lambert {
                reflectance: Spectrum::gray(0.35),
            }),
            emission: Spectrum::BLACK,
            two_sided: true,
        };
        let lights = vec![
            Source::Point(PointLight {
                position: Vec3::new(-3.0, 4.0, 4.0),
                intensity: Spectrum::gray(40.0),
                attenuation: None,
            }),
            Source::Point(PointLight {
                position: Vec3::new(3.5, 1.5, 2.5),
                intensity: Spectrum::gray(8.0),
                attenuation: None,
            }),
        ];
        let objects = vec![
            Object {
                geometry: Geometry::Sphere(Sphere {
                    center: Vec3::ZERO,
                    radius: 1.0,
                }),
                material: 0,
            },
            Object {
                geometry: Geometry::Mesh(illum::geometry::Mesh::quad(
                    Vec3::new(-10.0, -1.0, 10.0),
                    Vec3::new(20.0, 0.0, 0.0),
                    Vec3::new(0.0, 0.0, -20.0),
                )),
                material: 1,
            },
        ];
        let ambient = AmbientLight {
            intensity: Spectrum::gray(0.04),
        };
        let scene = Scene::new(
            camera,
            settings,
            vec![material, floor],
            lights,
            ambient,
            objects,
        );
        let (tile, _) = illum::render::render(&scene, &|_, _| {})?;
        film.merge_tile(i as u32 * a.size, 0, &tile);
    }
    illum::film::write(
        &film,
        &a.output,
        &illum::film::OutputOptions {
            exposure: a.exposure,
            dither: false,
        },
    )?;
    eprintln!("wrote {}", a.output.display());
    Ok(())
}
