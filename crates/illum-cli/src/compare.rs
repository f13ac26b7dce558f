//! `illum compare SCENE --shading flat,gouraud,phong -o cmp.png`: the same
//! scene rendered in several variants, side by side with labels — the
//! course's comparison figure of the three shading methods, and the same
//! across lighting models (`--model`) and renderers (`--renderer`).
//!
//! The variants are every combination of the lists given (also
//! `--interpolation perspective,screen`, `--shadows off,on`,
//! `--max-depth 1,2,3,8`). `--model NAME`
//! replaces every material's lighting model by NAME with the material's own
//! colour (its ambient reflectance r_a) as the diffuse colour and these
//! defaults: Phong and Blinn–Phong (course form) r_s = 0.5, m = 40;
//! Cook–Torrance a dielectric (n = 1.5) of roughness 0.2; emission kept.

use std::path::{Path, PathBuf};

use anyhow::Result;
use base64::prelude::{BASE64_STANDARD, Engine as _};

use crate::BadInput;
use crate::args::{parse_choices, parse_names};
use crate::plot::{save_at, svg_open};
use illum::brdf::Brdf;
use illum::scene::{self, RendererKind, Scene};
use illum::spectrum::Rgb;

#[derive(clap::Args)]
pub struct Args {
    /// Scene file; without it, the built-in default scene.
    scene: Option<PathBuf>,
    /// Shading methods of the rasterizer, comma-separated: flat, gouraud,
    /// phong (implies --renderer raster unless given).
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    shading: Vec<String>,
    /// Lighting models, comma-separated: lambert, phong, blinn-phong,
    /// cook-torrance, mirror.
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    model: Vec<String>,
    /// Renderers, comma-separated: direct, path, raster.
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    renderer: Vec<String>,
    /// The rasterizer's interpolation, comma-separated: perspective, screen
    /// (implies --renderer raster unless given).
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    interpolation: Vec<String>,
    /// Longest paths in segments, comma-separated, e.g. 1,2,3,8 (the path
    /// tracer's bounces).
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    max_depth: Vec<String>,
    /// The rasterizer's shadow maps, comma-separated: off, on (implies
    /// --renderer raster unless given).
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    shadows: Vec<String>,
    /// Output: .png (one pixel per rendered pixel) or .svg.
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
    /// Size of each panel, WIDTHxHEIGHT (default: the scene's).
    #[arg(long, value_name = "WxH", value_parser = crate::render::parse_resolution)]
    res: Option<(u32, u32)>,
    /// Samples per pixel (default: the scene's).
    #[arg(long, value_name = "N")]
    spp: Option<u32>,
    /// Exposure in stops.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    exposure: f32,
}

/// One panel: its label and the scene to render.
struct Variant {
    label: String,
    scene: Scene,
}

pub fn run(args: Args) -> Result<()> {
    let base = match &args.scene {
        Some(p) => scene::load(p)?,
        None => scene::default_scene()?,
    };
    let mut base = base;
    if let Some((w, h)) = args.res {
        base.camera = base.camera.with_resolution(w, h)?;
    }
    if let Some(spp) = args.spp {
        if spp == 0 || spp > scene::MAX_SPP {
            return Err(BadInput(format!("--spp {spp}: must be in 1..={}", scene::MAX_SPP)).into());
        }
        base.settings.spp = spp;
    }
    let variants = variants(&base, &args)?;
    if variants.is_empty() {
        return Err(BadInput("give at least one of --shading, --model, --renderer".into()).into());
    }
    let (w, h) = (base.camera.width, base.camera.height);
    let scale = args.exposure.exp2();
    let mut panels = Vec::new();
    for v in &variants {
        crate::render::check_memory(&v.scene)?;
        let (film, stats) = illum::render::render(&v.scene, &|_, _| {})?;
        let mut img = image::RgbImage::new(w, h);
        for (i, p) in film.pixels().iter().enumerate() {
            let px = [p.r, p.g, p.b].map(|c| illum::film::encode_8bit(c, scale, None));
            img.put_pixel(i as u32 % w, i as u32 / w, image::Rgb(px));
        }
        let mut png = Vec::new();
        img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)?;
        eprintln!("{}: {:.3} s", v.label, stats.elapsed.as_secs_f64());
        panels.push((v.label.clone(), png));
    }
    save_at(&figure(w, h, &panels), &args.output, 1.0)
}

/// The panels in a row, each with its label above.
fn figure(w: u32, h: u32, panels: &[(String, Vec<u8>)]) -> String {
    use std::fmt::Write;
    let (gap, top) = (8.0, 30.0);
    let width = panels.len() as f64 * (w as f64 + gap) + gap;
    let height = h as f64 + top + gap;
    let mut s = svg_open(width, height, "", 14);
    for (k, (label, png)) in panels.iter().enumerate() {
        let x = gap + k as f64 * (w as f64 + gap);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="middle" font-size="15">{}</text>"#,
            x + w as f64 / 2.0,
            top - 9.0,
            label
        );
        let _ = writeln!(
            s,
            r#"<image x="{x}" y="{top}" width="{w}" height="{h}" style="image-rendering:pixelated" href="data:image/png;base64,{}"/>"#,
            BASE64_STANDARD.encode(png)
        );
    }
    s.push_str("</svg>\n");
    s
}

