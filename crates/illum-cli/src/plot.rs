//! Charts as SVG: line charts, polar lobe plots and hemisphere heat maps,
//! drawn by the project's own code; [`save`] writes them as SVG or, through
//! resvg, as PNG.

use std::fmt::Write;
use std::path::Path;

use anyhow::{Context, Result};
use base64::prelude::{BASE64_STANDARD, Engine as _};

use crate::BadInput;

/// Writes an SVG document to `path` as SVG text or, for `.png`, rasterized
/// at twice its size (text in the system's sans-serif font).
pub fn save(svg: &str, path: &Path) -> Result<()> {
    save_at(svg, path, 2.0)
}

/// [`save`] with the PNG rasterized at `scale` times the SVG's size.
pub fn save_at(svg: &str, path: &Path, scale: f32) -> Result<()> {
    match illum::film::extension(path).as_deref() {
        Some("svg") => illum::film::write_bytes(path, svg.as_bytes())?,
        Some("png") => {
            let mut options = resvg::usvg::Options::default();
            let fonts = options.fontdb_mut();
            fonts.load_system_fonts();
            // "sans-serif" maps to Arial by default; use a sans face this system has.
            let sans = fonts
                .faces()
                .flat_map(|f| f.families.iter().map(|(name, _)| name.clone()))
                .find(|name| name.contains("Sans") && !name.contains("Mono"));
            if let Some(family) = sans {
                fonts.set_sans_serif_family(family);
            }
            let tree = resvg::usvg::Tree::from_str(svg, &options).context("internal SVG")?;
            let size = tree
                .size()
                .to_int_size()
                .scale_by(scale)
                .context("image size")?;
            let mut pixmap =
                resvg::tiny_skia::Pixmap::new(size.width(), size.height()).context("image size")?;
            resvg::render(
                &tree,
                resvg::tiny_skia::Transform::from_scale(scale, scale),
                &mut pixmap.as_mut(),
            );
            let png = pixmap.encode_png().context("PNG encoding")?;
            illum::film::write_bytes(path, &png)?;
        }
        _ => {
            return Err(BadInput(format!(
                "{}: the extension must be .svg or .png",
                path.display()
            ))
            .into());
        }
    }
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// One curve: a label and its points (x, y).
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// A chart with linear or logarithmic (base 10) axes.
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
}

const W: f64 = 640.0;
const H: f64 = 420.0;
const LEFT: f64 = 80.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 60.0;
const COLORS: [&str; 4] = ["#1f5fa8", "#c0392b", "#2e8b57", "#8e44ad"];
/// Dash patterns, so that curves that coincide stay distinguishable.
const DASHES: [&str; 4] = [
    "",
    r#"stroke-dasharray="8 4""#,
    r#"stroke-dasharray="2 3""#,
    r#"stroke-dasharray="10 3 2 3""#,
];

