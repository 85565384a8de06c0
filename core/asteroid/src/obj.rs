//! Wavefront OBJ text to a validated [`Mesh`].
//!
//! Reads `v x y z` (extra values such as `w` or vertex colours are ignored) and `f i j k` with
//! 1-based indices, negative (relative) indices, and the `i/t`, `i//n`, `i/t/n` corner forms
//! (texture and normal indices are ignored). `#` starts a comment; blank lines and every other
//! statement (`vn`, `vt`, `o`, `g`, `s`, `usemtl`, `mtllib`, `l`, ...) are skipped. Faces with
//! more than three corners are rejected rather than triangulated, so face numbers in errors and
//! in the mesh stay those of the file.
//!
//! Coordinates are multiplied by `metres_per_unit` (1000 for a model in km) before validation.

use crate::error::{AsteroidError, FaceRef, VertexRef};
use crate::mesh::{Mesh, Source};

/// Parses OBJ text whose coordinates are in units of `metres_per_unit` metres and validates
/// the result (see [`Mesh::new`]). Errors name the offending line, face or edge.
///
/// ```
/// let tetra = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
/// let mesh = hopswarm_asteroid::parse_obj(tetra, 1000.0).unwrap(); // km -> m
/// assert!((mesh.volume_m3() - 1e9 / 6.0).abs() < 1e-3);
/// ```
pub fn parse_obj(text: &str, metres_per_unit: f64) -> Result<Mesh, AsteroidError> {
    if !(metres_per_unit.is_finite() && metres_per_unit > 0.0) {
        return Err(AsteroidError::BadScale(metres_per_unit));
    }
    let mut vertices: Vec<[f64; 3]> = Vec::new();
    let mut vertex_lines: Vec<usize> = Vec::new();
    // Raw 1-based or negative indices, resolved once all vertices are known.
    let mut raw_faces: Vec<[i64; 3]> = Vec::new();
    let mut face_lines: Vec<usize> = Vec::new();

    for (i, full_line) in text.lines().enumerate() {
        let line_no = i + 1;
        let line = full_line.split('#').next().unwrap_or("");
        let mut tokens = line.split_whitespace();
        match tokens.next() {
            Some("v") => {
                let mut xyz = [0.0; 3];
                for (k, c) in xyz.iter_mut().enumerate() {
                    let token = tokens.next().ok_or_else(|| AsteroidError::Syntax {
                        line: line_no,
                        reason: format!("vertex has {k} coordinates, expected 3"),
                    })?;
                    let value: f64 = token.parse().map_err(|_| AsteroidError::Syntax {
                        line: line_no,
                        reason: format!("vertex coordinate {token:?} is not a number"),
                    })?;
                    *c = value * metres_per_unit;
                }
                vertices.push(xyz);
                vertex_lines.push(line_no);
            }
            Some("f") => {
                let face = FaceRef { index: raw_faces.len(), line: Some(line_no) };
                let corners: Vec<&str> = tokens.collect();
                if corners.len() != 3 {
                    return Err(AsteroidError::NotATriangle { face, corners: corners.len() });
                }
                let mut idx = [0i64; 3];
                for (slot, corner) in idx.iter_mut().zip(&corners) {
                    let first = corner.split('/').next().unwrap_or("");
                    let raw: i64 = first.parse().map_err(|_| AsteroidError::Syntax {
                        line: line_no,
                        reason: format!("face corner {corner:?} does not start with a vertex index"),
                    })?;
                    // Negative indices count back from the last vertex defined so far.
                    *slot = if raw < 0 { vertices.len() as i64 + raw + 1 } else { raw };
                    if raw == 0 || *slot < 1 {
                        return Err(AsteroidError::IndexOutOfRange { face, index: raw, vertex_count: vertices.len() });
                    }
                }
                raw_faces.push(idx);
                face_lines.push(line_no);
            }
            _ => {}
        }
    }

    let vertex_count = vertices.len();
    let mut faces = Vec::with_capacity(raw_faces.len());
    for (index, raw) in raw_faces.iter().enumerate() {
        let mut face = [0u32; 3];
        for (slot, &one_based) in face.iter_mut().zip(raw) {
            if one_based < 1 || one_based as u64 > vertex_count as u64 || one_based > u32::MAX as i64 {
                return Err(AsteroidError::IndexOutOfRange {
                    face: FaceRef { index, line: Some(face_lines[index]) },
                    index: one_based,
                    vertex_count,
                });
            }
            *slot = (one_based - 1) as u32;
        }
        faces.push(face);
    }
    // Report non-finite coordinates with their line before the generic validation does.
    for (index, v) in vertices.iter().enumerate() {
        if let Some(&value) = v.iter().find(|c| !c.is_finite()) {
            return Err(AsteroidError::NonFiniteVertex {
                vertex: VertexRef { index, line: Some(vertex_lines[index]) },
                value,
            });
        }
    }
    Mesh::validated(vertices, faces, Source { face_lines: Some(&face_lines), vertex_lines: Some(&vertex_lines) })
}
