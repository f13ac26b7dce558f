//! `illum compare-images A B`: per-channel statistics of image A against the
//! reference B, for validating a render against another renderer's (see
//! `scripts/validate-mitsuba.sh`).
//!
//! Both images are linear float RGB, OpenEXR (`.exr`) or portable float map
//! (`.pfm`, `PF` colour or `Pf` grey, either byte order). For each channel c
//! over the N pixels where both images are finite:
//!
//! - mean_A, mean_B: the plain means;
//! - rel_mean_diff = (mean_A − mean_B)/mean_B;
//! - z = mean(d)/(s_d/√N), d = A − B per pixel, s_d its sample standard
//!   deviation: |z| ≲ 3 means the means agree within the noise;
//! - rmse = √(mean(d²)) and rel_rmse = rmse/mean_B.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Result, anyhow};

use illum::film::Image;

use crate::BadInput;

#[derive(clap::Args)]
pub struct Args {
    /// The image under test (.exr or .pfm, linear RGB).
    a: PathBuf,
    /// The reference image (.exr or .pfm, linear RGB), the same size as A.
    b: PathBuf,
    /// Write a false-colour image of the per-pixel relative difference of
    /// the channel averages, (Ā − B̄)/max(B̄, 0.01·mean B̄): black where
    /// equal, red where A is brighter, blue where A is darker, full colour
    /// at ±RANGE; green marks non-finite pixels. PNG.
    #[arg(long, value_name = "OUT.png")]
    diff: Option<PathBuf>,
    /// Relative difference shown at full colour in the --diff image.
    #[arg(
        long,
        value_name = "RANGE",
        default_value_t = 0.1,
        allow_negative_numbers = true
    )]
    diff_range: f64,
    /// Exit with code 1 when any channel's |rel_mean_diff| exceeds T.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    tol: Option<f64>,
    /// Print machine-readable JSON instead of text.
    #[arg(long)]
    json: bool,
}

/// The statistics of one channel.
#[derive(Clone, Copy, Debug, Default)]
struct Channel {
    mean_a: f64,
    mean_b: f64,
    /// None when mean_B is 0 and mean_A is not.
    rel_mean_diff: Option<f64>,
    /// None when every pixel difference is the same non-zero value.
    z: Option<f64>,
    rmse: f64,
    rel_rmse: Option<f64>,
}

struct Comparison {
    width: usize,
    height: usize,
    /// Pixels used: finite in both images.
    used: usize,
    /// Pixels skipped: non-finite in either image.
    skipped: usize,
    channels: [Channel; 3],
    /// RMSE over all three channels.
    rmse_all: f64,
}

const NAMES: [&str; 3] = ["R", "G", "B"];

pub fn run(args: Args) -> Result<()> {
    if !(args.diff_range.is_finite() && args.diff_range > 0.0) {
        return Err(BadInput(format!(
            "--diff-range {}: must be a positive number",
            args.diff_range
        ))
        .into());
    }
    if let Some(t) = args.tol
        && !(t.is_finite() && t >= 0.0)
    {
        return Err(BadInput(format!("--tol {t}: must be a number ≥ 0")).into());
    }
    let a = read_image(&args.a)?;
    let b = read_image(&args.b)?;
    if (a.width, a.height) != (b.width, b.height) {
        return Err(BadInput(format!(
            "the images differ in size: {} is {}x{}, {} is {}x{}",
            args.a.display(),
            a.width,
            a.height,
            args.b.display(),
            b.width,
            b.height
        ))
        .into());
    }
    let c = compare(&a, &b);
    if c.used == 0 {
        return Err(BadInput("no pixel is finite in both images".into()).into());
    }
    if let Some(out) = &args.diff {
        write_diff(&a, &b, args.diff_range, out)?;
    }
    if args.json {
        outln!("{}", to_json(&args, &c));
    } else {
        out!("{}", to_text(&args, &c));
    }
    if let Some(t) = args.tol {
        let worst = c
            .channels
            .iter()
            .zip(NAMES)
            .map(|(ch, n)| (ch.rel_mean_diff.map_or(f64::INFINITY, f64::abs), n))
            .fold((0.0, "R"), |m, x| if x.0 > m.0 { x } else { m });
        if worst.0 > t {
            return Err(anyhow!(
                "|rel_mean_diff| of {} is {} > --tol {t}",
                worst.1,
                worst.0
            ));
        }
    }
    Ok(())
}

fn compare(a: &Image, b: &Image) -> Comparison {
    let mut n = 0usize;
    let (mut sa, mut sb, mut sd, mut sdd) = ([0f64; 3], [0f64; 3], [0f64; 3], [0f64; 3]);
    for (pa, pb) in a.pixels.iter().zip(&b.pixels) {
        if !pa.iter().chain(pb).all(|v| v.is_finite()) {
            continue;
        }
        n += 1;
        for c in 0..3 {
            let (x, y) = (pa[c] as f64, pb[c] as f64);
            sa[c] += x;
            sb[c] += y;
            sd[c] += x - y;
            sdd[c] += (x - y) * (x - y);
        }
    }
    let nf = n.max(1) as f64;
    let channels = std::array::from_fn(|c| {
        let (mean_a, mean_b) = (sa[c] / nf, sb[c] / nf);
        let mean_d = sd[c] / nf;
        let rmse = (sdd[c] / nf).sqrt();
        let rel = |v: f64| {
            if mean_b != 0.0 {
                Some(v / mean_b)
            } else if v == 0.0 {
                Some(0.0)
            } else {
                None
            }
        };
        // Sample variance of d, then the standard error of its mean.
        let var = if n > 1 {
            ((sdd[c] - nf * mean_d * mean_d) / (nf - 1.0)).max(0.0)
        } else {
            0.0
        };
        let se = (var / nf).sqrt();
        let z = if se > 0.0 {
            Some(mean_d / se)
        } else if mean_d == 0.0 {
            Some(0.0)
        } else {
            None
        };
        Channel {
            mean_a,
            mean_b,
            rel_mean_diff: rel(mean_a - mean_b),
            z,
            rmse,
            rel_rmse: rel(rmse),
        }
    });
    Comparison {
        width: a.width,
        height: a.height,
        used: n,
        skipped: a.pixels.len() - n,
        channels,
        rmse_all: (sdd.iter().sum::<f64>() / (3.0 * nf)).sqrt(),
    }
}