/// Three significant digits.
fn short(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if !(1e-2..1e4).contains(&v.abs()) {
        format!("{v:.2e}")
    } else {
        let decimals = (2 - v.abs().log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    }
}

/// Tick positions for an axis range: decades on a log axis, a 1-2-5 step on
/// a linear one.
fn ticks(lo: f64, hi: f64, log: bool) -> Vec<f64> {
    if log {
        return (lo.floor() as i32..=hi.ceil() as i32)
            .map(f64::from)
            .filter(|t| *t >= lo && *t <= hi)
            .collect();
    }
    let raw = (hi - lo) / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(mag * 10.0);
    let mut t = (lo / step).ceil() * step;
    let mut out = Vec::new();
    while t <= hi + 1e-9 * step {
        out.push(t);
        t += step;
    }
    out
}

fn label(v: f64, log: bool) -> String {
    if log {
        format!("1e{}", v as i32)
    } else if v.abs() >= 1e4 || (v != 0.0 && v.abs() < 1e-2) {
        format!("{v:.1e}")
    } else {
        format!("{}", (v * 1e6).round() / 1e6)
    }
}

impl Chart {
    /// The chart as an SVG document.
    pub fn to_svg(&self) -> String {
        let tx = |v: f64| if self.log_x { v.log10() } else { v };
        let ty = |v: f64| if self.log_y { v.log10() } else { v };
        let pts: Vec<(f64, f64)> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|&(x, y)| (tx(x), ty(y))))
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect();
        let (mut x0, mut x1) = pts
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
        let (mut y0, mut y1) = pts
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
        if x1 <= x0 {
            (x0, x1) = (x0 - 1.0, x0 + 1.0);
        }
        if y1 <= y0 {
            (y0, y1) = (y0 - 1.0, y0 + 1.0);
        }
        if !self.log_y {
            y0 = y0.min(0.0);
        }
        let px = |x: f64| LEFT + (x - x0) / (x1 - x0) * (W - LEFT - RIGHT);
        let py = |y: f64| H - BOTTOM - (y - y0) / (y1 - y0) * (H - TOP - BOTTOM);
        let mut s = svg_open(W, H, &self.title, 15);
        for t in ticks(x0, x1, self.log_x) {
            let x = px(t);
            let _ = writeln!(
                s,
                r##"<line x1="{x:.1}" y1="{TOP}" x2="{x:.1}" y2="{}" stroke="#e4e4e4"/>"##,
                H - BOTTOM
            );
            let _ = writeln!(
                s,
                r#"<text x="{x:.1}" y="{}" text-anchor="middle">{}</text>"#,
                H - BOTTOM + 16.0,
                label(t, self.log_x)
            );
        }
        for t in ticks(y0, y1, self.log_y) {
            let y = py(t);
            let _ = writeln!(
                s,
                r##"<line x1="{LEFT}" y1="{y:.1}" x2="{}" y2="{y:.1}" stroke="#e4e4e4"/>"##,
                W - RIGHT
            );
            let _ = writeln!(
                s,
                r#"<text x="{}" y="{:.1}" text-anchor="end">{}</text>"#,
                LEFT - 6.0,
                y + 4.0,
                label(t, self.log_y)
            );
        }
        let _ = writeln!(
            s,
            r##"<rect x="{LEFT}" y="{TOP}" width="{}" height="{}" fill="none" stroke="#333"/>"##,
            W - LEFT - RIGHT,
            H - TOP - BOTTOM
        );
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
            (LEFT + W - RIGHT) / 2.0,
            H - 18.0,
            esc(&self.x_label)
        );
        let _ = writeln!(
            s,
            r#"<text x="18" y="{}" text-anchor="middle" transform="rotate(-90 18 {})">{}</text>"#,
            (TOP + H - BOTTOM) / 2.0,
            (TOP + H - BOTTOM) / 2.0,
            esc(&self.y_label)
        );
        for (i, series) in self.series.iter().enumerate() {
            let color = COLORS[i % COLORS.len()];
            let path: Vec<String> = series
                .points
                .iter()
                .map(|&(x, y)| (tx(x), ty(y)))
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(|(x, y)| format!("{:.2},{:.2}", px(x), py(y)))
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline fill="none" stroke="{color}" stroke-width="2" points="{}"/>"#,
                path.join(" ")
            );
            let ly = TOP + 18.0 + 18.0 * i as f64;
            let _ = writeln!(
                s,
                r#"<line x1="{}" y1="{ly}" x2="{}" y2="{ly}" stroke="{color}" stroke-width="2"/>"#,
                W - 260.0,
                W - 235.0
            );
            let _ = writeln!(
                s,
                r#"<text x="{}" y="{}">{}</text>"#,
                W - 228.0,
                ly + 4.0,
                esc(&series.label)
            );
        }
        s.push_str("</svg>\n");
        s
    }
}

/// Polar plots in the plane of incidence: one panel per incidence angle θ_i
/// (light from the upper left), each with curves r(θ_o), θ_o from −90°
/// (left) through 0 (the normal, up) to 90° (right), as (θ_o [rad], r).
pub struct Polar {
    pub title: String,
    pub panels: Vec<(f32, Vec<Series>)>,
}

