//! `illum render`.

use std::io::IsTerminal;
use std::path::PathBuf;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::BadInput;
use crate::args::parse_choice;
use illum::film::{self, OutputOptions, Part};
use illum::render::{Progressive, Stop};
use illum::scene::{self, MAX_SPP, RendererKind, Scene};
use std::time::Duration;

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (TOML, see docs/scene-format.md). Without it, the built-in
    /// default scene is rendered.
    scene: Option<PathBuf>,
    /// Output image; the format follows the extension: .png (8-bit sRGB),
    /// .exr or .pfm (linear float RGB). Default: the scene's [render] output,
    /// else the scene file's name with .png, in the current directory.
    #[arg(short, long, value_name = "OUT")]
    output: Option<PathBuf>,
    /// Samples per pixel (overrides [render] spp).
    #[arg(long, value_name = "N")]
    spp: Option<u32>,
    /// Image size as WIDTHxHEIGHT, e.g. 1280x720 (overrides [camera] resolution).
    #[arg(long, value_name = "WxH", value_parser = parse_resolution)]
    res: Option<(u32, u32)>,
    /// Random seed (overrides [render] seed); the same seed gives the same image.
    #[arg(long, value_name = "S")]
    seed: Option<u64>,
    /// Render spectrally (three hero wavelengths per sample) instead of in
    /// RGB (overrides [render] spectral).
    #[arg(long)]
    spectral: bool,
    /// Renderer: direct (ray traced local illumination), path (the path
    /// tracer: global illumination) or raster (the software rasterizer)
    /// (overrides [render] renderer).
    #[arg(long, value_name = "NAME")]
    renderer: Option<String>,
    /// Render only part I of N (0 ≤ I < N; bands of whole tile rows, top to
    /// bottom) into an .exr that `illum merge` assembles; the merged image is
    /// bit-identical to the whole render.
    #[arg(long, value_name = "I/N", value_parser = parse_part)]
    tile: Option<Part>,
    /// Render progressively for at most this many seconds, then write the
    /// image of the samples taken (Ctrl-C does the same at any time).
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    time_limit: Option<f64>,
    /// Save the exact accumulation to FILE.exr every --checkpoint-interval
    /// seconds and at the end (also after Ctrl-C or --time-limit), for --resume.
    #[arg(long, value_name = "FILE.exr")]
    checkpoint: Option<PathBuf>,
    /// Seconds between checkpoints.
    #[arg(long, value_name = "SECONDS", default_value_t = 60.0, value_parser = parse_seconds)]
    checkpoint_interval: f64,
    /// Continue the render saved in FILE.exr by --checkpoint: the result has
    /// the bits of an uninterrupted render. The checkpoint must be of the
    /// same scene and settings (renderer, spp, seed, sampler, colour mode,
    /// resolution, part; its fingerprint is checked), else exit 2.
    #[arg(long, value_name = "FILE.exr")]
    resume: Option<PathBuf>,
    /// Random numbers: independent or sobol (overrides [render] sampler).
    #[arg(long, value_name = "NAME")]
    sampler: Option<String>,
    /// The rasterizer's polygon shading: flat, gouraud or phong (overrides
    /// [render] shading).
    #[arg(long, value_name = "MODE")]
    shading: Option<String>,
    /// The rasterizer's interpolation: perspective or screen (affine)
    /// (overrides [render] interpolation).
    #[arg(long, value_name = "MODE")]
    interpolation: Option<String>,
    /// Worker threads; default: one per core. The image does not depend on it.
    #[arg(long, value_name = "T", value_parser = crate::args::parse_threads)]
    threads: Option<usize>,
    /// Exposure in stops for PNG output: pixel values are scaled by 2^EV.
    #[arg(
        long,
        value_name = "EV",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    exposure: f32,
    /// Dither PNG output instead of rounding (removes banding in gradients).
    #[arg(long)]
    dither: bool,
}

fn parse_seconds(s: &str) -> Result<f64, String> {
    s.trim()
        .parse::<f64>()
        .ok()
        .filter(|t| t.is_finite() && *t > 0.0 && *t < 1e9)
        .ok_or_else(|| format!("`{s}` is not a positive number of seconds"))
}

