//! Wavefront OBJ meshes: `v` positions, `vn` normals, `f` polygons (fan-
//! triangulated; each triangle remembers its polygon), `s` smoothing groups;
//! every other statement (texture coordinates, objects, groups, materials,
//! lines, points, curves, extensions) is read past. Indices may be negative (relative to the end). A vertex is a
//! (position, normal) pair as the faces use it; normals are kept where every
//! vertex has one. Errors name the line.

use std::collections::HashMap;
use std::path::Path;

use glam::Vec3;

use crate::geometry::Mesh;

/// Loads an OBJ file; the error is a message for the scene's error report.
pub fn load_obj(path: &Path) -> Result<Mesh, String> {
    let bytes = crate::files::read_input(path)
        .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    parse_obj(&bytes).map_err(|e| format!("{}: {e}", path.display()))
}

/// The most triangles a mesh may have (about 10 GiB with its BVH).
pub const MAX_MESH_TRIANGLES: usize = 1 << 26;

/// Parses OBJ text.
pub fn parse_obj(bytes: &[u8]) -> Result<Mesh, String> {
    parse_obj_capped(bytes, MAX_MESH_TRIANGLES)
}

/// [`parse_obj`] with at most `max_triangles` triangles.
fn parse_obj_capped(bytes: &[u8], max_triangles: usize) -> Result<Mesh, String> {
    // Bytes that are not UTF-8 (a Latin-1 comment, say) cannot matter to
    // the statements read here; a byte-order mark is dropped.
    let text = String::from_utf8_lossy(bytes);
    let text = text.trim_start_matches('\u{feff}');
    let mut reader = Reader {
        max_triangles,
        ..Reader::default()
    };
    // A line ending in a backslash continues on the next.
    let mut joined = String::new();
    let mut first_line = 0;
    for (n, line) in text.lines().enumerate() {
        if joined.is_empty() {
            first_line = n + 1;
        }
        match line.strip_suffix('\\') {
            Some(part) => {
                joined.push_str(part);
                joined.push(' ');
            }
            None => {
                joined.push_str(line);
                reader
                    .line(&joined)
                    .map_err(|e| format!("line {first_line}: {e}"))?;
                joined.clear();
            }
        }
    }
    reader.finish()
}

#[derive(Default)]
struct Reader {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    /// Mesh vertices by (position, normal) index, and the mesh so far.
    vertices: HashMap<(u32, Option<u32>), u32>,
    mesh_positions: Vec<Vec3>,
    mesh_normals: Vec<Option<Vec3>>,
    indices: Vec<[u32; 3]>,
    polygons: Vec<u32>,
    /// The current smoothing group (0: off) and whether any `s` appeared.
    group: u32,
    any_group: bool,
    smoothing: Vec<u32>,
    faces: u32,
    max_triangles: usize,
}

impl Reader {
    fn line(&mut self, line: &str) -> Result<(), String> {
        let line = line.split('#').next().unwrap_or("");
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else {
            return Ok(());
        };
        let words: Vec<&str> = words.collect();
        match keyword {
            "v" => self.positions.push(vector("v", &words)?),
            "vn" => self.normals.push(vector("vn", &words)?.normalize_or_zero()),
            "f" => self.face(&words)?,
            "s" => {
                self.any_group = true;
                self.group = match words.first() {
                    Some(&"off") => 0,
                    Some(w) => w
                        .parse()
                        .map_err(|_| format!("s {w}: a smoothing group is a number or off"))?,
                    None => return Err("s needs a group number or off".into()),
                };
            }
            // Materials included: the scene file assigns the material.
            _ => {}
        }
        Ok(())
    }

    fn face(&mut self, words: &[&str]) -> Result<(), String> {
        if words.len() < 3 {
            return Err(format!(
                "a face needs 3 or more vertices, not {}",
                words.len()
            ));
        }
        let corners = words
            .iter()
            .map(|w| self.vertex(w))
            .collect::<Result<Vec<u32>, String>>()?;
        if self.indices.len() + corners.len() - 2 > self.max_triangles {
            return Err(format!(
                "more than the {} triangles a mesh may have",
                self.max_triangles
            ));
        }
        for k in 1..corners.len() - 1 {
            self.indices.push([corners[0], corners[k], corners[k + 1]]);
            self.polygons.push(self.faces);
            self.smoothing.push(self.group);
        }
        self.faces += 1;
        Ok(())
    }

    /// The mesh vertex of a face corner `p`, `p/t`, `p//n` or `p/t/n`.
    fn vertex(&mut self, word: &str) -> Result<u32, String> {
        let mut parts = word.split('/');
        let position = index(parts.next(), self.positions.len(), "position", word)?
            .ok_or_else(|| format!("{word}: no position index"))?;
        let _texture = parts.next();
        let normal = index(parts.next(), self.normals.len(), "normal", word)?;
        let next = self.mesh_positions.len() as u32;
        let v = *self.vertices.entry((position, normal)).or_insert(next);
        if v == next {
            self.mesh_positions.push(self.positions[position as usize]);
            self.mesh_normals
                .push(normal.map(|n| self.normals[n as usize]));
        }
        Ok(v)
    }

