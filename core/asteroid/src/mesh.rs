//! A validated closed triangle mesh in metres, and its mass properties.
//!
//! Invariants of every [`Mesh`] (checked by [`Mesh::new`] and [`parse_obj`](crate::parse_obj), in
//! this order, the first failure reported):
//! 1. at least one face; every coordinate finite;
//! 2. every index in range; no triangle with a repeated vertex or (numerically) zero area
//!    (height below 1e-12 of its longest edge);
//! 3. no triangle listed twice (in any vertex order);
//! 4. every directed edge `a-b` used by one face only (a face whose three edges all clash with
//!    their neighbours is reported as flipped);
//! 5. every directed edge matched by its reverse `b-a` (closed: no holes), so each edge has
//!    exactly two faces and the orientation is consistent;
//! 6. every connected part of the surface encloses positive signed volume (outward normals,
//!    faces counter-clockwise seen from outside).
//!
//! Not checked: self-intersection, and vertices shared by otherwise separate sheets. Unused
//! vertices are allowed (they carry no mass).
//!
//! Mass properties follow from the divergence theorem over the signed tetrahedra spanned by each
//! face and a reference point (the bounding-box centre, to limit cancellation).

use crate::error::{AsteroidError, FaceRef, VertexRef};

/// A closed, consistently outward-oriented triangle mesh. Coordinates in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    vertices: Vec<[f64; 3]>,
    faces: Vec<[u32; 3]>,
}

/// Line numbers for error messages when the mesh came from OBJ text.
pub(crate) struct Source<'a> {
    pub face_lines: Option<&'a [usize]>,
    pub vertex_lines: Option<&'a [usize]>,
}

impl Source<'_> {
    fn face(&self, index: usize) -> FaceRef {
        FaceRef { index, line: self.face_lines.map(|l| l[index]) }
    }
    fn vertex(&self, index: usize) -> VertexRef {
        VertexRef { index, line: self.vertex_lines.map(|l| l[index]) }
    }
}

impl Mesh {
    /// Validates `vertices` (metres) and `faces` (0-based vertex indices, counter-clockwise seen
    /// from outside) and builds the mesh. See the module docs for the checks.
    pub fn new(vertices: Vec<[f64; 3]>, faces: Vec<[u32; 3]>) -> Result<Self, AsteroidError> {
        Self::validated(vertices, faces, Source { face_lines: None, vertex_lines: None })
    }

    pub(crate) fn validated(
        vertices: Vec<[f64; 3]>,
        faces: Vec<[u32; 3]>,
        src: Source<'_>,
    ) -> Result<Self, AsteroidError> {
        validate(&vertices, &faces, &src)?;
        Ok(Mesh { vertices, faces })
    }

    /// The cube `[-h, h]^3` (metres) as 8 vertices and 12 outward triangles: the reference body
    /// of `cube_reference.csv` (h = 1) and a cheap closed mesh for tests.
    pub fn cube(half_edge_m: f64) -> Result<Self, AsteroidError> {
        let v: Vec<[f64; 3]> = (0..8u32)
            .map(|i| [(i & 1) as f64 * 2.0 - 1.0, (i >> 1 & 1) as f64 * 2.0 - 1.0, (i >> 2 & 1) as f64 * 2.0 - 1.0])
            .map(|c| c.map(|x| x * half_edge_m))
            .collect();
        let f = vec![
            [0, 2, 3],
            [0, 3, 1],
            [4, 5, 7],
            [4, 7, 6],
            [0, 1, 5],
            [0, 5, 4],
            [2, 6, 7],
            [2, 7, 3],
            [0, 4, 6],
            [0, 6, 2],
            [1, 3, 7],
            [1, 7, 5],
        ];
        Mesh::new(v, f)
    }

    /// Vertex positions in metres.
    pub fn vertices(&self) -> &[[f64; 3]] {
        &self.vertices
    }

    /// Triangles as 0-based vertex indices, counter-clockwise seen from outside.
    pub fn faces(&self) -> &[[u32; 3]] {
        &self.faces
    }

    /// The three corners of face `f`.
    pub fn triangle(&self, f: usize) -> [[f64; 3]; 3] {
        self.faces[f].map(|i| self.vertices[i as usize])
    }