fn parse_part(s: &str) -> Result<Part, String> {
    let (i, n) = s.split_once('/').ok_or("expected I/N, e.g. 0/4")?;
    let num = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("`{v}` is not a whole number"))
    };
    let (index, count) = (num(i)?, num(n)?);
    if count == 0 || index >= count {
        return Err(format!("{index}/{count}: need 0 ≤ I < N"));
    }
    Ok(Part { index, count })
}

pub fn parse_resolution(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = crate::args::parse_pair(s)?;
    scene::check_resolution(w, h)?;
    Ok((w, h))
}

fn apply_overrides(scene: &mut Scene, args: &Args) -> Result<()> {
    if let Some(spp) = args.spp {
        if spp == 0 || spp > MAX_SPP {
            return Err(BadInput(format!("--spp {spp}: must be in 1..={MAX_SPP}")).into());
        }
        scene.settings.spp = spp;
    }
    if let Some((w, h)) = args.res {
        scene.camera = scene.camera.with_resolution(w, h)?;
    }
    if let Some(seed) = args.seed {
        scene.settings.seed = seed;
    }
    if args.spectral {
        scene.settings.spectral = true;
    }
    if let Some(r) = &args.renderer {
        scene.settings.renderer = parse_choice("renderer", r).map_err(BadInput)?;
    }
    if let Some(s) = &args.sampler {
        scene.settings.sampler = parse_choice("sampler", s).map_err(BadInput)?;
    }
    if let Some(s) = &args.shading {
        scene.settings.raster.shading = parse_choice("shading", s).map_err(BadInput)?;
    }
    if let Some(i) = &args.interpolation {
        scene.settings.raster.interpolation = parse_choice("interpolation", i).map_err(BadInput)?;
    }
    Ok(())
}

fn output_path(args: &Args, scene: &Scene) -> PathBuf {
    if let Some(o) = &args.output {
        return o.clone();
    }
    if let Some(o) = &scene.settings.output {
        return o.clone();
    }
    match &args.scene {
        Some(p) => PathBuf::from(p.file_stem().unwrap_or_default()).with_extension("png"),
        None => PathBuf::from("illum.png"),
    }
}

/// An error if a render of `scene` would take more memory than the system
/// has available ([`illum::render::check_memory`]; no check where the
/// system does not say).
pub fn check_memory(scene: &Scene) -> illum::Result<()> {
    match memory_available() {
        Some(available) => illum::render::check_memory(scene, available),
        None => Ok(()),
    }
}

/// The memory the system can give without swapping [bytes]: MemAvailable
/// of /proc/meminfo (None where there is none, as on other systems).
fn memory_available() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kib = info
        .lines()
        .find_map(|l| l.strip_prefix("MemAvailable:"))?
        .trim()
        .strip_suffix("kB")?
        .trim()
        .parse::<u64>()
        .ok()?;
    Some(kib * 1024)
}

pub fn run(args: Args) -> Result<()> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .context("cannot start worker threads")?;
    pool.install(|| render(&args))
}