impl Polar {
    pub fn to_svg(&self) -> String {
        const PW: f64 = 380.0;
        const R: f64 = 160.0;
        let width = PW * self.panels.len().max(1) as f64;
        let height = 300.0 + 18.0 * self.panels.first().map_or(0, |p| p.1.len()) as f64;
        let mut s = svg_open(width, height, &self.title, 15);
        for (p, (incidence, series)) in self.panels.iter().enumerate() {
            let (cx, cy) = (PW * p as f64 + PW / 2.0, 230.0);
            let max = series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1))
                .filter(|v| v.is_finite())
                .fold(0.0f64, f64::max);
            let scale = if max > 0.0 { R / max } else { 1.0 };
            let _ = writeln!(
                s,
                r#"<text x="{cx}" y="48" text-anchor="middle">θ_i = {incidence}°</text>"#
            );
            // Guides: half circles at quarters of the maximum, rays every 30°.
            for q in 1..=4 {
                let r = R * q as f64 / 4.0;
                let _ = writeln!(
                    s,
                    r##"<path d="M {:.1} {cy} A {r:.1} {r:.1} 0 0 1 {:.1} {cy}" fill="none" stroke="#e0e0e0"/>"##,
                    cx - r,
                    cx + r
                );
                if q % 2 == 0 {
                    let v = max * q as f64 / 4.0;
                    let _ = writeln!(
                        s,
                        r##"<text x="{:.1}" y="{}" font-size="10" fill="#777" text-anchor="middle">{}</text>"##,
                        cx + r,
                        cy + 14.0,
                        short(v)
                    );
                }
            }
            for k in -3..=3 {
                let t = k as f64 * std::f64::consts::PI / 6.0;
                let _ = writeln!(
                    s,
                    r##"<line x1="{cx}" y1="{cy}" x2="{:.1}" y2="{:.1}" stroke="#e0e0e0"/>"##,
                    cx + R * t.sin(),
                    cy - R * t.cos()
                );
            }
            let _ = writeln!(
                s,
                r##"<line x1="{}" y1="{cy}" x2="{}" y2="{cy}" stroke="#333"/>"##,
                cx - R - 10.0,
                cx + R + 10.0
            );
            // The incident direction (an arrow towards the surface) and the mirror direction.
            let ti = (*incidence as f64).to_radians();
            let (lx, ly) = (cx - R * ti.sin(), cy - R * ti.cos());
            let _ = writeln!(
                s,
                r##"<line x1="{lx:.1}" y1="{ly:.1}" x2="{cx}" y2="{cy}" stroke="#999" stroke-width="1.5" stroke-dasharray="6 3"/>"##
            );
            let _ = writeln!(
                s,
                r##"<text x="{:.1}" y="{:.1}" fill="#777" text-anchor="middle">L</text>"##,
                lx - 8.0 * ti.sin(),
                ly - 8.0 * ti.cos()
            );
            let _ = writeln!(
                s,
                r##"<line x1="{cx}" y1="{cy}" x2="{:.1}" y2="{:.1}" stroke="#bbb" stroke-dasharray="2 3"/>"##,
                cx + R * ti.sin(),
                cy - R * ti.cos()
            );
            for (i, series) in series.iter().enumerate() {
                let color = COLORS[i % COLORS.len()];
                let pts: Vec<String> = series
                    .points
                    .iter()
                    .filter(|(_, r)| r.is_finite())
                    .map(|&(t, r)| {
                        format!(
                            "{:.2},{:.2}",
                            cx + r * scale * t.sin(),
                            cy - r * scale * t.cos()
                        )
                    })
                    .collect();
                let _ = writeln!(
                    s,
                    r#"<polyline fill="none" stroke="{color}" stroke-width="2" {} points="{}"/>"#,
                    DASHES[i % DASHES.len()],
                    pts.join(" ")
                );
                if p == 0 {
                    let ly = 262.0 + 18.0 * i as f64;
                    let _ = writeln!(
                        s,
                        r#"<line x1="20" y1="{ly}" x2="45" y2="{ly}" stroke="{color}" stroke-width="2" {}/>"#,
                        DASHES[i % DASHES.len()]
                    );
                    let _ = writeln!(
                        s,
                        r#"<text x="52" y="{}">{}</text>"#,
                        ly + 4.0,
                        esc(&series.label)
                    );
                }
            }
        }
        s.push_str("</svg>\n");
        s
    }
}

/// Heat maps of values on the unit disk (the hemisphere seen from above),
/// one panel per material, `size` × `size` cells, row-major from the top;
/// `None` outside the disk. The colour scale is shared by all panels.
pub struct Heatmap {
    pub title: String,
    pub size: usize,
    pub panels: Vec<(String, Vec<Option<f64>>)>,
}

/// A perceptually ordered dark-to-bright colour ramp (blue, teal, yellow).
fn ramp(t: f64) -> String {
    let [r, g, b] = ramp_rgb(t);
    format!("#{r:02x}{g:02x}{b:02x}")
}

fn ramp_rgb(t: f64) -> [u8; 3] {
    let stops = [
        (0.0, [20.0, 24.0, 82.0]),
        (0.35, [33.0, 118.0, 142.0]),
        (0.7, [94.0, 201.0, 98.0]),
        (1.0, [253.0, 231.0, 37.0]),
    ];
    let t = t.clamp(0.0, 1.0);
    let k = stops
        .iter()
        .rposition(|s| s.0 <= t)
        .unwrap_or(0)
        .min(stops.len() - 2);
    let (a, b) = (stops[k], stops[k + 1]);
    let f = (t - a.0) / (b.0 - a.0);
    [0, 1, 2].map(|i| (a.1[i] + f * (b.1[i] - a.1[i])).round() as u8)
}

