//! The crate's one error type.
//!
//! Every variant carries the offending values; `Display` is one line, context first. Face and
//! vertex numbers are 0-based indices into [`Mesh::faces`](crate::Mesh::faces) and
//! [`Mesh::vertices`](crate::Mesh::vertices) (an OBJ file's `f 13 41 8` is vertices 12, 40, 7);
//! `line` is the 1-based line of the OBJ text when the mesh came from one.

use std::fmt;

/// Where a face came from: its index and, for meshes parsed from OBJ text, its line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FaceRef {
    /// 0-based face index.
    pub index: usize,
    /// 1-based line in the OBJ text, if any.
    pub line: Option<usize>,
}

impl fmt::Display for FaceRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "face {} (line {line})", self.index),
            None => write!(f, "face {}", self.index),
        }
    }
}

/// Where a vertex came from: its index and, for meshes parsed from OBJ text, its line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VertexRef {
    /// 0-based vertex index.
    pub index: usize,
    /// 1-based line in the OBJ text, if any.
    pub line: Option<usize>,
}

impl fmt::Display for VertexRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "vertex {} (line {line})", self.index),
            None => write!(f, "vertex {}", self.index),
        }
    }
}

/// Why a mesh or a gravity model could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AsteroidError {
    /// A line of OBJ text that is not understood.
    #[error("line {line}: {reason}")]
    Syntax { line: usize, reason: String },
    /// A vertex coordinate (after scaling) that is NaN or infinite.
    #[error("{vertex}: coordinate {value} is not finite")]
    NonFiniteVertex { vertex: VertexRef, value: f64 },
    /// A face naming a vertex that does not exist. `index` is as written: 1-based (or negative,
    /// relative) for OBJ text, 0-based for [`Mesh::new`](crate::Mesh::new).
    #[error("{face}: vertex index {index} is out of range (the mesh has {vertex_count} vertices)")]
    IndexOutOfRange { face: FaceRef, index: i64, vertex_count: usize },
    /// A face that is not a triangle.
    #[error("{face}: has {corners} corners, only triangles are supported")]
    NotATriangle { face: FaceRef, corners: usize },
    /// A face with a repeated vertex or (numerically) zero area.
    #[error("{face}: degenerate triangle {a}-{b}-{c} ({reason})")]
    DegenerateFace { face: FaceRef, a: u32, b: u32, c: u32, reason: &'static str },
    /// The same triangle twice.
    #[error("{face}: duplicates {first} (vertices {a}-{b}-{c})")]
    DuplicateFace { face: FaceRef, first: FaceRef, a: u32, b: u32, c: u32 },
    /// A face whose three edges all run the same way as their neighbours' edges.
    #[error("{face}: flipped, its edges {a}-{b}, {b}-{c}, {c}-{a} are each used twice in the same direction")]
    FlippedFace { face: FaceRef, a: u32, b: u32, c: u32 },
    /// A directed edge used by two faces (inconsistent orientation or a non-manifold edge).
    #[error("{face}: edge {a}-{b} is used twice in the same direction (also by {first})")]
    DuplicateDirectedEdge { face: FaceRef, first: FaceRef, a: u32, b: u32 },
    /// A directed edge without its reverse: the surface has a hole (a boundary edge).
    #[error("{face}: edge {a}-{b} has no matching edge {b}-{a} (the surface is not closed)")]
    OpenEdge { face: FaceRef, a: u32, b: u32 },
    /// A connected part of the surface that encloses negative volume (faces point inward).
    #[error(
        "{face}: the closed surface through this face has signed volume {volume_m3:e} m^3 <= 0 (faces point inward)"
    )]
    InwardSurface { face: FaceRef, volume_m3: f64 },
    /// A mesh without faces.
    #[error("the mesh has no faces")]
    Empty,
    /// The OBJ unit scale is not a positive finite number.
    #[error("unit scale {0} m per unit is not positive and finite")]
    BadScale(f64),
    /// A density that is not positive and finite.
    #[error("density {0} kg/m^3 is not positive and finite")]
    BadDensity(f64),
    /// A gravitational constant that is not positive and finite.
    #[error("gravitational constant {0} m^3/(kg s^2) is not positive and finite")]
    BadGravitationalConstant(f64),
    /// A [`FastFieldParams`](crate::FastFieldParams) value out of range.
    #[error("fast field parameter {name} = {value}: {reason}")]
    BadFieldParam { name: &'static str, value: f64, reason: &'static str },
    /// A [`Polyhedron`](crate::Polyhedron) and a [`Mesh`](crate::Mesh) that do not belong together.
    #[error("the polyhedron was built from mesh {expected:016x}, the mesh given hashes to {found:016x}")]
    MeshMismatch { expected: u64, found: u64 },
    /// Serialised fast-field bytes that cannot be read (wrong magic or version, truncated,
    /// checksum mismatch, inconsistent contents).
    #[error("fast field data: {reason}")]
    FieldFormat { reason: String },
    /// Serialised fast-field bytes that are valid but built for another mesh, density,
    /// gravitational constant or parameters.
    #[error("fast field data was built for {what} {found}, expected {expected}")]
    FieldMismatch { what: &'static str, expected: String, found: String },
}
