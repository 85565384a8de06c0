//! [`FastField`] to and from bytes, without I/O.
//!
//! Layout, little-endian throughout:
//!
//! ```text
//!   magic "HSWFASTG" | format version u32 | 0u32
//!   mesh hash u64 | density f64 | G f64 | params: cell_m, near_m, band_m, depth_m, far_m (f64)
//!   vertex count u64 | vertices (3 f64 each) | face count u64 | faces (3 u32 each)
//!   grid origin (3 f64) | grid dims (3 u32) | node count u64
//!   cell count u64 | cells (u32 linear grid index, increasing) | near start (cells + 1, u32)
//!   near count u64 | near faces (u32) | coefficients (128 f32 per cell)
//!   checksum u64 (word-wise FNV-1a over everything before it, zero-padded to 8 bytes)
//! ```
//!
//! [`FastField::from_bytes`] checks, in this order: magic, version, length, checksum, then that
//! the key (mesh hash, density, G, parameters) is the one the caller expects, then the contents'
//! consistency (the mesh is validated again and must hash to the stored value).

use crate::error::AsteroidError;
use crate::fast::{FastField, FastFieldKey, FastFieldParams, Grid, COEFS};
use crate::gravity::Polyhedron;
use crate::mesh::Mesh;

/// The bytes' first 8.
const MAGIC: &[u8; 8] = b"HSWFASTG";

/// Version of the layout; bumped whenever it or the meaning of its numbers changes.
pub const FORMAT_VERSION: u32 = 1;

/// Word-wise FNV-1a: each 64-bit word is xored in and the state multiplied by the FNV prime (a
/// bijection of the state), so any change confined to one word always changes the result.
pub(crate) struct Checksum(u64);

impl Checksum {
    pub(crate) fn new() -> Self {
        Checksum(0xcbf2_9ce4_8422_2325)
    }
    pub(crate) fn word(&mut self, w: u64) {
        self.0 = (self.0 ^ w).wrapping_mul(0x0000_0100_0000_01b3);
    }
    pub(crate) fn finish(&self) -> u64 {
        self.0
    }
    fn of(bytes: &[u8]) -> u64 {
        let mut h = Checksum::new();
        h.word(bytes.len() as u64);
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            h.word(u64::from_le_bytes(c.try_into().expect("8 bytes")));
        }
        let mut tail = [0u8; 8];
        tail[..chunks.remainder().len()].copy_from_slice(chunks.remainder());
        h.word(u64::from_le_bytes(tail));
        h.finish()
    }
}

