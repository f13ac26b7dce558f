//! The library's modules form layers that only point down: a module may use
//! the modules of the layers below its own, never one beside or above it.
//! This test reads every `crate::…` path outside the unit tests of every
//! source file and fails on a path that points up or sideways (see
//! `docs/architecture.md`).

use std::path::{Path, PathBuf};

/// The layers, lowest first. `Error` and `Result` are the crate root's
/// re-exports of `error`.
const LAYERS: &[&[&str]] = &[
    &["error", "Error", "Result", "hash", "stats"],
    &["files", "lanes", "sampling", "spectrum"],
    &["geometry", "distribution", "params"],
    &["film", "radiometry"],
    &["brdf", "light"],
    &["accel"],
    &["scene"],
    &["shade"],
    &["spectral"],
    &["raster", "trace"],
    &["render"],
];

fn layer(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

/// The top-level modules that `text` names in `crate::…` paths, outside
/// comments and outside a trailing `#[cfg(test)] mod tests`.
fn imports(text: &str) -> Vec<String> {
    let text = match text.find("#[cfg(test)]\nmod tests") {
        Some(i) => &text[..i],
        None => text,
    };
    let code: String = text
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .map(|l| format!("{l}\n"))
        .collect();
    let ident = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    let mut out = Vec::new();
    for (i, _) in code.match_indices("crate::") {
        let rest = &code[i + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            // The names at the group's top level: after `{` or a `,`.
            let mut depth = 1;
            let mut expect_name = true;
            for (j, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            break;
                        }
                    }
                    ',' if depth == 1 => expect_name = true,
                    c if c.is_whitespace() => {}
                    _ if expect_name && depth == 1 => {
                        out.push(ident(&group[j..]));
                        expect_name = false;
                    }
                    _ => {}
                }
            }
        } else {
            out.push(ident(rest));
        }
    }
    out.retain(|m| !m.is_empty() && m != "self");
    out
}

/// Every upward or sideways import of the files: "file: module -> module".
fn violations(files: &[(PathBuf, String)], root: &Path) -> Vec<String> {
    let mut found = Vec::new();
    for (path, text) in files {
        let relative = path.strip_prefix(root).expect("a file under the root");
        let top = relative
            .components()
            .next()
            .and_then(|c| c.as_os_str().to_str())
            .expect("a file name")
            .trim_end_matches(".rs");
        if top == "lib" {
            continue;
        }
        let Some(own) = layer(top) else {
            found.push(format!(
                "{}: module `{top}` has no layer",
                relative.display()
            ));
            continue;
        };
        for m in imports(text) {
            if m == top {
                continue;
            }
            match layer(&m) {
                Some(l) if l < own => {}
                Some(_) => found.push(format!("{}: {top} -> {m}", relative.display())),
                None => found.push(format!(
                    "{}: {top} -> `{m}`, which has no layer",
                    relative.display()
                )),
            }
        }
    }
    found
}

/// The library's source files, without the files that hold only tests.
fn sources(dir: &Path, out: &mut Vec<(PathBuf, String)>) {
    for entry in std::fs::read_dir(dir).expect("the source directory") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            sources(&path, out);
            continue;
        }
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        let test_only =
            name == "tests.rs" || name == "test_support.rs" || name.ends_with("_tests.rs");
        if name.ends_with(".rs") && !test_only {
            let text = std::fs::read_to_string(&path).expect("a source file");
            out.push((path, text));
        }
    }
}

#[test]
fn modules_import_only_the_layers_below_their_own() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&root, &mut files);
    assert!(files.len() > 50, "{} files", files.len());
    let found = violations(&files, &root);
    assert!(
        found.is_empty(),
        "imports that do not point down:\n{}",
        found.join("\n")
    );
}

#[test]
fn a_scene_module_that_imports_a_renderer_fails() {
    let root = Path::new("/src");
    let files = [
        (
            root.join("scene/parse.rs"),
            "use crate::geometry::Vec3;\nuse crate::{\n    brdf::Model,\n    raster::{ShadingMode, Interpolation},\n};\n// use crate::render::nothing;\n".to_string(),
        ),
        (
            root.join("shade.rs"),
            "use crate::scene::Scene;\nfn f() { crate::trace::direct::radiance(); }\n".to_string(),
        ),
        (
            root.join("light/area.rs"),
            "use crate::brdf::Lambert;\n#[cfg(test)]\nmod tests {\n    use crate::render::render;\n}\n".to_string(),
        ),
    ];
    assert_eq!(
        violations(&files, root),
        [
            "scene/parse.rs: scene -> raster",
            "shade.rs: shade -> trace",
            "light/area.rs: light -> brdf",
        ]
    );
}
