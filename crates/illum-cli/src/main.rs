//! `illum`: render scenes, benchmark the ray tracing kernel.
//!
//! Exit codes: 0 success, 2 bad input (scene, mesh, arguments, output path,
//! unreadable images), 1 internal failure or, for `compare-images --tol`, a
//! difference above the tolerance.

/// `print!` to stdout that returns a write error (a full disk, say) from
/// the function instead of panicking, as an `illum::Error` naming stdout.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout().lock(), $($arg)*).map_err(|reason| illum::Error::Io {
            path: "stdout".into(),
            reason,
        })?
    }};
}

/// `println!` as [`out!`] does it.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*).map_err(|reason| illum::Error::Io {
            path: "stdout".into(),
            reason,
        })?
    }};
}

mod args;
mod bench;
mod brdf;
mod compare;
mod compare_images;
mod interrupt;
mod merge;
mod params;
mod plot;
mod radiometry;
mod render;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "illum",
    version,
    about = "Illumination models of computer graphics, rendered and measured",
    long_about = "illum renders scenes with the illumination models of computer graphics \
                  (Lambert, Phong, Blinn-Phong, Cook-Torrance, mirrors; point and ambient \
                  light with shadows; RGB or spectral), plots and measures the models, \
                  computes radiometry, compares images with a reference renderer's, and \
                  benchmarks its ray tracing kernel.\n\n\
                  Run `illum render` to render the built-in default scene to illum.png."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene file (or the built-in default scene) to an image.
    Render(render::Args),
    /// Benchmarks: BVH build time and ray throughput.
    #[command(subcommand)]
    Bench(bench::Command),
    /// Radiometry: solid angles, irradiance, the sun example.
    Radiometry(radiometry::Args),
    /// Lighting models: evaluate f_r, measure the albedo, plot lobes.
    #[command(subcommand)]
    Brdf(brdf::Command),
    /// Render variants of a scene side by side: shading methods (flat,
    /// Gouraud, Phong), lighting models or renderers, one labelled panel each.
    Compare(compare::Args),
    /// Assemble the parts of an image rendered with --tile I/N.
    Merge(merge::Args),
    /// Compare an image with a reference (EXR or PFM): per-channel means,
    /// relative mean difference, RMSE.
    CompareImages(compare_images::Args),
}

/// An error caused by the user's input: printed as is, exit code 2.
#[derive(Debug)]
pub struct BadInput(pub String);

impl std::fmt::Display for BadInput {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Render(args) => render::run(args),
        Command::Bench(cmd) => bench::run(cmd),
        Command::Radiometry(args) => radiometry::run(args),
        Command::Brdf(cmd) => brdf::run(cmd),
        Command::Compare(args) => compare::run(args),
        Command::CompareImages(args) => compare_images::run(args),
        Command::Merge(args) => merge::run(args),
    }
}

fn main() -> ExitCode {
    // Die quietly when the reader of stdout goes away (`illum … | head`),
    // as command-line tools do, instead of failing on the next print.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of a signal, before any
    // other thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    match std::panic::catch_unwind(|| run(cli)) {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(e)) => {
            let bad_input = e.is::<illum::Error>() || e.is::<BadInput>();
            eprintln!("error: {e:#}");
            ExitCode::from(if bad_input { 2 } else { 1 })
        }
        Err(_) => {
            eprintln!(
                "error: internal failure (a bug in illum; please report it with the command that caused it)"
            );
            ExitCode::from(1)
        }
    }
}