impl FastField {
    /// The field as bytes (see the module docs for the layout). Same field, same bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Vec::with_capacity(1024 + self.records.len() * 4 + self.cells.len() * 8);
        w.extend_from_slice(MAGIC);
        put_u32(&mut w, FORMAT_VERSION);
        put_u32(&mut w, 0);
        put_u64(&mut w, self.key.mesh_hash);
        put_f64(&mut w, self.key.density_kg_m3);
        put_f64(&mut w, self.key.gravitational_constant);
        for (_, v) in self.key.params.named() {
            put_f64(&mut w, v);
        }
        put_u64(&mut w, self.mesh.vertices().len() as u64);
        for v in self.mesh.vertices() {
            v.iter().for_each(|&x| put_f64(&mut w, x));
        }
        put_u64(&mut w, self.mesh.faces().len() as u64);
        for f in self.mesh.faces() {
            f.iter().for_each(|&i| put_u32(&mut w, i));
        }
        self.origin.iter().for_each(|&x| put_f64(&mut w, x));
        self.dims.iter().for_each(|&d| put_u32(&mut w, d));
        put_u64(&mut w, self.nodes as u64);
        put_u64(&mut w, self.cells.len() as u64);
        self.cells.iter().for_each(|&c| put_u32(&mut w, c));
        let records: Vec<(&[u32], &[u32])> = self.offsets.iter().map(|&o| self.record(o as usize)).collect();
        let mut start = 0u32;
        put_u32(&mut w, start);
        for (near, _) in &records {
            start += near.len() as u32;
            put_u32(&mut w, start);
        }
        put_u64(&mut w, u64::from(start));
        records.iter().for_each(|(near, _)| near.iter().for_each(|&f| put_u32(&mut w, f)));
        records.iter().for_each(|(_, coef)| coef.iter().for_each(|&c| put_u32(&mut w, c)));
        let sum = Checksum::of(&w);
        put_u64(&mut w, sum);
        w
    }

    /// Reads a field written by [`FastField::to_bytes`], refusing bytes that are corrupt, of
    /// another format version, or built for another key than `expected` (compare
    /// [`FastFieldKey::new`] of the polyhedron and parameters the caller means to use).
    pub fn from_bytes(bytes: &[u8], expected: &FastFieldKey) -> Result<FastField, AsteroidError> {
        let format = |reason: String| AsteroidError::FieldFormat { reason };
        if bytes.len() < 16 || &bytes[..8] != MAGIC {
            return Err(format("not a hopswarm fast field (bad magic)".into()));
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if version != FORMAT_VERSION {
            return Err(format(format!("format version {version}, this build reads version {FORMAT_VERSION}")));
        }
        if bytes.len() < 24 {
            return Err(format(format!("truncated: {} bytes", bytes.len())));
        }
        let (body, tail) = bytes.split_at(bytes.len() - 8);
        let stored = u64::from_le_bytes(tail.try_into().expect("8 bytes"));
        let actual = Checksum::of(body);
        if stored != actual {
            return Err(format(format!(
                "checksum mismatch (stored {stored:016x}, computed {actual:016x}): corrupt data"
            )));
        }
        let mut r = Reader { bytes: body, at: 16 };
        let key = FastFieldKey {
            mesh_hash: r.u64()?,
            density_kg_m3: r.f64()?,
            gravitational_constant: r.f64()?,
            params: FastFieldParams::from_values([r.f64()?, r.f64()?, r.f64()?, r.f64()?, r.f64()?]),
        };
        check_key(&key, expected)?;
        let nv = r.count(24)?;
        let vertices: Vec<[f64; 3]> = (0..nv).map(|_| Ok([r.f64()?, r.f64()?, r.f64()?])).collect::<Result<_, _>>()?;
        let nf = r.count(12)?;
        let faces: Vec<[u32; 3]> = (0..nf).map(|_| Ok([r.u32()?, r.u32()?, r.u32()?])).collect::<Result<_, _>>()?;
        let mesh = Mesh::new(vertices, faces).map_err(|e| format(format!("stored mesh is invalid: {e}")))?;
        if mesh.content_hash() != key.mesh_hash {
            return Err(format(format!(
                "stored mesh hashes to {:016x}, the header says {:016x}",
                mesh.content_hash(),
                key.mesh_hash
            )));
        }
        let exact = Polyhedron::new(&mesh, key.density_kg_m3, key.gravitational_constant)?;
        let origin = [r.f64()?, r.f64()?, r.f64()?];
        let dims = [r.u32()?, r.u32()?, r.u32()?];
        let grid = Grid { origin, dims, cell_m: key.params.cell_m };
        let nodes = r.u64()? as usize;
        let n_cells = r.count(4)?;
        let cells: Vec<u32> = (0..n_cells).map(|_| r.u32()).collect::<Result<_, _>>()?;
        let near_start: Vec<u32> = (0..=n_cells).map(|_| r.u32()).collect::<Result<_, _>>()?;
        let n_near = r.count(4)?;
        let near: Vec<u32> = (0..n_near).map(|_| r.u32()).collect::<Result<_, _>>()?;
        let n_coef = n_cells.checked_mul(COEFS).ok_or_else(|| format("cell count overflows".into()))?;
        if r.remaining() != n_coef * 4 {
            return Err(format(format!("{} coefficient bytes for {n_cells} cells", r.remaining())));
        }
        let coef: Vec<f32> = (0..n_coef).map(|_| r.u32().map(f32::from_bits)).collect::<Result<_, _>>()?;
        let total = dims.iter().try_fold(1usize, |t, &d| t.checked_mul(d as usize)).unwrap_or(usize::MAX);
        let origin_ok = origin.iter().all(|x| x.is_finite()) && dims.iter().all(|&d| d > 0);
        if !origin_ok || total > 1_000_000_000 {
            return Err(format(format!("bad grid: origin {origin:?}, dims {dims:?}")));
        }
        if cells.windows(2).any(|w| w[0] >= w[1]) || cells.last().is_some_and(|&c| c as usize >= total) {
            return Err(format("cell indices are not increasing inside the grid".into()));
        }
        let starts_ok = near_start[0] == 0
            && near_start.windows(2).all(|w| w[0] <= w[1])
            && near_start[n_cells] as usize == near.len();
        if !starts_ok || near.iter().any(|&f| f as usize >= nf) {
            return Err(format("near-face lists are inconsistent".into()));
        }
        if n_cells * (3 + COEFS) + 9 * near.len() >= crate::fast::NO_CELL as usize {
            return Err(format(format!("{n_cells} cells and {} near faces do not fit in u32 offsets", near.len())));
        }
        let mut field = FastField::assemble(key, mesh, exact, &grid);
        let lists: Vec<Vec<u32>> = near_start.windows(2).map(|w| near[w[0] as usize..w[1] as usize].to_vec()).collect();
        field.set_cells(cells, &lists, &coef);
        if field.nodes != nodes {
            return Err(format(format!("{nodes} nodes stored, the cells need {}", field.nodes)));
        }
        Ok(field)
    }
}

