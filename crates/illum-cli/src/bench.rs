//! `illum bench`: measurements of the ray tracing kernel.
//!
//! `illum bench bvh` traces exactly the rays of the Embree peer
//! (`../shared/peers/embree/README.md`, "Exact specification"): the same
//! primary camera, the same xorshift64* stream of incoherent rays, the same
//! occlusion rays, the same FNV-1a ray hash and the same hit checksums, so
//! that the two programs can be compared ray for ray and as a speed ratio.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use rayon::prelude::*;

use crate::BadInput;
use crate::args::parse_choice;
use illum::accel::{Bvh, Primitive, Shape};
use illum::geometry::{Bounds3, Mesh, Ray, Vec3};
use illum::raster::{PixelFormat, Rgba8};

#[derive(clap::Subcommand)]
pub enum Command {
    /// BVH build time and ray throughput (closest hit and any hit) on a
    /// triangle mesh, with the rays and checksums of the Embree peer.
    Bvh(BvhArgs),
    /// Frame times of the rasterizer on a scene (by default the llvmpipe
    /// peer's lit sphere), timed as the peer times them.
    Raster(RasterArgs),
}

#[derive(clap::Args)]
pub struct RasterArgs {
    /// The scene (its camera, lights, materials and objects).
    #[arg(default_value = "scenes/bench/llvmpipe-sphere.toml")]
    scene: PathBuf,
    /// flat, gouraud or phong.
    #[arg(long, default_value = "phong")]
    shading: String,
    /// Sphere tessellation as RINGSxSEGMENTS (the peer's --rings, --segments),
    /// e.g. 501x1000 (1,000,000 triangles) or 36x72 (5,040).
    #[arg(long, value_name = "RxS", value_parser = crate::args::parse_pair)]
    tessellation: Option<(u32, u32)>,
    /// Image size WIDTHxHEIGHT (default: the scene's).
    #[arg(long, value_name = "WxH", value_parser = crate::args::parse_pair)]
    res: Option<(u32, u32)>,
    /// Timed frames; the median is reported.
    #[arg(long, default_value_t = 20)]
    frames: u32,
    /// Untimed frames first.
    #[arg(long, default_value_t = 3)]
    warmup: u32,
    /// Threads (default: one per core).
    #[arg(long, value_parser = crate::args::parse_threads)]
    threads: Option<usize>,
    /// Write the last frame as an 8-bit PNG of the linear values clamped to
    /// [0, 1] (no gamma), as the peer's --out does.
    #[arg(long, value_name = "FILE.png")]
    out: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct BvhArgs {
    /// The mesh (OBJ), e.g. one written by ../shared/peers/embree/gen_mesh.py.
    #[arg(
        required_unless_present = "sphere_tris",
        conflicts_with = "sphere_tris"
    )]
    mesh: Option<PathBuf>,
    /// Instead of a file, a UV sphere of about N triangles (the peer's --sphere-tris).
    #[arg(long, value_name = "N")]
    sphere_tris: Option<u32>,
    /// Number of incoherent and occlusion rays.
    #[arg(long, default_value_t = 4_194_304)]
    rays: usize,
    /// Primary image width.
    #[arg(long, default_value_t = 1920)]
    width: u32,
    /// Primary image height.
    #[arg(long, default_value_t = 1080)]
    height: u32,
    /// Tracing threads; every case also runs with 1. Default: one per core.
    #[arg(long, value_parser = crate::args::parse_threads)]
    threads: Option<usize>,
    /// Timed runs per case; the best is reported.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..))]
    repeat: u32,
    /// Builds per thread count; the best is reported.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..))]
    build_repeat: u32,
    /// Write the rays and the 1-thread hits in the peer's dump format
    /// (rays_*.bin, hits_*.bin) to this folder, for a per-ray diff.
    #[arg(long, value_name = "DIR")]
    dump: Option<PathBuf>,
    /// Seed of the incoherent ray stream (must not be 0).
    #[arg(long, default_value = "0x9E3779B97F4A7C15", value_parser = parse_seed)]
    seed: u64,
}

