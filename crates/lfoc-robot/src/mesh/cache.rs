//! Approximations as text for the on-disk cache, and the cache key.

use super::{Approximation, HullParams};

/// A 128-bit digest (two FNV-style multiply-rotate lanes over 8-byte words) of the mesh
/// bytes, the scale and the parameters, in hex: the cache key. Not a cryptographic hash: the
/// cache is the user's own directory, and a collision only reuses another mesh's pieces.
pub fn cache_key(bytes: &[u8], scale: [f64; 3], params: &HullParams) -> String {
    let mut lanes: [u64; 2] = [0xcbf2_9ce4_8422_2325, 0x6c62_272e_07bb_0142];
    const PRIMES: [u64; 2] = [0x0000_0100_0000_01b3, 0x9e37_79b9_7f4a_7c15];
    let mut eat = |word: u64| {
        for (h, p) in lanes.iter_mut().zip(PRIMES) {
            *h = (*h ^ word).wrapping_mul(p).rotate_left(29);
        }
    };
    let mut chunks = bytes.chunks_exact(8);
    for c in &mut chunks {
        eat(u64::from_le_bytes([
            c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7],
        ]));
    }
    let mut tail = [0u8; 8];
    tail[..chunks.remainder().len()].copy_from_slice(chunks.remainder());
    eat(u64::from_le_bytes(tail));
    eat(bytes.len() as u64);
    for s in scale {
        eat(s.to_bits());
    }
    eat(params.max_excess.to_bits());
    eat(u64::from(params.resolution) << 32 | u64::from(params.max_pieces));
    for c in FORMAT.bytes() {
        eat(u64::from(c));
    }
    format!("{:016x}{:016x}", lanes[0], lanes[1])
}

/// The first line of a cached approximation; a change of algorithm changes it.
const FORMAT: &str = "lfoc-hull 4";

/// The approximation as text, for the cache: exact (`f64` round-trips through `{:?}`).
pub fn encode(a: &Approximation) -> String {
    let mut out = format!(
        "{FORMAT}\nexcess {:?}\nhull_excess {:?}\ntriangles {}\nedges {} {}\n",
        a.excess, a.hull_excess, a.triangles, a.open_edges, a.non_manifold_edges
    );
    for piece in &a.pieces {
        out.push_str(&format!("piece {}\n", piece.len()));
        for [x, y, z] in piece {
            out.push_str(&format!("{x:?} {y:?} {z:?}\n"));
        }
    }
    out
}

/// The text of [`encode`], or `None` when it is not (a stale or damaged cache entry).
pub fn decode(text: &str) -> Option<Approximation> {
    let mut lines = text.lines();
    if lines.next()? != FORMAT {
        return None;
    }
    let mut field = |name: &str| -> Option<String> {
        let line = lines.next()?;
        Some(line.strip_prefix(name)?.strip_prefix(' ')?.to_owned())
    };
    let excess: f64 = field("excess")?.parse().ok()?;
    let hull_excess: f64 = field("hull_excess")?.parse().ok()?;
    let triangles: usize = field("triangles")?.parse().ok()?;
    let edges = field("edges")?;
    let (open, over) = edges.split_once(' ')?;
    let (open_edges, non_manifold_edges) = (open.parse().ok()?, over.parse().ok()?);
    let mut pieces = Vec::new();
    while let Some(line) = lines.next() {
        let n: usize = line.strip_prefix("piece ")?.parse().ok()?;
        let mut piece = Vec::with_capacity(n.min(1 << 16));
        for _ in 0..n {
            let mut c = lines.next()?.split(' ').map(str::parse::<f64>);
            let p = [c.next()?.ok()?, c.next()?.ok()?, c.next()?.ok()?];
            if c.next().is_some() || !p.iter().all(|v| v.is_finite()) {
                return None;
            }
            piece.push(p);
        }
        if piece.len() < 4 {
            return None;
        }
        pieces.push(piece);
    }
    (!pieces.is_empty()).then_some(Approximation {
        pieces,
        excess,
        hull_excess,
        triangles,
        open_edges,
        non_manifold_edges,
    })
}