fn check_key(found: &FastFieldKey, expected: &FastFieldKey) -> Result<(), AsteroidError> {
    let mismatch = |what, e: String, f: String| Err(AsteroidError::FieldMismatch { what, expected: e, found: f });
    if found.mesh_hash != expected.mesh_hash {
        return mismatch("mesh hash", format!("{:016x}", expected.mesh_hash), format!("{:016x}", found.mesh_hash));
    }
    let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
    if !same(found.density_kg_m3, expected.density_kg_m3) {
        return mismatch(
            "density kg/m^3",
            format!("{:?}", expected.density_kg_m3),
            format!("{:?}", found.density_kg_m3),
        );
    }
    if !same(found.gravitational_constant, expected.gravitational_constant) {
        return mismatch(
            "gravitational constant",
            format!("{:?}", expected.gravitational_constant),
            format!("{:?}", found.gravitational_constant),
        );
    }
    for ((name, f), (_, e)) in found.params.named().into_iter().zip(expected.params.named()) {
        if !same(f, e) {
            return mismatch(name, format!("{e:?}"), format!("{f:?}"));
        }
    }
    Ok(())
}

fn put_u32(w: &mut Vec<u8>, x: u32) {
    w.extend_from_slice(&x.to_le_bytes());
}
fn put_u64(w: &mut Vec<u8>, x: u64) {
    w.extend_from_slice(&x.to_le_bytes());
}
fn put_f64(w: &mut Vec<u8>, x: f64) {
    put_u64(w, x.to_bits());
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], AsteroidError> {
        let end = self.at + N;
        let s = self.bytes.get(self.at..end).ok_or_else(|| AsteroidError::FieldFormat {
            reason: format!("truncated at byte {} of {}", self.at, self.bytes.len()),
        })?;
        self.at = end;
        Ok(s.try_into().expect("N bytes"))
    }
    fn u32(&mut self) -> Result<u32, AsteroidError> {
        Ok(u32::from_le_bytes(self.take()?))
    }
    fn u64(&mut self) -> Result<u64, AsteroidError> {
        Ok(u64::from_le_bytes(self.take()?))
    }
    fn f64(&mut self) -> Result<f64, AsteroidError> {
        Ok(f64::from_bits(self.u64()?))
    }
    /// A count of items of `size` bytes each that must fit in what is left.
    fn count(&mut self, size: usize) -> Result<usize, AsteroidError> {
        let n = self.u64()?;
        if n.checked_mul(size as u64).is_none_or(|b| b > self.remaining() as u64) {
            return Err(AsteroidError::FieldFormat {
                reason: format!("count {n} at byte {} exceeds the {} bytes left", self.at - 8, self.remaining()),
            });
        }
        Ok(n as usize)
    }
    fn remaining(&self) -> usize {
        self.bytes.len() - self.at
    }
}