fn parse_seed(s: &str) -> Result<u64, String> {
    let v = match s.strip_prefix("0x").or_else(|| s.strip_prefix("0X")) {
        Some(hex) => u64::from_str_radix(hex, 16),
        None => s.parse(),
    }
    .map_err(|e| format!("`{s}`: {e}"))?;
    if v == 0 {
        return Err("the seed must not be 0 (xorshift stays 0)".into());
    }
    Ok(v)
}

pub fn run(cmd: Command) -> Result<()> {
    match cmd {
        Command::Bvh(args) => bench_bvh(args),
        Command::Raster(args) => bench_raster(args),
    }
}

fn bench_raster(args: RasterArgs) -> Result<()> {
    use illum::raster::Rasterizer;
    use illum::scene::{RasterSettings, ShadingMode};
    let mut scene = illum::scene::load(&args.scene)?;
    if let Some((w, h)) = args.res {
        scene.camera = scene.camera.with_resolution(w, h)?;
    }
    let shading: ShadingMode = parse_choice("shading", &args.shading).map_err(BadInput)?;
    let [rings, segments] = match args.tessellation {
        Some((r, s)) if r >= 2 && s >= 3 && r <= 1 << 14 && s <= 1 << 14 => [r, s],
        Some((r, s)) => {
            return Err(BadInput(format!(
                "--tessellation {r}x{s}: rings in 2..=16384, segments in 3..=16384"
            ))
            .into());
        }
        None => scene.settings.raster.tessellation,
    };
    if args.frames == 0 {
        return Err(BadInput("--frames must be at least 1".into()).into());
    }
    let pool = pool(args.threads.unwrap_or(0))?;
    // As the peer: its shader clamps vertex colours, and it has no shadows.
    let settings = RasterSettings {
        shading,
        clamp_vertex_colours: true,
        shadows: false,
        ..scene.settings.raster
    };
    let mut r = Rasterizer::new(&scene, settings, rings, segments);
    let (w, h) = (scene.camera.width, scene.camera.height);
    let mut fb = vec![[0u8; 4]; (w * h) as usize];
    let mut times = Vec::new();
    pool.install(|| {
        for i in 0..args.warmup + args.frames {
            let t = Instant::now();
            r.frame(&mut fb, Rgba8);
            if i >= args.warmup {
                times.push(t.elapsed().as_secs_f64() * 1e3);
            }
        }
    });
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    let triangles = r.mesh.triangles.len();
    let covered = fb
        .iter()
        .filter(|p| p[..3] != Rgba8.pixel(scene.settings.raster.background)[..3])
        .count();
    outln!("renderer: illum raster ({})", <&str>::from(shading));
    outln!("threads: {}", pool.current_num_threads());
    outln!("triangles: {triangles}");
    outln!("pixels: {}", w * h);
    outln!("covered_pixels: {covered}");
    outln!(
        "frame_ms_min: {:.3}  frame_ms_max: {:.3}",
        times[0],
        times[times.len() - 1]
    );
    outln!("triangles_per_s: {:.3e}", triangles as f64 / (median / 1e3));
    outln!("frame_ms: {median:.3}");
    if let Some(out) = &args.out {
        let bytes: Vec<u8> = fb.iter().flat_map(|p| [p[0], p[1], p[2]]).collect();
        let png = illum::film::encode_png(w, h, bytes).map_err(|e| anyhow::anyhow!(e))?;
        illum::film::write_bytes(out, &png)?;
    }
    Ok(())
}

/// xorshift64* (Vigna), the peer's generator.
struct XorShift(u64);

impl XorShift {
    fn unit(&mut self) -> f32 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        (x.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
    }
}

struct BoxSpec {
    min: Vec3,
    ext: Vec3,
    c: Vec3,
    diag: f32,
}

fn box_spec(b: &Bounds3) -> BoxSpec {
    let ext = b.max - b.min;
    let c = (b.min + b.max) * 0.5;
    BoxSpec {
        min: b.min,
        ext,
        c,
        diag: ((ext.x * ext.x + ext.y * ext.y) + ext.z * ext.z).sqrt(),
    }
}

