//! Wavefront OBJ meshes (through `tobj`): polygons are fan-triangulated
//! (each triangle remembers its polygon), and vertex normals kept where
//! every vertex has one.

use std::io::BufRead;
use std::path::Path;

use glam::Vec3;

use crate::geometry::Mesh;

fn options() -> tobj::LoadOptions {
    tobj::LoadOptions {
        single_index: true,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    }
}

/// Loads an OBJ file; the error is a message for the scene's error report.
pub fn load_obj(path: &Path) -> Result<Mesh, String> {
    let file =
        std::fs::File::open(path).map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    read(&mut std::io::BufReader::new(file)).map_err(|e| format!("{}: {e}", path.display()))
}

/// Parses OBJ text.
pub fn parse_obj(bytes: &[u8]) -> Result<Mesh, String> {
    read(&mut std::io::BufReader::new(bytes))
}

fn read(reader: &mut impl BufRead) -> Result<Mesh, String> {
    // Materials (.mtl) are not used: the scene file assigns the material.
    let (models, _) = tobj::load_obj_buf(reader, &options(), |_| Ok(Default::default()))
        .map_err(|e| format!("not a valid OBJ file: {e}"))?;
    let mut mesh = Mesh::default();
    for model in models {
        let m = model.mesh;
        let positions: Vec<Vec3> = m
            .positions
            .chunks_exact(3)
            .map(|p| Vec3::new(p[0], p[1], p[2]))
            .collect();
        let normals = (m.normals.len() == m.positions.len() && !m.normals.is_empty()).then(|| {
            m.normals
                .chunks_exact(3)
                .map(|n| Vec3::new(n[0], n[1], n[2]).normalize_or_zero())
                .collect()
        });
        let count = positions.len() as u32;
        // Polygons fan-triangulated from their first vertex, each keeping
        // its number for flat shading.
        let arities: Vec<u32> = if m.face_arities.is_empty() {
            vec![3; m.indices.len() / 3]
        } else {
            m.face_arities.clone()
        };
        let mut indices: Vec<[u32; 3]> = Vec::with_capacity(m.indices.len() / 3);
        let mut polygons = Vec::with_capacity(indices.capacity());
        let mut start = 0usize;
        for (face, &n) in arities.iter().enumerate() {
            let v = &m.indices[start..start + n as usize];
            for k in 1..v.len().saturating_sub(1) {
                indices.push([v[0], v[k], v[k + 1]]);
                polygons.push(face as u32);
            }
            start += n as usize;
        }
        if let Some(bad) = indices.iter().flatten().find(|&&i| i >= count) {
            return Err(format!(
                "vertex index {} out of range (model has {count} vertices)",
                bad + 1
            ));
        }
        if positions.iter().any(|p| !p.is_finite()) {
            return Err("a vertex position is not a finite number".into());
        }
        mesh.append(Mesh {
            positions,
            normals,
            indices,
            polygons: Some(polygons),
        });
    }
    if mesh.indices.is_empty() {
        return Err("the file holds no triangles".into());
    }
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quads_are_triangulated_and_normals_kept() {
        let obj = b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n";
        let m = parse_obj(obj).unwrap();
        assert_eq!(m.triangle_count(), 2);
        assert_eq!(m.polygons, Some(vec![0, 0]), "one polygon");
        assert_eq!(m.face_normal(0), Vec3::Z);
        assert_eq!(m.normals.as_ref().unwrap()[0], Vec3::Z);
    }

    #[test]
    fn broken_files_are_errors() {
        assert!(parse_obj(b"v 0 0 0\nf 1 2 3\n").is_err());
        assert!(parse_obj(b"# nothing\n").is_err());
        assert!(
            load_obj(Path::new("/nonexistent/x.obj"))
                .unwrap_err()
                .contains("/nonexistent/x.obj")
        );
    }
}