fn to_text(args: &Args, c: &Comparison) -> String {
    let opt = |v: Option<f64>, f: &dyn Fn(f64) -> String| v.map_or("n/a".into(), f);
    let row = |label: &str, f: &dyn Fn(&Channel) -> String| {
        let cells: String = c
            .channels
            .iter()
            .map(|ch| format!("{:>12}", f(ch)))
            .collect();
        format!("{label:<14}{cells}")
    };
    let lines = [
        format!("A: {}", args.a.display()),
        format!("B: {} (reference)", args.b.display()),
        format!(
            "size: {}x{}  pixels used: {}  non-finite pixels skipped: {}",
            c.width, c.height, c.used, c.skipped
        ),
        format!("{:<14}{:>12}{:>12}{:>12}", "channel", "R", "G", "B"),
        row("mean_A", &|ch| format!("{:.6}", ch.mean_a)),
        row("mean_B", &|ch| format!("{:.6}", ch.mean_b)),
        row("rel_mean_diff", &|ch| {
            opt(ch.rel_mean_diff, &|v| format!("{:+.3}%", 100.0 * v))
        }),
        row("z", &|ch| opt(ch.z, &|v| format!("{v:+.2}"))),
        format!(
            "{}   (all channels {:.6})",
            row("rmse", &|ch| format!("{:.6}", ch.rmse)),
            c.rmse_all
        ),
        row("rel_rmse", &|ch| {
            opt(ch.rel_rmse, &|v| format!("{:.3}%", 100.0 * v))
        }),
    ];
    lines.map(|l| l + "\n").concat()
}

fn to_json(args: &Args, c: &Comparison) -> String {
    let num = |v: Option<f64>| v.map_or("null".into(), |v| format!("{v:e}"));
    let channels: Vec<String> = c
        .channels
        .iter()
        .zip(NAMES)
        .map(|(ch, n)| {
            format!(
                "    \"{n}\": {{\"mean_a\": {}, \"mean_b\": {}, \"rel_mean_diff\": {}, \"z\": {}, \"rmse\": {}, \"rel_rmse\": {}}}",
                num(Some(ch.mean_a)),
                num(Some(ch.mean_b)),
                num(ch.rel_mean_diff),
                num(ch.z),
                num(Some(ch.rmse)),
                num(ch.rel_rmse),
            )
        })
        .collect();
    format!(
        "{{\n  \"a\": {},\n  \"b\": {},\n  \"width\": {},\n  \"height\": {},\n  \"pixels_used\": {},\n  \"pixels_skipped\": {},\n  \"rmse_all\": {},\n  \"channels\": {{\n{}\n  }}\n}}",
        json_string(&args.a.display().to_string()),
        json_string(&args.b.display().to_string()),
        c.width,
        c.height,
        c.used,
        c.skipped,
        num(Some(c.rmse_all)),
        channels.join(",\n"),
    )
}

fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for ch in s.chars() {
        match ch {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn write_diff(a: &Image, b: &Image, range: f64, out: &Path) -> Result<()> {
    let avg = |p: &[f32; 3]| (p[0] as f64 + p[1] as f64 + p[2] as f64) / 3.0;
    let finite = |p: &[f32; 3]| p.iter().all(|v| v.is_finite());
    let (sum, n) = b
        .pixels
        .iter()
        .filter(|p| finite(p))
        .fold((0.0, 0usize), |(s, n), p| (s + avg(p), n + 1));
    let floor = (0.01 * sum / n.max(1) as f64).max(f64::MIN_POSITIVE);
    let mut bytes = Vec::with_capacity(3 * a.pixels.len());
    for (pa, pb) in a.pixels.iter().zip(&b.pixels) {
        if !(finite(pa) && finite(pb)) {
            bytes.extend([0, 255, 0]);
            continue;
        }
        let rel = (avg(pa) - avg(pb)) / avg(pb).max(floor);
        let t = (rel / range).clamp(-1.0, 1.0);
        // Gamma 2.2, so that small differences stay visible.
        let code = (255.0 * t.abs().powf(1.0 / 2.2)).round() as u8;
        bytes.extend(if t >= 0.0 { [code, 0, 0] } else { [0, 0, code] });
    }
    let png = illum::film::encode_png(a.width as u32, a.height as u32, bytes)
        .map_err(|e| anyhow!("the diff image: {e}"))?;
    illum::film::write_bytes(out, &png)?;
    Ok(())
}

/// Reads an EXR or PFM file as linear RGB; errors are `BadInput`.
fn read_image(path: &Path) -> Result<Image> {
    illum::film::read_image(path).map_err(|m| BadInput(m).into())
}