    /// Number of undirected edges (`3 F / 2` for a closed mesh).
    pub fn edge_count(&self) -> usize {
        self.faces.len() * 3 / 2
    }

    /// Axis-aligned bounding box `(min, max)` of the vertices, metres.
    pub fn bounding_box_m(&self) -> ([f64; 3], [f64; 3]) {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for v in &self.vertices {
            for k in 0..3 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
        }
        (lo, hi)
    }

    /// Enclosed volume, m^3 (positive).
    pub fn volume_m3(&self) -> f64 {
        self.moments().volume
    }

    /// Surface area, m^2.
    pub fn surface_area_m2(&self) -> f64 {
        (0..self.faces.len())
            .map(|f| {
                let [a, b, c] = self.triangle(f);
                0.5 * norm(cross(sub(b, a), sub(c, a)))
            })
            .sum()
    }

    /// Centroid of the enclosed volume (the centre of mass at uniform density), metres.
    pub fn centroid_m(&self) -> [f64; 3] {
        let m = self.moments();
        add(m.origin, m.first)
    }

    /// Inertia tensor about the centroid in the mesh axes, for unit density (m^5; multiply by the
    /// density in kg/m^3 for kg m^2). `J = tr(C) I - C` with `C = ∫ x x^T dV` about the centroid.
    pub fn inertia_unit_density(&self) -> [[f64; 3]; 3] {
        let m = self.moments();
        let mut c = m.second;
        let d = m.first;
        for i in 0..3 {
            for j in i..3 {
                c[i][j] -= m.volume * (d[i] * d[j]);
                c[j][i] = c[i][j];
            }
        }
        let tr = c[0][0] + c[1][1] + c[2][2];
        let mut inertia = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                inertia[i][j] = if i == j { tr } else { 0.0 } - c[i][j];
            }
        }
        inertia
    }

    /// A stable 64-bit content hash (FNV-1a over a format tag, the counts, every coordinate's
    /// IEEE-754 bits and every index, little-endian). Same mesh, same hash, on every platform;
    /// meant as a cache key, not for security.
    pub fn content_hash(&self) -> u64 {
        let mut h = Fnv1a::new();
        h.bytes(b"hopswarm-mesh-v1");
        h.bytes(&(self.vertices.len() as u64).to_le_bytes());
        h.bytes(&(self.faces.len() as u64).to_le_bytes());
        for v in &self.vertices {
            for c in v {
                h.bytes(&c.to_bits().to_le_bytes());
            }
        }
        for f in &self.faces {
            for i in f {
                h.bytes(&i.to_le_bytes());
            }
        }
        h.finish()
    }

    /// Volume, first and second moments relative to the bounding-box centre.
    fn moments(&self) -> Moments {
        let (lo, hi) = self.bounding_box_m();
        let origin = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])];
        let mut volume = 0.0;
        let mut first = [0.0; 3];
        let mut second = [[0.0; 3]; 3];
        for f in 0..self.faces.len() {
            let [a, b, c] = self.triangle(f).map(|v| sub(v, origin));
            let det = dot(a, cross(b, c));
            volume += det / 6.0;
            let s = add(add(a, b), c);
            for k in 0..3 {
                first[k] += det / 24.0 * s[k];
            }
            // ∫ x x^T over the tetrahedron (0, a, b, c) = det/120 (a a^T + b b^T + c c^T + s s^T).
            for i in 0..3 {
                for j in 0..3 {
                    second[i][j] += det / 120.0 * (a[i] * a[j] + b[i] * b[j] + c[i] * c[j] + s[i] * s[j]);
                }
            }
        }
        let first = first.map(|x| x / volume);
        Moments { origin, volume, first, second }
    }
}

struct Moments {
    origin: [f64; 3],
    volume: f64,
    /// Centroid relative to `origin`.
    first: [f64; 3],
    /// ∫ x x^T dV relative to `origin`.
    second: [[f64; 3]; 3],
}