fn render(args: &Args) -> Result<()> {
    let mut scene = match &args.scene {
        Some(path) => scene::load(path)?,
        None => scene::default_scene()?,
    };
    apply_overrides(&mut scene, args)?;
    if scene.settings.renderer == RendererKind::Path && !scene.ambient.intensity.is_black() {
        eprintln!(
            "warning: the path tracer ignores the ambient light: it computes the interreflection the ambient term stands in for"
        );
    }
    check_memory(&scene)?;
    let out = output_path(args, &scene);
    let (w, h) = (scene.camera.width, scene.camera.height);

    let bar = ProgressBar::with_draw_target(
        Some(w as u64 * h as u64),
        if std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] [{wide_bar}] {percent:>3}% ETA {eta}",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    if args.tile.is_some() && film::extension(&out).as_deref() != Some("exr") {
        return Err(BadInput(format!(
            "{}: with --tile the output must be an .exr (for illum merge)",
            out.display()
        ))
        .into());
    }
    if let Some(path) = &args.checkpoint
        && film::extension(path).as_deref() != Some("exr")
    {
        return Err(BadInput(format!(
            "{}: --checkpoint writes OpenEXR: the file must end in .exr",
            path.display()
        ))
        .into());
    }
    let part = args.tile.unwrap_or(Part::WHOLE);
    let stop = Stop {
        time_limit: args.time_limit.map(Duration::from_secs_f64),
        interrupted: &crate::interrupt::requested,
    };
    // What a checkpoint belongs to; a resume must match it: the scene and
    // every setting that changes the image (its fingerprint), and the part.
    let identity = if args.resume.is_some() || args.checkpoint.is_some() {
        format!(
            "illum checkpoint spp={} seed={} part={}/{} res={w}x{h} scene={:016x}",
            scene.settings.spp,
            scene.settings.seed,
            part.index,
            part.count,
            scene.fingerprint()
        )
    } else {
        String::new()
    };
    let resume = match &args.resume {
        Some(path) => {
            let (film, found) = film::read_checkpoint(path, (w, h)).map_err(BadInput)?;
            if found != identity {
                return Err(BadInput(format!(
                    "{}: a checkpoint of another render (`{found}`, this one is `{identity}`)",
                    path.display()
                ))
                .into());
            }
            Some(film)
        }
        None => None,
    };
    let save = |film: &film::Film| {
        if let Some(path) = &args.checkpoint
            && let Err(e) = film::write_checkpoint(film, path, &identity)
        {
            eprintln!("warning: {e}");
        }
    };
    let options = Progressive {
        part,
        stop,
        resume: resume.as_ref(),
        checkpoint: args.checkpoint.as_ref().map(|_| {
            (
                Duration::from_secs_f64(args.checkpoint_interval),
                &save as _,
            )
        }),
    };
    crate::interrupt::install();
    let (film, stats) = illum::render::render_progressive(&scene, &options, &|done, total| {
        bar.set_length(total);
        bar.set_position(done);
    })?;
    if let Some(path) = &args.checkpoint {
        film::write_checkpoint(&film, path, &identity).map_err(BadInput)?;
    }
    bar.finish_and_clear();

    match args.tile {
        Some(part) => film::write_part(&film, &out, part, scene.fingerprint())?,
        None => film::write(
            &film,
            &out,
            &OutputOptions {
                exposure: args.exposure,
                dither: args.dither,
            },
        )?,
    }
    let scene_name = args
        .scene
        .as_ref()
        .map_or("built-in default scene".into(), |p| p.display().to_string());
    let speed = match scene.settings.renderer {
        RendererKind::Raster => format!(
            "raster, {} shading",
            <&str>::from(scene.settings.raster.shading)
        ),
        RendererKind::Direct | RendererKind::Path => {
            format!("{:.2} Mrays/s", stats.rays_per_second() / 1e6)
        }
    };
    let mut summary = format!(
        "rendered {scene_name}: {w}x{h}, {} spp{}, {:.3} s, {speed} -> {}",
        scene.settings.spp,
        if scene.settings.spectral {
            ", spectral"
        } else {
            ""
        },
        stats.elapsed.as_secs_f64(),
        out.display(),
    );
    let (y0, y1) = args.tile.unwrap_or(Part::WHOLE).rows(h);
    let wanted = w as u64 * (y1 - y0) as u64 * scene.settings.spp as u64;
    if stats.samples < wanted {
        summary.push_str(&format!(
            " (stopped early: {} of {wanted} samples, {:.1} spp on average)",
            stats.samples,
            stats.samples as f64 / (w as u64 * (y1 - y0) as u64) as f64
        ));
    }
    if let Some(part) = args.tile {
        summary.push_str(&format!(
            " (part {}/{}: rows {y0}..{y1})",
            part.index, part.count
        ));
    }
    if film.rejected > 0 {
        summary.push_str(&format!(
            " ({} non-finite samples discarded)",
            film.rejected
        ));
    }
    eprintln!("{summary}");
    Ok(())
}
