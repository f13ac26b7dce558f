//! The `illum` command as a user runs it: exit codes, messages, output files.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn illum(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illum"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run illum")
}

/// A fresh empty folder for one test, removed when the test passes (kept
/// for a look when it fails).
struct Workdir(PathBuf);

impl std::ops::Deref for Workdir {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Workdir {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

fn workdir(name: &str) -> Workdir {
    let dir = std::env::temp_dir().join(format!("illum-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    Workdir(dir)
}

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .canonicalize()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Width and height from a PNG's IHDR chunk.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n");
    let be = |i: usize| u32::from_be_bytes(b[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

/// The float values of a PFM file (after its three header lines).
fn pfm_values(path: &Path) -> Vec<f32> {
    let b = std::fs::read(path).unwrap();
    let mut newlines = 0;
    let start = b.iter().position(|&c| {
        newlines += (c == b'\n') as usize;
        newlines == 3
    });
    b[start.unwrap() + 1..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

#[test]
fn render_without_a_scene_writes_the_default_scene_to_illum_png() {
    let dir = workdir("default");
    let o = illum(&["render", "--res", "64x40", "--spp", "2"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(png_size(&dir.join("illum.png")), (64, 40));
    let msg = stderr(&o);
    assert!(
        msg.contains("64x40, 2 spp") && msg.contains("Mrays/s") && msg.contains("illum.png"),
        "{msg}"
    );
}

#[test]
fn every_scene_in_scenes_renders_without_non_finite_pixels() {
    // Each scene with its own renderer, and with the rasterizer in each of
    // the three shading methods (the scenes hold every lighting model and
    // light type between them).
    let dir = workdir("scenes");
    let mut count = 0;
    let folders = [scenes_dir(), scenes_dir().join("validation")];
    let ways: [&[&str]; 4] = [
        &[],
        &["--renderer", "raster", "--shading", "flat"],
        &["--renderer", "raster", "--shading", "gouraud"],
        &["--renderer", "raster", "--shading", "phong"],
    ];
    for entry in folders.iter().flat_map(|f| std::fs::read_dir(f).unwrap()) {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        for way in ways {
            let out = dir.join(path.file_stem().unwrap()).with_extension("pfm");
            let mut args = vec![
                "render",
                path.to_str().unwrap(),
                "--res",
                "48x48",
                "--spp",
                "1",
                "-o",
                out.to_str().unwrap(),
            ];
            args.extend_from_slice(way);
            let o = illum(&args, &dir);
            let what = format!("{} {}", path.display(), way.join(" "));
            assert!(o.status.success(), "{what}: {}", stderr(&o));
            let v = pfm_values(&out);
            assert_eq!(v.len(), 48 * 48 * 3);
            assert!(v.iter().all(|x| x.is_finite() && *x >= 0.0), "{what}");
            assert!(v.iter().any(|&x| x > 0.0), "{what} is black");
        }
        count += 1;
    }
    assert!(count >= 2, "found only {count} scenes");
}

#[test]
fn the_cornell_box_has_its_red_wall_on_the_left_and_green_on_the_right() {
    let dir = workdir("cornell");
    let scene = scenes_dir().join("cornell-box.toml");
    let o = illum(
        &[
            "render",
            scene.to_str().unwrap(),
            "--res",
            "32x32",
            "--spp",
            "4",
            "-o",
            "c.pfm",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = pfm_values(&dir.join("c.pfm"));
    // PFM rows run bottom to top; take the middle row (y = 16 from the top).
    let row = 31 - 16;
    let px = |x: usize| &v[(row * 32 + x) * 3..][..3];
    let (left, right) = (px(1), px(30));
    assert!(left[0] > 3.0 * left[1], "left wall is not red: {left:?}");
    assert!(
        right[1] > 2.0 * right[0],
        "right wall is not green: {right:?}"
    );
}

#[test]
fn images_are_bit_identical_for_one_and_two_threads() {
    let dir = workdir("threads");
    let scene = scenes_dir().join("default.toml");
    // The direct renderer, and the path tracer (eight paths per thread).
    for renderer in ["direct", "path"] {
        for t in ["1", "2"] {
            let out = format!("{renderer}-t{t}.pfm");
            let o = illum(
                &[
                    "render",
                    scene.to_str().unwrap(),
                    "--renderer",
                    renderer,
                    "--res",
                    "70x30",
                    "--spp",
                    "3",
                    "--threads",
                    t,
                    "-o",
                    &out,
                ],
                &dir,
            );
            assert!(o.status.success(), "{}", stderr(&o));
        }
        assert_eq!(
            std::fs::read(dir.join(format!("{renderer}-t1.pfm"))).unwrap(),
            std::fs::read(dir.join(format!("{renderer}-t2.pfm"))).unwrap(),
            "{renderer}"
        );
    }
}

#[test]
fn a_bad_scene_exits_with_2_and_names_file_line_and_field() {
    let dir = workdir("bad");
    std::fs::write(
        dir.join("bad.toml"),
        "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n\n[[material]]\nname = \"m\"\nmodel = \"lambert\"\n\n\
         [[shape]]\ntype = \"sphere\"\nradius = -1\nmaterial = \"m\"\n",
    )
    .unwrap();
    let o = illum(&["render", "bad.toml"], &dir);
    assert_eq!(o.status.code(), Some(2));
    let msg = stderr(&o);
    assert!(
        msg.contains("bad.toml:11:10: shape[0].radius: -1 is out of range"),
        "{msg}"
    );
    assert!(!dir.join("bad.png").exists());
}

#[test]
fn missing_files_and_bad_arguments_exit_with_2() {
    let dir = workdir("args");
    let o = illum(&["render", "nowhere.toml"], &dir);
    assert_eq!(o.status.code(), Some(2));
    // One line that names the file and says why, once.
    let message = stderr(&o);
    assert!(message.contains("nowhere.toml"), "{message}");
    assert_eq!(message.trim().lines().count(), 1, "{message}");
    assert_eq!(message.matches("os error").count(), 1, "{message}");
    for args in [
        &["render", "--res", "0x10"][..],
        &["render", "--res", "99999x10"],
        &["render", "--res", "wide"],
        &["render", "--spp", "0"],
        &["render", "--threads", "0"],
        // Thousands of threads took many seconds to start.
        &["render", "--threads", "1000", "--res", "8x8"],
        &["bench", "raster", "--threads", "100000"],
        &["render", "--res", "8x8", "-o", "out.jpeg"],
        &["render", "--exposure", "nan", "--res", "8x8"],
        &["frobnicate"],
    ] {
        let o = illum(args, &dir);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).is_empty());
    }
}

#[test]
fn help_explains_every_render_option() {
    let o = illum(&["render", "--help"], Path::new("."));
    assert!(o.status.success());
    let help = String::from_utf8_lossy(&o.stdout);
    for opt in [
        "--output",
        "--spp",
        "--res",
        "--seed",
        "--threads",
        "--exposure",
        "--dither",
    ] {
        assert!(help.contains(opt), "{opt} missing from help");
    }
}

#[test]
fn bench_bvh_runs_on_a_generated_sphere() {
    let o = illum(
        &[
            "bench",
            "bvh",
            "--sphere-tris",
            "2000",
            "--rays",
            "1000",
            "--width",
            "16",
            "--height",
            "9",
            "--repeat",
            "1",
            "--build-repeat",
            "1",
            "--threads",
            "1",
        ],
        Path::new("."),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    // K = round(√(2000/4)) = 22 rings, L = 44 longitudes: 2·K·L triangles.
    assert!(out.contains("triangles: 1936"), "{out}");
    assert!(out.contains("incoherent_mrays_per_s:"), "{out}");
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn radiometry_sun_reproduces_the_course_example() {
    let o = illum(&["radiometry", "sun"], Path::new("."));
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("E = L·Ω (course's Ω)              1373.5 W/m²"),
        "{out}"
    );
    assert!(out.contains("598.60 W/m²"), "{out}");
    // JSON: the same numbers, machine-readable.
    let o = illum(
        &["radiometry", "sun", "--json", "--zenith", "60"],
        Path::new("."),
    );
    let json = stdout(&o);
    let value = |key: &str| -> f64 {
        let line = json
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("\"{key}\":")))
            .unwrap();
        line.split(':')
            .nth(1)
            .unwrap()
            .trim()
            .trim_end_matches(',')
            .parse()
            .unwrap()
    };
    assert!((value("earth_course_irradiance") - 1373.5).abs() < 1e-9);
    assert!((value("mars_course_irradiance") - 598.6).abs() < 1e-9);
    // cos 60° = 1/2.
    let ratio = value("earth_irradiance_at_zenith") / value("earth_irradiance_exact");
    assert!((ratio - 0.5).abs() < 1e-12, "{ratio}");
}

#[test]
fn radiometry_subcommands_print_values_with_units_and_reject_bad_input() {
    let o = illum(
        &[
            "radiometry",
            "solid-angle",
            "polygon",
            "--vertex",
            "1,0,1",
            "--vertex",
            "0,1,1",
            "--vertex",
            "-1,-1,1",
        ],
        Path::new("."),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).ends_with(" sr\n"), "{}", stdout(&o));
    // A uniform sky: E = π L.
    let o = illum(
        &[
            "radiometry",
            "irradiance",
            "sky",
            "--radiance",
            "2",
            "--json",
        ],
        Path::new("."),
    );
    assert!(
        stdout(&o).contains("\"irradiance\": 6.283185307179586e0"),
        "{}",
        stdout(&o)
    );
    for args in [
        &[
            "radiometry",
            "solid-angle",
            "sphere",
            "--radius",
            "2",
            "--distance",
            "1",
        ][..],
        &[
            "radiometry",
            "irradiance",
            "point",
            "--intensity",
            "1",
            "--distance",
            "-3",
        ],
        &["radiometry", "sun", "--zenith", "120"],
        &[
            "radiometry",
            "solid-angle",
            "polygon",
            "--vertex",
            "1,0,1",
            "--vertex",
            "0,1,1",
        ],
    ] {
        let o = illum(args, Path::new("."));
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn brdf_eval_prints_f_r_as_csv() {
    let dir = workdir("brdf-eval");
    // Lambert: ρ/π for any pair on the upper hemisphere, 0 below.
    std::fs::write(
        dir.join("pairs.csv"),
        "wi_x,wi_y,wi_z,wo_x,wo_y,wo_z\n0,0,1,0.6,0,0.8\n# below\n0,0,-1,0,0,1\n",
    )
    .unwrap();
    let o = illum(
        &[
            "brdf",
            "eval",
            "--material",
            "model = \"lambert\", reflectance = 0.5",
            "--pairs",
            "pairs.csv",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Vec<Vec<f32>> = stdout(&o)
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2);
    assert!((rows[0][0] - 0.5 / std::f32::consts::PI).abs() < 1e-6);
    assert_eq!(rows[1], vec![0.0, 0.0, 0.0]);
    // Bad input: a negative roughness names the field; a malformed row names the line.
    let o = illum(
        &[
            "brdf",
            "eval",
            "--material",
            "model = \"cook-torrance\", roughness = -1",
            "--wi",
            "0,0,1",
            "--wo",
            "0,0,1",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("material.roughness"), "{}", stderr(&o));
    std::fs::write(dir.join("bad.csv"), "0,0,1,0,0,1\n1,2\n").unwrap();
    let o = illum(
        &[
            "brdf",
            "eval",
            "--material",
            "model = \"lambert\"",
            "--pairs",
            "bad.csv",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("bad.csv:2"), "{}", stderr(&o));
}

#[test]
fn brdf_albedo_of_lambert_is_its_reflectance_and_plot_writes_svg() {
    let dir = workdir("brdf-albedo");
    let o = illum(
        &[
            "brdf",
            "albedo",
            "--material",
            "model = \"lambert\", reflectance = [0.2, 0.4, 0.6]",
            "--samples",
            "1000",
            "--plot",
            "a.svg",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for line in stdout(&o).lines().skip(1) {
        let v: Vec<&str> = line.rsplitn(5, ',').collect();
        // r, g, b are the 4th, 3rd and 2nd fields from the end.
        let (r, g, b): (f32, f32, f32) = (
            v[3].parse().unwrap(),
            v[2].parse().unwrap(),
            v[1].parse().unwrap(),
        );
        assert!(
            (r - 0.2).abs() < 1e-4 && (g - 0.4).abs() < 1e-4 && (b - 0.6).abs() < 1e-4,
            "{line}"
        );
    }
    assert!(
        std::fs::read_to_string(dir.join("a.svg"))
            .unwrap()
            .contains("<polyline")
    );
    let o = illum(
        &[
            "brdf",
            "plot",
            "--scene",
            scenes_dir().join("models.toml").to_str().unwrap(),
            "--name",
            "copper",
            "--name",
            "gold",
            "-o",
            "p.svg",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(dir.join("p.svg")).unwrap();
    assert_eq!(
        svg.matches("<polyline").count(),
        4,
        "two materials × two incidence angles"
    );
}

/// Writes an RGB portable float map (rows given from the top, stored bottom
/// up), little- or big-endian.
fn write_pfm(path: &Path, w: usize, h: usize, px: &[[f32; 3]], little_endian: bool) {
    assert_eq!(px.len(), w * h);
    let scale = if little_endian { "-1.0" } else { "1.0" };
    let mut b = format!("PF\n{w} {h}\n{scale}\n").into_bytes();
    for row in px.chunks_exact(w).rev() {
        for v in row.iter().flatten() {
            b.extend(if little_endian {
                v.to_le_bytes()
            } else {
                v.to_be_bytes()
            });
        }
    }
    std::fs::write(path, b).unwrap();
}

/// The number after `"key": ` in the object of `channel` in compare-images' JSON.
fn json_channel(json: &str, channel: &str, key: &str) -> f64 {
    let obj = &json[json.find(&format!("\"{channel}\": {{")).expect(channel)..];
    let obj = &obj[..obj.find('}').unwrap()];
    let start = obj.find(&format!("\"{key}\": ")).expect(key) + key.len() + 4;
    let num = obj[start..].split([',', '}']).next().unwrap().trim();
    num.parse().unwrap_or_else(|_| panic!("{key}: {num}"))
}

fn assert_close(got: f64, want: f64, what: &str) {
    assert!(
        (got - want).abs() <= 1e-6 * want.abs().max(1.0),
        "{what}: {got}, expected {want}"
    );
}

/// B: every pixel (0.5, 1, 2). A: the top row the same, the bottom row
/// (0.7, 1, 1). So per channel over the 8 pixels: R means 0.6 and 0.5, rel
/// +0.2, RMSE √(0.2²/2), and z = √7 (differences 0 and 0.2, four each);
/// G equal; B means 1.5 and 2, rel −0.25, RMSE √(1/2), z = −√7.
fn known_pair(dir: &Path) {
    let b = [[0.5, 1.0, 2.0]; 8];
    let mut a = b;
    for p in &mut a[4..] {
        *p = [0.7, 1.0, 1.0];
    }
    write_pfm(&dir.join("a.pfm"), 4, 2, &a, true);
    write_pfm(&dir.join("b.pfm"), 4, 2, &b, true);
}

#[test]
fn compare_images_reports_the_statistics_known_by_construction() {
    let dir = workdir("compare-known");
    known_pair(&dir);
    let o = illum(&["compare-images", "a.pfm", "b.pfm", "--json"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let j = stdout(&o);
    let s7 = 7f64.sqrt();
    for (ch, mean_a, mean_b, rel, rmse, z) in [
        ("R", 0.6, 0.5, 0.2, 0.02f64.sqrt(), s7),
        ("G", 1.0, 1.0, 0.0, 0.0, 0.0),
        ("B", 1.5, 2.0, -0.25, 0.5f64.sqrt(), -s7),
    ] {
        assert_close(json_channel(&j, ch, "mean_a"), mean_a, "mean_a");
        assert_close(json_channel(&j, ch, "mean_b"), mean_b, "mean_b");
        assert_close(json_channel(&j, ch, "rel_mean_diff"), rel, "rel_mean_diff");
        assert_close(json_channel(&j, ch, "rmse"), rmse, "rmse");
        assert_close(json_channel(&j, ch, "rel_rmse"), rmse / mean_b, "rel_rmse");
        assert_close(json_channel(&j, ch, "z"), z, "z");
    }
    // Over all 24 values: four squared differences of 0.04 (R), four of 1 (B).
    assert!(
        j.contains("\"width\": 4,") && j.contains("\"pixels_used\": 8,"),
        "{j}"
    );

    let o = illum(&["compare-images", "a.pfm", "b.pfm"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    for want in [
        "size: 4x2",
        "+20.000%",
        "-25.000%",
        "0.141421",
        "0.707107",
        "+2.65",
        "-2.65",
    ] {
        assert!(text.contains(want), "{want} missing from\n{text}");
    }
    let rmse_all = ((4.0 * 0.04 + 4.0 * 1.0) / 24.0f64).sqrt();
    assert!(
        text.contains(&format!("(all channels {rmse_all:.6})")),
        "{text}"
    );

    // --tol: |−0.25| passes 0.3 and fails 0.2 with exit code 1, naming B.
    let o = illum(&["compare-images", "a.pfm", "b.pfm", "--tol", "0.3"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = illum(&["compare-images", "a.pfm", "b.pfm", "--tol", "0.2"], &dir);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("of B is 0.25"), "{}", stderr(&o));
}

#[test]
fn compare_images_reads_exr_and_pfm_and_both_pfm_byte_orders_alike() {
    let dir = workdir("compare-formats");
    // One render written twice: the EXR (top-down) and the PFM (bottom-up)
    // must read as the same image.
    for out in ["r.exr", "r.pfm"] {
        let o = illum(&["render", "--res", "24x16", "--spp", "2", "-o", out], &dir);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let o = illum(&["compare-images", "r.exr", "r.pfm", "--json"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let j = stdout(&o);
    let v = pfm_values(&dir.join("r.pfm"));
    for (c, ch) in ["R", "G", "B"].into_iter().enumerate() {
        let mean = v.iter().skip(c).step_by(3).map(|&x| x as f64).sum::<f64>() / (24.0 * 16.0);
        assert!(mean > 0.0);
        assert_close(json_channel(&j, ch, "mean_a"), mean, "EXR mean");
        assert_close(json_channel(&j, ch, "mean_b"), mean, "PFM mean");
        assert_eq!(json_channel(&j, ch, "rmse"), 0.0, "{j}");
        assert_eq!(json_channel(&j, ch, "rel_mean_diff"), 0.0, "{j}");
    }
    // The same image upside down differs: the readers keep the row order.
    // (The PFM's stored rows, bottom up, written as if they were top down.)
    let flipped: Vec<[f32; 3]> = v.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect();
    write_pfm(&dir.join("flipped.pfm"), 24, 16, &flipped, true);
    let o = illum(&["compare-images", "r.exr", "flipped.pfm", "--json"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(json_channel(&stdout(&o), "R", "rmse") > 0.0);

    // Big-endian and grey (Pf) maps of the same values.
    let px: Vec<[f32; 3]> = (0..6).map(|i| [i as f32 * 0.5; 3]).collect();
    write_pfm(&dir.join("le.pfm"), 3, 2, &px, true);
    write_pfm(&dir.join("be.pfm"), 3, 2, &px, false);
    let mut grey = b"Pf\n3 2\n-1\n".to_vec();
    for row in px.chunks_exact(3).rev() {
        for p in row {
            grey.extend(p[0].to_le_bytes());
        }
    }
    std::fs::write(dir.join("grey.pfm"), grey).unwrap();
    for other in ["be.pfm", "grey.pfm"] {
        let o = illum(&["compare-images", other, "le.pfm", "--json"], &dir);
        assert!(o.status.success(), "{}", stderr(&o));
        let j = stdout(&o);
        // Mean of 0, 0.5, …, 2.5 = 1.25.
        assert_close(json_channel(&j, "G", "mean_a"), 1.25, other);
        assert_eq!(json_channel(&j, "G", "rmse"), 0.0, "{other}: {j}");
    }
}

#[test]
fn compare_images_rejects_missing_mismatched_and_unknown_images_with_2() {
    let dir = workdir("compare-bad");
    known_pair(&dir);
    write_pfm(&dir.join("tall.pfm"), 2, 4, &[[1.0; 3]; 8], true);
    std::fs::write(dir.join("short.pfm"), b"PF\n4 2\n-1\n\0\0\0\0").unwrap();
    std::fs::write(dir.join("x.png"), b"").unwrap();
    for (args, msg) in [
        (
            &["compare-images", "a.pfm", "nowhere.exr"][..],
            "nowhere.exr",
        ),
        (&["compare-images", "a.pfm", "tall.pfm"], "4x2"),
        (&["compare-images", "a.pfm", "short.pfm"], "truncated"),
        (&["compare-images", "x.png", "a.pfm"], "x.png"),
        (
            &["compare-images", "a.pfm", "b.pfm", "--tol", "-1"],
            "--tol",
        ),
        (&["compare-images", "a.pfm"], "<B>"),
    ] {
        let o = illum(args, &dir);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(msg), "{args:?}: {}", stderr(&o));
    }
    let o = illum(&["compare-images", "a.pfm", "tall.pfm"], &dir);
    assert!(stderr(&o).contains("2x4"), "{}", stderr(&o));
}

#[test]
fn compare_images_diff_is_black_where_equal_red_where_brighter_blue_where_darker() {
    let dir = workdir("compare-diff");
    let b = [[1.0f32; 3]; 4];
    let mut a = b;
    a[1] = [1.2; 3]; // 20 % brighter: beyond the default range of 10 %
    a[2] = [0.95; 3]; // 5 % darker
    write_pfm(&dir.join("a.pfm"), 2, 2, &a, true);
    write_pfm(&dir.join("b.pfm"), 2, 2, &b, true);
    let o = illum(
        &["compare-images", "a.pfm", "b.pfm", "--diff", "d.png"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(dir.join("d.png")).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (2, 2));
    assert_eq!(img.get_pixel(0, 0).0, [0, 0, 0]);
    assert_eq!(img.get_pixel(1, 0).0, [255, 0, 0]);
    let darker = img.get_pixel(0, 1).0;
    assert!(
        darker[0] == 0 && darker[1] == 0 && darker[2] > 0 && darker[2] < 255,
        "{darker:?}"
    );
    assert_eq!(img.get_pixel(1, 1).0, [0, 0, 0]);
}

#[test]
fn compare_puts_the_shading_methods_side_by_side() {
    let dir = workdir("compare");
    let out = dir.join("cmp.png");
    let o = illum(
        &[
            "compare",
            "--shading",
            "flat,gouraud,phong",
            "--res",
            "40x30",
            "--spp",
            "1",
            "-o",
            out.to_str().unwrap(),
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // Three 40-pixel panels with 8-pixel gaps; 30 pixels of labels on top.
    assert_eq!(png_size(&out), (3 * 40 + 4 * 8, 30 + 30 + 8));
    let o = illum(
        &[
            "compare",
            "--shading",
            "wireframe",
            "-o",
            out.to_str().unwrap(),
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("flat, gouraud, phong"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn parts_rendered_by_separate_processes_merge_to_the_same_bits() {
    let dir = workdir("tiles");
    let bits = |f: &str| exr_bits(&dir.join(f));
    // The direct renderer, and the path tracer (eight paths per thread).
    for renderer in ["direct", "path"] {
        let render = |extra: &[&str], out: &str| {
            let mut a = vec![
                "render",
                "--renderer",
                renderer,
                "--res",
                "40x70",
                "--spp",
                "2",
            ];
            a.extend_from_slice(&["-o", out]);
            a.extend_from_slice(extra);
            let o = illum(&a, &dir);
            assert!(o.status.success(), "{}", stderr(&o));
        };
        render(&[], "whole.exr");
        for i in 0..3 {
            render(&["--tile", &format!("{i}/3")], &format!("part{i}.exr"));
        }
        let o = illum(
            &[
                "merge",
                "part2.exr",
                "part0.exr",
                "part1.exr",
                "-o",
                "merged.exr",
            ],
            &dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(bits("merged.exr"), bits("whole.exr"), "{renderer}");
    }
    // A missing part and a part given twice are errors.
    let o = illum(&["merge", "part0.exr", "part1.exr", "-o", "m.exr"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("part 2/3 is missing"), "{}", stderr(&o));
    let o = illum(&["render", "--tile", "3/3", "-o", "x.exr"], &dir);
    assert_eq!(o.status.code(), Some(2));
    // A part of another render (here another seed) was merged in.
    let o = illum(
        &[
            "render",
            "--renderer",
            "path",
            "--res",
            "40x70",
            "--spp",
            "2",
            "--seed",
            "1",
            "--tile",
            "1/3",
            "-o",
            "other1.exr",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = illum(
        &[
            "merge",
            "part0.exr",
            "other1.exr",
            "part2.exr",
            "-o",
            "m.exr",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("other1.exr: part 1/3") && stderr(&o).contains("one scene"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_resumed_checkpoint_gives_the_bits_of_an_uninterrupted_render() {
    let dir = workdir("resume");
    let run = |a: &[&str]| {
        let o = illum(a, &dir);
        assert!(o.status.success(), "{}", stderr(&o));
    };
    let bits = |f: &str| exr_bits(&dir.join(f));
    // The direct renderer, and the path tracer (eight paths per thread).
    for renderer in ["direct", "path"] {
        let common = [
            "render",
            "--renderer",
            renderer,
            "--res",
            "48x40",
            "--spp",
            "40",
        ];
        run(&[&common[..], &["-o", "full.exr"]].concat());
        // Stopped almost at once (whatever was done is in the checkpoint) ...
        run(&[
            &common[..],
            &[
                "--time-limit",
                "0.001",
                "--checkpoint",
                "ck.exr",
                "-o",
                "a.exr",
            ],
        ]
        .concat());
        // ... and resumed to the end.
        run(&[&common[..], &["--resume", "ck.exr", "-o", "b.exr"]].concat());
        assert_eq!(bits("b.exr"), bits("full.exr"), "{renderer}");
    }
    // A checkpoint of another render is refused.
    let o = illum(
        &[
            "render", "--res", "48x40", "--spp", "8", "--resume", "ck.exr", "-o", "c.exr",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("another render"), "{}", stderr(&o));
    // So is a checkpoint of the same size, spp and seed but another scene,
    // renderer, sampler or colour mode (they were resumed and exited 0).
    let cornell = scenes_dir().join("cornell-box.toml");
    let cornell = cornell.to_str().unwrap();
    let same = [
        "--res", "48x40", "--spp", "40", "--resume", "ck.exr", "-o", "c.exr",
    ];
    // (The checkpoint is the path tracer's, of the default scene.)
    run(&[&["render", "--renderer", "path"][..], &same].concat());
    for other in [
        &[cornell, "--renderer", "path"][..],
        &["--renderer", "direct"],
        &["--renderer", "path", "--sampler", "sobol"],
        &["--renderer", "path", "--spectral"],
    ] {
        let o = illum(&[&["render"][..], other, &same].concat(), &dir);
        assert_eq!(o.status.code(), Some(2), "{other:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("another render"), "{}", stderr(&o));
    }
}

/// The bits of every pixel value of an EXR file.
fn exr_bits(path: &Path) -> Vec<u32> {
    let img = illum::film::read_image(path).unwrap();
    img.pixels.iter().flatten().map(|v| v.to_bits()).collect()
}

#[test]
fn brdf_params_prints_each_parameter_with_range_default_and_unit() {
    let dir = workdir("params");
    let o = illum(&["brdf", "params", "cook-torrance"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    // The course's Cook–Torrance keys with the ranges and defaults of
    // docs/scene-format.md.
    for (key, default, range) in [
        ("diffuse", "0", "[0, 1]"),
        ("distribution", "\"beckmann\"", "beckmann, ggx"),
        ("shadowing", "\"v-groove\"", "v-groove, smith"),
        ("roughness", "0.3", "[0.0001, 10]"),
        ("normalization", "\"physical\"", "physical, course"),
        ("ior", "none: ior = 1.5", "(0, 10]"),
        ("f0", "none: ior = 1.5", "[0, 1]"),
    ] {
        let line = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(key))
            .unwrap_or_else(|| panic!("no line for {key}:\n{text}"));
        assert!(line.contains(default) && line.contains(range), "{line}");
    }
    let o = illum(&["brdf", "params", "cook-torrance", "--json"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let params = json["params"].as_array().unwrap();
    assert_eq!(params.len(), text.lines().count() - 2, "the same rows");
    let roughness = params.iter().find(|p| p["name"] == "roughness").unwrap();
    assert_eq!(roughness["default"], 0.3);
    assert_eq!(roughness["interval"]["min"], 1e-4);
    assert_eq!(roughness["interval"]["min_open"], false);
    assert_eq!(roughness["interval"]["max"], 10.0);
    let o = illum(&["brdf", "params", "ward"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("lambert, mirror, phong, blinn-phong, cook-torrance"));
}

#[test]
fn a_full_disk_is_an_error_for_every_image_and_figure_written() {
    // /dev/full takes no byte: each write must fail with exit 2 and the
    // file's name, never report success (the PNG and EXR codecs' own
    // writers dropped the error of their last flush).
    if !Path::new("/dev/full").exists() {
        return;
    }
    let dir = workdir("full");
    for name in ["full.png", "full.exr", "full.pfm", "full.svg"] {
        std::os::unix::fs::symlink("/dev/full", dir.join(name)).unwrap();
    }
    let lambert = "model = \"lambert\"";
    let runs: [&[&str]; 5] = [
        &["render", "--res", "16x16", "--spp", "1", "-o", "full.png"],
        &["render", "--res", "16x16", "--spp", "1", "-o", "full.exr"],
        &["render", "--res", "16x16", "--spp", "1", "-o", "full.pfm"],
        &[
            "brdf",
            "sphere",
            "--material",
            lambert,
            "--size",
            "8",
            "--spp",
            "1",
            "-o",
            "full.png",
        ],
        &["brdf", "plot", "--material", lambert, "-o", "full.svg"],
    ];
    for args in runs {
        let o = illum(args, &dir);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("full.") && err.contains("No space left"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn a_full_stdout_is_an_error_not_a_panic() {
    if !Path::new("/dev/full").exists() {
        return;
    }
    let dir = workdir("stdout");
    let lambert = "model = \"lambert\"";
    let runs: [&[&str]; 3] = [
        &["radiometry", "sun"],
        &[
            "brdf",
            "eval",
            "--material",
            lambert,
            "--wi",
            "0,0,1",
            "--wo",
            "0.6,0,0.8",
        ],
        &["brdf", "params"],
    ];
    for args in runs {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_illum"))
            .args(args)
            .current_dir(&*dir)
            .stdout(full)
            .output()
            .expect("run illum");
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("stdout: No space left"), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn a_device_named_as_a_file_is_refused_at_its_field() {
    // /dev/zero as a mesh or a map was read until memory ran out.
    if !Path::new("/dev/zero").exists() {
        return;
    }
    let dir = workdir("devices");
    let head = "[camera]\neye = [0, 1, 5]\nlook_at = [0, 0, 0]\nresolution = [8, 8]\n\
                [[material]]\nname = \"m\"\nmodel = \"lambert\"\n";
    for (tail, field) in [
        (
            "[[shape]]\ntype = \"mesh\"\nfile = \"/dev/zero\"\nmaterial = \"m\"\n",
            "shape[0].file",
        ),
        (
            "[[light]]\ntype = \"environment\"\nmap = \"/dev/urandom\"\n",
            "light[0].map",
        ),
    ] {
        std::fs::write(dir.join("s.toml"), format!("{head}{tail}")).unwrap();
        let o = illum(&["render", "s.toml", "-o", "o.pfm"], &dir);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.contains(field) && err.contains("not a regular file"),
            "{err}"
        );
    }
    let o = illum(&["render", "/dev/zero"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn messages_say_what_is_wrong_and_where() {
    let dir = workdir("messages");
    // Invalid UTF-8: its line and column (there were none).
    std::fs::write(dir.join("latin1.toml"), b"[camera]\n# caf\xe9\n").unwrap();
    // More data than the header declares (it was accepted).
    let mut pfm = b"PF\n1 1\n-1\n".to_vec();
    pfm.extend([1f32, 2.0, 3.0, 4.0].iter().flat_map(|v| v.to_le_bytes()));
    std::fs::write(dir.join("long.pfm"), pfm).unwrap();
    let lambert = "model = \"lambert\", reflectance = 0.5";
    for (args, want) in [
        (
            &["render", "latin1.toml"][..],
            "latin1.toml:2:6: (encoding)",
        ),
        (
            &["compare-images", "long.pfm", "long.pfm"],
            "longer than its header",
        ),
        // Negative radiance gave a negative irradiance.
        (&["radiometry", "sun", "--radiance=-1"], "at least 0"),
        // No samples gave an albedo of 0 (exit 0).
        (
            &["brdf", "albedo", "--material", lambert, "--samples", "0"],
            "--samples",
        ),
        // EXR bytes were written into a .png.
        (
            &[
                "render",
                "--res",
                "4x4",
                "--spp",
                "1",
                "--checkpoint",
                "c.png",
            ],
            "must end in .exr",
        ),
    ] {
        let o = illum(args, &dir);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
    }
    assert!(!dir.join("c.png").exists());
    // A direction of huge components is a direction ("must not be zero"
    // before), and a material may have a name (a "duplicate key" before).
    for wi in ["1e308,0,1e308", "1e-320,0,1e-320"] {
        let o = illum(
            &[
                "brdf",
                "eval",
                "--material",
                &format!("name = \"matte\", {lambert}"),
                "--wi",
                wi,
                "--wo",
                "0,0,1",
            ],
            &dir,
        );
        assert!(o.status.success(), "{wi}: {}", stderr(&o));
        let f: f32 = stdout(&o)
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!((f - 0.5 / std::f32::consts::PI).abs() < 1e-6, "{wi}: {f}");
    }
}