fn validate(vertices: &[[f64; 3]], faces: &[[u32; 3]], src: &Source<'_>) -> Result<(), AsteroidError> {
    if faces.is_empty() {
        return Err(AsteroidError::Empty);
    }
    for (index, v) in vertices.iter().enumerate() {
        if let Some(&value) = v.iter().find(|c| !c.is_finite()) {
            return Err(AsteroidError::NonFiniteVertex { vertex: src.vertex(index), value });
        }
    }
    for (index, f) in faces.iter().enumerate() {
        check_face(vertices, index, *f, src)?;
    }
    check_duplicate_faces(faces, src)?;
    let edges = check_directed_edges(faces, src)?;
    check_closed(faces, &edges, src)?;
    check_outward(vertices, faces, &edges, src)
}

#[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must fail the check
fn check_face(vertices: &[[f64; 3]], index: usize, f: [u32; 3], src: &Source<'_>) -> Result<(), AsteroidError> {
    let face = src.face(index);
    if let Some(&bad) = f.iter().find(|&&i| i as usize >= vertices.len()) {
        return Err(AsteroidError::IndexOutOfRange { face, index: bad as i64, vertex_count: vertices.len() });
    }
    let [a, b, c] = f;
    let degenerate = |reason| AsteroidError::DegenerateFace { face, a, b, c, reason };
    if a == b || b == c || c == a {
        return Err(degenerate("repeated vertex"));
    }
    let [p, q, r] = f.map(|i| vertices[i as usize]);
    let longest_sq = norm2(sub(q, p)).max(norm2(sub(r, q))).max(norm2(sub(p, r)));
    // |cross| = longest edge x height; degenerate when height <= 1e-12 longest edge. Written so
    // that a NaN (coordinates so large that differences overflow) also fails.
    let twice_area = norm(cross(sub(q, p), sub(r, p)));
    if !(twice_area > 1e-12 * longest_sq) {
        return Err(degenerate("zero area"));
    }
    Ok(())
}

fn check_duplicate_faces(faces: &[[u32; 3]], src: &Source<'_>) -> Result<(), AsteroidError> {
    let mut keyed: Vec<([u32; 3], usize)> = faces
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let mut k = *f;
            k.sort_unstable();
            (k, i)
        })
        .collect();
    keyed.sort_unstable();
    // (later face, first face) of the duplicate pair with the smallest later face.
    let worst = keyed.windows(2).filter(|w| w[0].0 == w[1].0).map(|w| (w[1].1, w[0].1)).min();
    match worst {
        None => Ok(()),
        Some((later, first)) => {
            let [a, b, c] = faces[later];
            Err(AsteroidError::DuplicateFace { face: src.face(later), first: src.face(first), a, b, c })
        }
    }
}

/// Directed edges `(from, to, face)`, sorted. Fails on a directed edge used twice.
fn check_directed_edges(faces: &[[u32; 3]], src: &Source<'_>) -> Result<Vec<(u32, u32, u32)>, AsteroidError> {
    let mut edges: Vec<(u32, u32, u32)> = Vec::with_capacity(faces.len() * 3);
    for (i, f) in faces.iter().enumerate() {
        for k in 0..3 {
            edges.push((f[k], f[(k + 1) % 3], i as u32));
        }
    }
    edges.sort_unstable();
    let mut clashes = vec![0u8; faces.len()];
    // (later face, first face, a, b) with the smallest later face.
    let mut worst: Option<(u32, u32, u32, u32)> = None;
    for w in edges.windows(2) {
        let ((a, b, first), (a2, b2, later)) = (w[0], w[1]);
        if (a, b) == (a2, b2) {
            clashes[first as usize] += 1;
            clashes[later as usize] += 1;
            if worst.is_none_or(|x| later < x.0) {
                worst = Some((later, first, a, b));
            }
        }
    }
    if let Some((later, first, a, b)) = worst {
        if let Some(flipped) = clashes.iter().position(|&n| n >= 3) {
            let [a, b, c] = faces[flipped];
            return Err(AsteroidError::FlippedFace { face: src.face(flipped), a, b, c });
        }
        return Err(AsteroidError::DuplicateDirectedEdge {
            face: src.face(later as usize),
            first: src.face(first as usize),
            a,
            b,
        });
    }
    Ok(edges)
}

fn has_edge(edges: &[(u32, u32, u32)], a: u32, b: u32) -> Option<u32> {
    let i = edges.partition_point(|e| (e.0, e.1) < (a, b));
    edges.get(i).filter(|e| (e.0, e.1) == (a, b)).map(|e| e.2)
}