fn primary_rays(w: u32, h: u32, b: &BoxSpec) -> Vec<Ray> {
    let tan_half = 0.4f32;
    let aspect = w as f32 / h as f32;
    let eye = Vec3::new(b.c.x, b.c.y, b.c.z + b.diag * 0.75);
    let mut rays = Vec::with_capacity(w as usize * h as usize);
    for py in 0..h {
        for px in 0..w {
            let u = (2.0 * ((px as f32 + 0.5) / w as f32) - 1.0) * tan_half * aspect;
            let v = (1.0 - 2.0 * ((py as f32 + 0.5) / h as f32)) * tan_half;
            let len = ((u * u + v * v) + 1.0).sqrt();
            rays.push(Ray::new(eye, Vec3::new(u / len, v / len, -1.0 / len)));
        }
    }
    rays
}

fn incoherent_rays(n: usize, b: &BoxSpec, seed: u64) -> Vec<Ray> {
    let mut g = XorShift(seed);
    (0..n)
        .map(|_| {
            let o = Vec3::new(
                b.min.x + g.unit() * b.ext.x,
                b.min.y + g.unit() * b.ext.y,
                b.min.z + g.unit() * b.ext.z,
            );
            loop {
                let x = 2.0 * g.unit() - 1.0;
                let y = 2.0 * g.unit() - 1.0;
                let z = 2.0 * g.unit() - 1.0;
                let r2 = (x * x + y * y) + z * z;
                if !(1.0 / 4096.0..=1.0).contains(&r2) {
                    continue;
                }
                let len = r2.sqrt();
                return Ray::new(o, Vec3::new(x / len, y / len, z / len));
            }
        })
        .collect()
}

