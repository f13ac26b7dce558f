//! `illum merge PART... -o OUT`: assembles the parts that `illum render
//! --tile I/N` wrote into one image, bit-identical to a single render.
//! Every part must be there exactly once, all of one image size and N, and
//! of one render (the scene's fingerprint, in each part's layer name).

use std::path::PathBuf;

use anyhow::Result;

use crate::BadInput;
use illum::film::Part;
use illum::film::{self, Film, Image, OutputOptions};
use illum::spectrum::Rgb;

#[derive(clap::Args)]
pub struct Args {
    /// The part files (.exr written with --tile I/N), in any order.
    #[arg(required = true)]
    parts: Vec<PathBuf>,
    /// The merged image (.exr, .pfm or .png).
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
}

pub fn run(args: Args) -> Result<()> {
    let mut parts: Vec<(Part, u64, Image, &PathBuf)> = Vec::new();
    for path in &args.parts {
        let img = film::read_image(path).map_err(BadInput)?;
        let (part, render) = img
            .name
            .as_deref()
            .and_then(Part::from_layer_name)
            .ok_or_else(|| {
                BadInput(format!(
                    "{}: not a part written by illum render --tile",
                    path.display()
                ))
            })?;
        parts.push((part, render, img, path));
    }
    let (first, render0, img0, path0) = &parts[0];
    let (w, h, n) = (img0.width, img0.height, first.count);
    let mut seen = vec![None::<&PathBuf>; n as usize];
    for (p, render, img, path) in &parts {
        if p.count != n || (img.width, img.height) != (w, h) || render != render0 {
            return Err(BadInput(format!(
                "{}: part {}/{} of a {}x{} image of render {render:016x} does not go with {} (part {}/{} of {w}x{h} of render {render0:016x}): the parts must come from one scene and the same settings",
                path.display(),
                p.index,
                p.count,
                img.width,
                img.height,
                path0.display(),
                first.index,
                n
            ))
            .into());
        }
        if let Some(other) = seen[p.index as usize].replace(path) {
            return Err(BadInput(format!(
                "part {}/{n} given twice: {} and {}",
                p.index,
                other.display(),
                path.display()
            ))
            .into());
        }
    }
    if let Some(missing) = seen.iter().position(Option::is_none) {
        return Err(BadInput(format!("part {missing}/{n} is missing")).into());
    }
    let mut merged = Film::new(w as u32, h as u32);
    for (p, _, img, _) in &parts {
        let (y0, y1) = p.rows(h as u32);
        for y in y0..y1 {
            for x in 0..w as u32 {
                let [r, g, b] = img.pixels[y as usize * w + x as usize];
                merged.add_sample(x, y, Rgb::new(r, g, b));
            }
        }
    }
    film::write(&merged, &args.output, &OutputOptions::default())?;
    eprintln!("merged {n} parts -> {}", args.output.display());
    Ok(())
}