fn check_closed(faces: &[[u32; 3]], edges: &[(u32, u32, u32)], src: &Source<'_>) -> Result<(), AsteroidError> {
    for (i, f) in faces.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (f[k], f[(k + 1) % 3]);
            if has_edge(edges, b, a).is_none() {
                return Err(AsteroidError::OpenEdge { face: src.face(i), a, b });
            }
        }
    }
    Ok(())
}

#[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must fail the check
fn check_outward(
    vertices: &[[f64; 3]],
    faces: &[[u32; 3]],
    edges: &[(u32, u32, u32)],
    src: &Source<'_>,
) -> Result<(), AsteroidError> {
    // Union-find over faces joined by their (now known to be paired) edges.
    let mut parent: Vec<u32> = (0..faces.len() as u32).collect();
    fn root(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            parent[x as usize] = parent[parent[x as usize] as usize];
            x = parent[x as usize];
        }
        x
    }
    for &(a, b, f) in edges {
        if a < b {
            let g = has_edge(edges, b, a).expect("closed mesh");
            let (rf, rg) = (root(&mut parent, f), root(&mut parent, g));
            if rf != rg {
                let (lo, hi) = (rf.min(rg), rf.max(rg));
                parent[hi as usize] = lo;
            }
        }
    }
    // Signed volume per component, relative to the first vertex of the first face (a closed
    // surface's signed volume does not depend on the reference point).
    let o = vertices[faces[0][0] as usize];
    let mut volume = vec![0.0f64; faces.len()];
    for (i, f) in faces.iter().enumerate() {
        let [a, b, c] = f.map(|v| sub(vertices[v as usize], o));
        let r = root(&mut parent, i as u32) as usize;
        volume[r] += dot(a, cross(b, c)) / 6.0;
    }
    for i in 0..faces.len() {
        // Roots are the smallest face of their component, so this names that face.
        if parent[i] == i as u32 && !(volume[i] > 0.0) {
            return Err(AsteroidError::InwardSurface { face: src.face(i), volume_m3: volume[i] });
        }
    }
    Ok(())
}

struct Fnv1a(u64);

impl Fnv1a {
    fn new() -> Self {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }
    fn bytes(&mut self, data: &[u8]) {
        for &b in data {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn finish(&self) -> u64 {
        self.0
    }
}

pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
pub(crate) fn norm2(a: [f64; 3]) -> f64 {
    dot(a, a)
}
pub(crate) fn norm(a: [f64; 3]) -> f64 {
    norm2(a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetra() -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let v = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let f = vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
        (v, f)
    }

    #[test]
    fn unit_tetrahedron_properties() {
        let (v, f) = tetra();
        let m = Mesh::new(v, f).unwrap();
        assert!((m.volume_m3() - 1.0 / 6.0).abs() < 1e-15);
        let c = m.centroid_m();
        for x in c {
            assert!((x - 0.25).abs() < 1e-15);
        }
        // Known inertia of the unit right tetrahedron about its centroid (unit density):
        // diagonal 1/80, off-diagonal +1/480.
        let j = m.inertia_unit_density();
        for i in 0..3 {
            for k in 0..3 {
                let want = if i == k { 1.0 / 80.0 } else { 1.0 / 480.0 };
                assert!((j[i][k] - want).abs() < 1e-15, "J[{i}][{k}] = {}", j[i][k]);
            }
        }
        assert!((m.surface_area_m2() - (1.5 + 3f64.sqrt() / 2.0)).abs() < 1e-14);
    }

    #[test]
    fn hash_changes_with_one_bit() {
        let (v, f) = tetra();
        let a = Mesh::new(v.clone(), f.clone()).unwrap();
        let mut v2 = v;
        v2[3][2] = f64::from_bits(v2[3][2].to_bits() + 1);
        let b = Mesh::new(v2, f).unwrap();
        assert_ne!(a.content_hash(), b.content_hash());
        assert_eq!(a.content_hash(), a.clone().content_hash());
    }

    #[test]
    fn inward_tetrahedron_is_rejected() {
        let (v, f) = tetra();
        let f: Vec<[u32; 3]> = f.into_iter().map(|[a, b, c]| [a, c, b]).collect();
        let err = Mesh::new(v, f).unwrap_err();
        assert!(matches!(err, AsteroidError::InwardSurface { .. }), "{err}");
    }
}