/// FNV-1a 64 over the f32 bit patterns of (o, d) of every ray.
fn ray_hash(rays: &[Ray]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for r in rays {
        for v in [r.o.x, r.o.y, r.o.z, r.d.x, r.d.y, r.d.z] {
            h ^= v.to_bits() as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

/// The peer's UV sphere: K rings, L = 2K longitudes, poles on ±y.
fn uv_sphere(ntris: u32) -> Mesh {
    let k = ((ntris as f64 / 4.0).sqrt().round() as u32).max(2);
    let l = 2 * k;
    let mut positions = vec![Vec3::Y];
    for i in 1..=k {
        let th = std::f64::consts::PI * i as f64 / (k + 1) as f64;
        let (st, ct) = (th.sin(), th.cos());
        for j in 0..l {
            let ph = 2.0 * std::f64::consts::PI * j as f64 / l as f64;
            positions.push(Vec3::new(
                (st * ph.cos()) as f32,
                ct as f32,
                (st * ph.sin()) as f32,
            ));
        }
    }
    positions.push(-Vec3::Y);
    let s = 1 + k * l;
    let r = |i: u32, j: u32| 1 + (i - 1) * l + j % l;
    let mut indices = Vec::new();
    for j in 0..l {
        indices.push([0, r(1, j + 1), r(1, j)]);
    }
    for i in 1..k {
        for j in 0..l {
            let (a, b, c, d) = (r(i, j), r(i, j + 1), r(i + 1, j), r(i + 1, j + 1));
            indices.push([a, b, c]);
            indices.push([b, d, c]);
        }
    }
    for j in 0..l {
        indices.push([s, r(k, j), r(k, j + 1)]);
    }
    Mesh {
        positions,
        normals: None,
        indices,
        polygons: None,
        smoothing: None,
    }
}

fn pool(threads: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start worker threads")
}

const CHUNK: usize = 4096;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Primary,
    Incoherent,
    Occluded,
}

/// Traces all rays; returns (best ms, per-ray (prim id or u32::MAX, t)).
fn trace(
    bvh: &Bvh,
    rays: &[Ray],
    kind: Kind,
    t_far: f32,
    pool: &rayon::ThreadPool,
    repeat: u32,
) -> (f64, Vec<(u32, f32)>) {
    let mut out = vec![(u32::MAX, 0.0f32); rays.len()];
    let mut best = f64::INFINITY;
    for _ in 0..repeat {
        let start = Instant::now();
        pool.install(|| {
            out.par_chunks_mut(CHUNK)
                .zip(rays.par_chunks(CHUNK))
                .for_each(|(o, r)| {
                    for (slot, ray) in o.iter_mut().zip(r) {
                        *slot = if kind == Kind::Occluded {
                            (bvh.occluded(ray, t_far) as u32, 0.0)
                        } else {
                            bvh.intersect(ray, f32::INFINITY)
                                .map_or((u32::MAX, 0.0), |h| (h.index, h.t))
                        };
                    }
                })
        });
        best = best.min(start.elapsed().as_secs_f64() * 1e3);
    }
    (best, out)
}

/// The peer's dump format, little-endian: rays as 6 f32 (o, d); hits as a
/// u32 primitive id (u32::MAX for a miss; 1 or 0 for occlusion) and an f32 t.
fn dump(
    dir: &std::path::Path,
    label: &str,
    rays: &[Ray],
    hits: &[(u32, f32)],
    kind: Kind,
) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    if kind != Kind::Occluded {
        let bytes: Vec<u8> = rays
            .iter()
            .flat_map(|r| [r.o.x, r.o.y, r.o.z, r.d.x, r.d.y, r.d.z])
            .flat_map(f32::to_le_bytes)
            .collect();
        let path = dir.join(format!("rays_{label}.bin"));
        illum::film::write_bytes(&path, &bytes)?;
    }
    let bytes: Vec<u8> = hits
        .iter()
        .flat_map(|&(id, t)| [id.to_le_bytes(), t.to_le_bytes()])
        .flatten()
        .collect();
    let path = dir.join(format!("hits_{label}.bin"));
    Ok(illum::film::write_bytes(&path, &bytes)?)
}

fn bench_bvh(args: BvhArgs) -> Result<()> {
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if threads == 0 || args.rays == 0 || args.width == 0 || args.height == 0 {
        return Err(
            BadInput("--threads, --rays, --width and --height must be at least 1".into()).into(),
        );
    }
    let load = Instant::now();
    let (name, mesh) = match (&args.mesh, args.sphere_tris) {
        (Some(path), _) => (
            path.display().to_string(),
            illum::scene::load_obj(path).map_err(BadInput)?,
        ),
        (None, Some(n)) => (format!("uv_sphere({n})"), uv_sphere(n)),
        (None, None) => unreachable!("clap requires one"),
    };
    outln!("mesh: {name}");
    outln!(
        "vertices: {}\ntriangles: {}",
        mesh.positions.len(),
        mesh.triangle_count()
    );
    outln!("load_ms: {:.1}", load.elapsed().as_secs_f64() * 1e3);
    let bounds = mesh.bounds();
    let b = box_spec(&bounds);
    outln!(
        "bbox_min: {:.9} {:.9} {:.9}",
        bounds.min.x,
        bounds.min.y,
        bounds.min.z
    );
    outln!(
        "bbox_max: {:.9} {:.9} {:.9}",
        bounds.max.x,
        bounds.max.y,
        bounds.max.z
    );
    outln!("bbox_diag: {:.9}", b.diag);

    let prims: Vec<Primitive> = (0..mesh.triangle_count())
        .map(|i| Primitive {
            shape: Shape::Triangle(mesh.triangle(i).into()),
            geometry: 0,
            index: i as u32,
        })
        .collect();
    let mut thread_counts = vec![1];
    if threads > 1 {
        thread_counts.push(threads);
    }
    let mut bvh = Bvh::default();
    for &t in &thread_counts {
        let p = pool(t)?;
        let mut best = f64::INFINITY;
        for _ in 0..args.build_repeat {
            let input = prims.clone();
            let start = Instant::now();
            bvh = p.install(|| Bvh::build(input));
            best = best.min(start.elapsed().as_secs_f64() * 1e3);
        }
        outln!("build_ms[build_threads={t}]: {best:.1}");
    }
    outln!(
        "bvh_nodes: {}\nbvh_bytes: {}",
        bvh.node_count(),
        bvh.memory_bytes()
    );

    let primary = primary_rays(args.width, args.height, &b);
    let incoherent = incoherent_rays(args.rays, &b, args.seed);
    outln!(
        "primary_rays: {} ray_hash: {:#018x}",
        primary.len(),
        ray_hash(&primary)
    );
    outln!(
        "incoherent_rays: {} ray_hash: {:#018x}",
        incoherent.len(),
        ray_hash(&incoherent)
    );
    let t_far = b.diag * 0.1;
    let mut headline = 0.0;
    for (kind, label, rays) in [
        (Kind::Primary, "primary", &primary),
        (Kind::Incoherent, "incoherent", &incoherent),
        (Kind::Occluded, "occluded", &incoherent),
    ] {
        for &t in &thread_counts {
            let p = pool(t)?;
            let (ms, hits) = trace(&bvh, rays, kind, t_far, &p, args.repeat);
            let mrays = rays.len() as f64 / ms / 1e3;
            let checksum = if kind == Kind::Occluded {
                let n: u64 = hits.iter().map(|h| h.0 as u64).sum();
                format!("{n} - -")
            } else {
                let found = hits.iter().filter(|h| h.0 != u32::MAX);
                let (mut n, mut ids, mut ts) = (0u64, 0u64, 0.0f64);
                for h in found {
                    n += 1;
                    ids += h.0 as u64;
                    ts += h.1 as f64;
                }
                format!("{n} {ids} {ts:.6}")
            };
            outln!(
                "case: {label} 1 {t} {} {ms:.1} {mrays:.2} | {checksum}",
                rays.len()
            );
            if let (Some(dir), 1) = (&args.dump, t) {
                dump(dir, label, rays, &hits, kind)?;
            }
            if kind == Kind::Incoherent && t == threads {
                headline = mrays;
            }
        }
    }
    outln!("incoherent_mrays_per_s: {headline:.2}");
    Ok(())
}

#[cfg(test)]
// The peer's values are quoted digit for digit as it prints them (%.9g).
#[allow(clippy::excessive_precision)]
mod tests {
    use super::*;

    /// The bounding box the peer prints for sphere_1m.obj (and for
    /// `--sphere-tris 1000000`), `%.9g`, which reads back exactly.
    fn sphere_1m_box() -> BoxSpec {
        let min = Vec3::new(-0.999995112, -1.0, -0.999995112);
        let max = Vec3::new(0.999995112, 1.0, 0.999995112);
        box_spec(&Bounds3 { min, max })
    }

    #[test]
    fn rays_are_bit_identical_to_the_peers_published_rays() {
        let b = sphere_1m_box();
        assert_eq!(b.diag, 3.46409035);
        let rays = incoherent_rays(4_194_304, &b, 0x9E37_79B9_7F4A_7C15);
        let r0 = rays[0];
        assert_eq!(r0.o, Vec3::new(-0.894414008, -0.337759495, 0.314633131));
        assert_eq!(r0.d, Vec3::new(-0.0746765062, 0.489496261, 0.868801951));
        assert_eq!(
            rays[2].d,
            Vec3::new(0.869316936, -0.485692531, 0.0916016996)
        );
        assert_eq!(ray_hash(&rays), 0xbd65_a8f4_30e4_366a);
        assert_eq!(
            ray_hash(&primary_rays(1920, 1080, &b)),
            0xa463_e52c_1a64_4319
        );
    }

    #[test]
    fn generated_sphere_has_the_peers_bounding_box() {
        let m = uv_sphere(1_000_000);
        assert_eq!(
            (m.positions.len(), m.triangle_count()),
            (500_002, 1_000_000)
        );
        let b = m.bounds();
        assert_eq!(b.min, Vec3::new(-0.999995112, -1.0, -0.999995112));
        assert_eq!(b.max, Vec3::new(0.999995112, 1.0, 0.999995112));
    }
}