impl Heatmap {
    pub fn to_svg(&self) -> String {
        const PANEL: f64 = 260.0;
        // Wide enough for the title even with one panel.
        let width = ((PANEL + 30.0) * self.panels.len().max(1) as f64 + 30.0).max(620.0);
        let height = PANEL + 110.0;
        let max = self
            .panels
            .iter()
            .flat_map(|p| p.1.iter().flatten())
            .fold(0.0f64, |m, v| m.max(*v));
        let mut s = svg_open(width, height, &self.title, 14);
        for (p, (label, values)) in self.panels.iter().enumerate() {
            let x0 = 30.0 + p as f64 * (PANEL + 30.0);
            let y0 = 40.0;
            // The cells as an embedded PNG (transparent outside the disk).
            let mut img = image::RgbaImage::new(self.size as u32, self.size as u32);
            for (i, v) in values.iter().enumerate() {
                if let Some(v) = v {
                    let t = if max > 0.0 { v / max } else { 0.0 };
                    let [r, g, b] = ramp_rgb(t);
                    img.put_pixel(
                        (i % self.size) as u32,
                        (i / self.size) as u32,
                        image::Rgba([r, g, b, 255]),
                    );
                }
            }
            let mut png = Vec::new();
            img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
                .expect("in-memory PNG");
            let _ = writeln!(
                s,
                r#"<image x="{x0}" y="{y0}" width="{PANEL}" height="{PANEL}" style="image-rendering:pixelated" href="data:image/png;base64,{}"/>"#,
                BASE64_STANDARD.encode(&png)
            );
            let _ = writeln!(
                s,
                r##"<circle cx="{}" cy="{}" r="{}" fill="none" stroke="#333"/>"##,
                x0 + PANEL / 2.0,
                y0 + PANEL / 2.0,
                PANEL / 2.0
            );
            let _ = writeln!(
                s,
                r#"<text x="{}" y="{}" text-anchor="middle" font-size="10">{}</text>"#,
                x0 + PANEL / 2.0,
                y0 + PANEL + 18.0,
                esc(&ellipsis(label, 48))
            );
        }
        // The colour scale.
        let (bx, by, bw) = (30.0, height - 40.0, 200.0);
        for k in 0..50 {
            let _ = writeln!(
                s,
                r#"<rect x="{:.1}" y="{by}" width="4.1" height="10" fill="{}"/>"#,
                bx + k as f64 * bw / 50.0,
                ramp(k as f64 / 49.0)
            );
        }
        let _ = writeln!(s, r#"<text x="{bx}" y="{}">0</text>"#, by + 24.0);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="end">{}</text>"#,
            bx + bw,
            by + 24.0,
            short(max)
        );
        s.push_str("</svg>\n");
        s
    }
}

/// The opening of an SVG document: white background and a centred title.
pub fn svg_open(width: f64, height: f64, title: &str, title_size: u32) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(
        s,
        r#"<rect width="{width}" height="{height}" fill="white"/>"#
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="24" text-anchor="middle" font-size="{title_size}">{}</text>"#,
        width / 2.0,
        esc(title)
    );
    s
}

/// At most `n` characters, with an ellipsis when cut.
fn ellipsis(t: &str, n: usize) -> String {
    if t.chars().count() <= n {
        t.to_owned()
    } else {
        t.chars().take(n - 1).chain(['…']).collect()
    }
}

fn esc(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_cover_the_range_with_round_steps() {
        let t = ticks(0.0, 1.0, false);
        let want = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0];
        assert_eq!(t.len(), want.len());
        assert!(
            t.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12),
            "{t:?}"
        );
        assert_eq!(ticks(-3.2, 1.5, true), vec![-3.0, -2.0, -1.0, 0.0, 1.0]);
    }

    #[test]
    fn svg_has_one_polyline_per_series() {
        let c = Chart {
            title: "t <1>".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            log_x: true,
            log_y: false,
            series: vec![
                Series {
                    label: "a".into(),
                    points: vec![(1.0, 1.0), (10.0, 2.0)],
                },
                Series {
                    label: "b".into(),
                    points: vec![(1.0, 0.5), (100.0, 0.0)],
                },
            ],
        };
        let svg = c.to_svg();
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert!(svg.contains("t &lt;1&gt;"));
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
    }
}