fn variants(base: &Scene, args: &Args) -> Result<Vec<Variant>> {
    let renderers = parse_choices("renderer", &args.renderer).map_err(BadInput)?;
    let shadings = parse_choices("shading", &args.shading).map_err(BadInput)?;
    let interpolations = parse_choices("interpolation", &args.interpolation).map_err(BadInput)?;
    let shadows = parse_names(
        "shadows",
        &args.shadows,
        |s| match s {
            "off" => Some(false),
            "on" => Some(true),
            _ => None,
        },
        &["off", "on"],
    )
    .map_err(BadInput)?;
    let depths = parse_names(
        "max-depth",
        &args.max_depth,
        |s| s.parse::<u32>().ok().filter(|d| (1..=1024).contains(d)),
        &["1..=1024"],
    )
    .map_err(BadInput)?;
    let models: Vec<Option<&str>> = if args.model.is_empty() {
        vec![None]
    } else {
        args.model.iter().map(|m| Some(m.as_str())).collect()
    };
    if args.renderer.is_empty()
        && args.shading.is_empty()
        && args.model.is_empty()
        && args.interpolation.is_empty()
        && args.shadows.is_empty()
        && args.max_depth.is_empty()
    {
        return Ok(Vec::new());
    }
    // Every combination of the lists, the first list outermost.
    let mut out = vec![(base.clone(), Vec::new())];
    out = expand(out, &renderers, |scene, r| {
        scene.settings.renderer = r;
        Ok(<&str>::from(r).to_string())
    })?;
    out = expand(out, &shadings, |scene, s| {
        scene.settings.raster.shading = s;
        Ok(format!("{} shading", <&str>::from(s)))
    })?;
    out = expand(out, &interpolations, |scene, i| {
        scene.settings.raster.interpolation = i;
        Ok(format!("{} interpolation", <&str>::from(i)))
    })?;
    out = expand(out, &shadows, |scene, on| {
        scene.settings.raster.shadows = on;
        Ok(if on { "shadow maps" } else { "no shadows" }.to_string())
    })?;
    out = expand(out, &depths, |scene, d| {
        scene.settings.trace.max_depth = d;
        Ok(format!("max_depth {d}"))
    })?;
    out = expand(out, &models, |scene, m| {
        replace_models(scene, m)?;
        Ok(m.to_string())
    })?;
    // The rasterizer's options imply the rasterizer.
    let raster_options =
        !(args.shading.is_empty() && args.interpolation.is_empty() && args.shadows.is_empty());
    Ok(out
        .into_iter()
        .map(|(mut scene, label)| {
            if args.renderer.is_empty() && raster_options {
                scene.settings.renderer = RendererKind::Raster;
            }
            if scene.settings.renderer == RendererKind::Raster {
                scene.settings.spectral = false;
            }
            Variant {
                label: label.join(" · "),
                scene,
            }
        })
        .collect())
}

/// Each panel of `panels` once for every option (`None`: as it is), the
/// option applied by `apply`, which names it for the label.
fn expand<T: Copy>(
    panels: Vec<(Scene, Vec<String>)>,
    options: &[Option<T>],
    apply: impl Fn(&mut Scene, T) -> Result<String>,
) -> Result<Vec<(Scene, Vec<String>)>> {
    let mut out = Vec::with_capacity(panels.len() * options.len());
    for (scene, label) in &panels {
        for option in options {
            let (mut scene, mut label) = (scene.clone(), label.clone());
            if let Some(v) = option {
                label.push(apply(&mut scene, *v)?);
            }
            out.push((scene, label));
        }
    }
    Ok(out)
}

/// Every material's model replaced by `name` with the material's colour.
fn replace_models(scene: &mut Scene, name: &str) -> Result<()> {
    for m in &mut scene.materials {
        let c = m.model.ambient_reflectance();
        let c = if c.is_black() { Rgb::gray(0.5) } else { c };
        let colour = format!("[{}, {}, {}]", c.r, c.g, c.b);
        let snippet = match name {
            "lambert" => format!(r#"model = "lambert", reflectance = {colour}"#),
            "phong" | "blinn-phong" => {
                format!(
                    r#"model = "{name}", diffuse = {colour}, ambient = {colour}, specular = 0.5, exponent = 40"#
                )
            }
            "cook-torrance" => {
                format!(
                    r#"model = "cook-torrance", diffuse = {colour}, ior = 1.5, roughness = 0.2"#
                )
            }
            "mirror" => r#"model = "mirror""#.to_string(),
            other => {
                return Err(BadInput(format!(
                    "--model {other}: expected one of: {}",
                    illum::brdf::MODEL_NAMES.join(", ")
                ))
                .into());
            }
        };
        m.model = scene::parse_material(&snippet, Path::new("--model"))?.model;
    }
    Ok(())
}