    fn finish(self) -> Result<Mesh, String> {
        if self.indices.is_empty() {
            return Err("the file holds no faces".into());
        }
        let normals = self
            .mesh_normals
            .iter()
            .copied()
            .collect::<Option<Vec<Vec3>>>();
        Ok(Mesh {
            positions: self.mesh_positions,
            normals,
            indices: self.indices,
            polygons: Some(self.polygons),
            smoothing: self.any_group.then_some(self.smoothing),
        })
    }
}

/// x y z of a `v` or `vn` line (more numbers, a w or a vertex colour, are
/// allowed and unused).
fn vector(keyword: &str, words: &[&str]) -> Result<Vec3, String> {
    if words.len() < 3 {
        return Err(format!("{keyword} needs 3 numbers, not {}", words.len()));
    }
    let mut v = [0.0f32; 3];
    for (x, w) in v.iter_mut().zip(words) {
        *x = w
            .parse::<f32>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("{keyword}: '{w}' is not a finite number"))?;
    }
    Ok(Vec3::from_array(v))
}

/// A 1-based (or negative, from the end) index among `count` items, as
/// 0-based; `None` when the part is absent or empty.
fn index(part: Option<&str>, count: usize, what: &str, word: &str) -> Result<Option<u32>, String> {
    let Some(part) = part.filter(|p| !p.is_empty()) else {
        return Ok(None);
    };
    let i: i64 = part
        .parse()
        .map_err(|_| format!("{word}: '{part}' is not an index"))?;
    let resolved = if i < 0 { count as i64 + i } else { i - 1 };
    if i == 0 || resolved < 0 || resolved >= count as i64 {
        return Err(format!(
            "{word}: {what} index {i} out of range ({count} so far)"
        ));
    }
    Ok(Some(resolved as u32))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mesh_beyond_the_triangle_cap_is_refused_at_its_line() {
        let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 1 2 3 4\n";
        assert_eq!(parse_obj_capped(obj, 3).unwrap().triangle_count(), 3);
        let e = parse_obj_capped(obj, 2).unwrap_err();
        assert_eq!(e, "line 6: more than the 2 triangles a mesh may have");
    }

    #[test]
    fn quads_are_triangulated_and_normals_kept() {
        let obj = b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n";
        let m = parse_obj(obj).unwrap();
        assert_eq!(m.triangle_count(), 2);
        assert_eq!(m.polygons, Some(vec![0, 0]), "one polygon");
        assert_eq!(m.face_normal(0), Vec3::Z);
        assert_eq!(m.normals.as_ref().unwrap()[0], Vec3::Z);
        assert_eq!(m.smoothing, None, "no s statement");
    }

    #[test]
    fn every_index_form_negative_indices_and_continued_lines() {
        let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n\
            f 1/1/1 2/1/1 \\\n 3/1/1\nf -3 -2 -1\nf 1/1 2/1 3/1 # comment\ng x\nusemtl m\n";
        let m = parse_obj(obj).unwrap();
        assert_eq!(m.triangle_count(), 3);
        assert_eq!(m.polygons, Some(vec![0, 1, 2]));
        // (position, normal) pairs: three with the normal, three without.
        assert_eq!(m.positions.len(), 6);
        assert_eq!(m.normals, None, "not every vertex has a normal");
        assert_eq!(m.indices[1], m.indices[2], "p and p/t are the same vertex");
    }

    #[test]
    fn windows_line_ends_a_byte_order_mark_and_latin_1_comments_are_read() {
        let mut obj = "\u{feff}v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\n# caf"
            .as_bytes()
            .to_vec();
        obj.extend([0xE9, b'\r', b'\n']); // é in Latin-1
        obj.extend(b"f 1 2 3\r\n");
        let m = parse_obj(&obj).unwrap();
        assert_eq!(m.triangle_count(), 1);
        assert_eq!(m.positions[1], Vec3::X);
        // A vertex colour after the position (a common extension).
        let coloured = parse_obj(b"v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n");
        assert_eq!(coloured.unwrap().positions[2], Vec3::Y);
    }

    #[test]
    fn smoothing_groups_are_kept_per_triangle() {
        let obj = b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\ns 1\nf 1 3 4\ns off\nf 1 2 4\ns 2\nf 2 3 4 1\n";
        let m = parse_obj(obj).unwrap();
        // Before the first s statement, smoothing is off (group 0).
        assert_eq!(m.smoothing, Some(vec![0, 1, 0, 2, 2]));
    }

    #[test]
    fn broken_files_are_errors_that_name_the_line() {
        let error = |text: &[u8]| parse_obj(text).unwrap_err();
        assert!(
            error(b"v 0 0 0\nf 1 2 3\n").starts_with("line 2: 2: position index 2 out of range")
        );
        assert_eq!(error(b"# nothing\n"), "the file holds no faces");
        assert!(error(b"v 0 0\n").starts_with("line 1: v needs 3 numbers"));
        assert!(error(b"v 0 0 nan\n").contains("not a finite number"));
        assert!(error(b"v 0 0 0\nv 1 0 0\nf 1 2\n").starts_with("line 3: a face needs 3"));
        assert!(error(b"v 0 0 0\nf 1 0 1\n").contains("index 0 out of range"));
        assert!(error(b"s x\n").contains("smoothing group"));
        assert!(
            load_obj(Path::new("/nonexistent/x.obj"))
                .unwrap_err()
                .contains("/nonexistent/x.obj")
        );
    }
}
