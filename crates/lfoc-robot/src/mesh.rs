//! Collision meshes as convex pieces. The one module that names `mesh_loader` (the urdf-rs
//! authors' reader of STL, binary and ASCII, Collada and OBJ) and the one in this crate that
//! names `parry3d_f64` (its quickhull and its VHACD approximate convex decomposition).
//!
//! A mesh becomes its convex hull, or, where the hull lies more than
//! [`HullParams::max_excess`] outside the mesh (a concave body such as a waist with a stand), an
//! approximate convex decomposition whose pieces are the hulls of the mesh's own triangles in
//! each part (so together they still contain every vertex of the mesh). How far an
//! approximation lies outside the mesh is [`Approximation::excess`]: the largest distance from
//! a sample of the pieces' surface points (every vertex, edge midpoint and face centroid, and
//! three interior points of each face) to the mesh, points inside a closed mesh counting 0.
//!
//! Everything here is a pure function of bytes: reading the file, and keeping the result in an
//! on-disk cache, are the caller's (`target` reads through `World`; the CLI persists the cache,
//! see [`crate::target::HullCache`]).

use std::collections::BTreeMap;
use std::path::Path;

use parry3d_f64::math::Point;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{ConvexPolyhedron, TriMesh as ParryMesh, TriMeshFlags};
use parry3d_f64::transformation::try_convex_hull;
use parry3d_f64::transformation::vhacd::{VHACDParameters, VHACD};

/// Mesh files larger than this are refused before they are read (a 1,000,000-triangle binary
/// STL is 50 MB).
pub const MAX_MESH_BYTES: u64 = 64 << 20;
/// At most this many triangles per mesh: a collision mesh is a few thousand; more is a visual
/// scan that should be decimated first.
pub const MAX_TRIANGLES: usize = 1_000_000;
/// After `scale`, the mesh must measure between these (m) along its largest axis: outside it
/// the scale (or the file's unit) is wrong, e.g. millimetres read as metres.
pub const MIN_EXTENT: f64 = 1e-3;
pub const MAX_EXTENT: f64 = 20.0;
/// How far (m) a mesh vertex may lie outside its pieces: quickhull merges nearly coplanar faces
/// and can leave a vertex a few tens of µm out (36 µm on Fetch's e-stop mesh), a tenth of the
/// collision check's contact tolerance at most. Tested on every reference mesh.
pub const CONTAINMENT_TOLERANCE: f64 = 1e-4;
/// A mesh whose vertices all lie within this (m) of one plane has no volume to collide with.
pub const MIN_THICKNESS: f64 = 1e-5;

/// A triangle mesh in its file's frame, scaled (m).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    pub vertices: Vec<[f64; 3]>,
    pub triangles: Vec<[u32; 3]>,
}

/// Why a mesh cannot become collision geometry. The caller adds the file and the link.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MeshProblem {
    #[error("not a readable STL, Collada (.dae) or OBJ mesh: {reason}")]
    Unreadable { reason: String },
    #[error("the mesh has no triangles")]
    Empty,
    #[error(
        "the mesh has {count} triangles, more than the {limit} lfoc reads; decimate it (a \
         collision mesh needs a few thousand) or give primitives"
    )]
    TooManyTriangles { count: usize, limit: usize },
    #[error("vertex {index} is ({x}, {y}, {z}), not finite")]
    NonFinite {
        index: usize,
        x: f64,
        y: f64,
        z: f64,
    },
    #[error("triangle {index} names vertex {vertex}, but the mesh has {count} vertices")]
    BadIndex {
        index: usize,
        vertex: u32,
        count: usize,
    },
    #[error(
        "<mesh scale=\"{} {} {}\"> makes the mesh {extent:.6} m across; it must measure between \
         {MIN_EXTENT} and {MAX_EXTENT} m (is the file in millimetres? then scale=\"0.001 0.001 \
         0.001\")", scale[0], scale[1], scale[2]
    )]
    Scale { scale: [f64; 3], extent: f64 },
    #[error(
        "the mesh cannot be made convex pieces ({reason}); check that it is a solid, or give \
         primitives"
    )]
    Unapproximable { reason: String },
    #[error(
        "every vertex lies within {thickness:.2e} m of one plane: a flat mesh has no volume to \
         collide with; give it thickness or use a <box>"
    )]
    Flat { thickness: f64 },
}

/// How a mesh is approximated. Part of the cache key.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HullParams {
    /// The largest distance (m) the convex hull may lie outside the mesh before the mesh is
    /// decomposed instead.
    pub max_excess: f64,
    /// VHACD's voxel resolution along the longest axis.
    pub resolution: u32,
    /// VHACD's bound on the number of pieces.
    pub max_pieces: u32,
}

impl Default for HullParams {
    fn default() -> HullParams {
        HullParams {
            max_excess: 0.05,
            resolution: 32,
            max_pieces: 8,
        }
    }
}

/// A mesh as convex pieces, each given by the points whose hull it is (m, in the mesh's frame).
#[derive(Clone, Debug, PartialEq)]
pub struct Approximation {
    pub pieces: Vec<Vec<[f64; 3]>>,
    /// The sampled largest distance (m) of the pieces' surface outside the mesh.
    pub excess: f64,
    /// The same for the single convex hull (equal to `excess` when not decomposed).
    pub hull_excess: f64,
    pub triangles: usize,
    /// Edges that bound one triangle and edges that bound three or more (vertices merged by
    /// position): a closed manifold mesh has neither. Vendor meshes often have both; a hull
    /// does not need a closed mesh, and `excess` is then measured to the surface (so pieces
    /// crossing the inside count as outside, an overestimate).
    pub open_edges: usize,
    pub non_manifold_edges: usize,
}

/// Parse mesh bytes; `path` gives the format by its extension (or the content decides).
pub fn read(bytes: &[u8], path: &Path) -> Result<TriMesh, MeshProblem> {
    let unreadable = |reason: String| MeshProblem::Unreadable { reason };
    if bytes.is_empty() {
        return Err(unreadable("the file is empty".into()));
    }
    if let Some(count) = binary_stl_count(bytes, path) {
        if count > MAX_TRIANGLES {
            return Err(MeshProblem::TooManyTriangles {
                count,
                limit: MAX_TRIANGLES,
            });
        }
        let expected = 84 + 50 * count;
        if bytes.len() < expected {
            return Err(unreadable(format!(
                "a binary STL that declares {count} triangles ({expected} bytes), but the file \
                 has {} bytes: it is truncated",
                bytes.len()
            )));
        }
    }
    let loader = mesh_loader::Loader::default().merge_meshes(true);
    // An OBJ may name .mtl material files; collision needs none, so nothing more is read.
    let no_files = |p: &Path| -> std::io::Result<Vec<u8>> {
        Err(std::io::Error::new(
            std::io::ErrorKind::NotFound,
            format!("{}: not read (materials are not needed)", p.display()),
        ))
    };
    let scene = contained(|| loader.load_from_slice_with_reader(bytes, path, no_files))
        .map_err(|panic| unreadable(format!("the reader gave up ({panic})")))?
        .map_err(|e| unreadable(e.to_string()))?;
    let mut mesh = TriMesh::default();
    for m in &scene.meshes {
        let base = mesh.vertices.len() as u32;
        mesh.vertices
            .extend(m.vertices.iter().map(|v| v.map(f64::from)));
        mesh.triangles
            .extend(m.faces.iter().map(|f| f.map(|i| i.saturating_add(base))));
        if mesh.triangles.len() > MAX_TRIANGLES {
            return Err(MeshProblem::TooManyTriangles {
                count: mesh.triangles.len(),
                limit: MAX_TRIANGLES,
            });
        }
    }
    if mesh.triangles.is_empty() {
        return Err(MeshProblem::Empty);
    }
    for (index, v) in mesh.vertices.iter().enumerate() {
        if !v.iter().all(|c| c.is_finite()) {
            let [x, y, z] = *v;
            return Err(MeshProblem::NonFinite { index, x, y, z });
        }
    }
    let count = mesh.vertices.len();
    for (index, t) in mesh.triangles.iter().enumerate() {
        if let Some(&vertex) = t.iter().find(|&&i| i as usize >= count) {
            return Err(MeshProblem::BadIndex {
                index,
                vertex,
                count,
            });
        }
    }
    Ok(mesh)
}

thread_local! {
    /// Set while [`contained`] runs a third-party reader on this thread: its panics are
    /// results, not crashes, and print nothing.
    static CONTAINING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Run `f`, a third-party reader given untrusted bytes, with its panics turned into `Err` with
/// the panic's message. mesh-loader's Collada reader indexes by the ids a file names and
/// asserts its counts (a mutated `.dae` panics it, `crates/lfoc/tests/no_panic.rs`); a user's
/// bad mesh must be a diagnostic, never a crash. The process's panic hook stays silent for
/// panics contained here (installed once, it defers to the previous hook otherwise).
fn contained<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    static QUIET_HOOK: std::sync::Once = std::sync::Once::new();
    QUIET_HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !CONTAINING.with(|c| c.get()) {
                previous(info);
            }
        }));
    });
    let was = CONTAINING.with(|c| c.replace(true));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    CONTAINING.with(|c| c.set(was));
    result.map_err(|payload| {
        payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a malformed file".to_string())
    })
}

/// The triangle count a binary STL declares in its header, before it is parsed.
fn binary_stl_count(bytes: &[u8], path: &Path) -> Option<usize> {
    let stl = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("stl"));
    if !stl || bytes.len() < 84 || bytes.starts_with(b"solid") {
        return None;
    }
    Some(u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize)
}

/// The mesh scaled, checked for size, and approximated by convex pieces.
pub fn approximate(
    mesh: &TriMesh,
    scale: [f64; 3],
    params: &HullParams,
) -> Result<Approximation, MeshProblem> {
    contained(|| approximate_within(mesh, scale, params))
        .unwrap_or_else(|reason| Err(MeshProblem::Unapproximable { reason }))
}

/// [`approximate`], parry's hull and decomposition run directly.
fn approximate_within(
    mesh: &TriMesh,
    scale: [f64; 3],
    params: &HullParams,
) -> Result<Approximation, MeshProblem> {
    // STL repeats each vertex in every triangle: merge equal positions first.
    let mut index: BTreeMap<[u64; 3], u32> = BTreeMap::new();
    let mut points: Vec<Point<f64>> = Vec::new();
    let renumber: Vec<u32> = mesh
        .vertices
        .iter()
        .map(|v| {
            let p = [v[0] * scale[0], v[1] * scale[1], v[2] * scale[2]];
            *index.entry(p.map(f64::to_bits)).or_insert_with(|| {
                points.push(Point::new(p[0], p[1], p[2]));
                points.len() as u32 - 1
            })
        })
        .collect();
    let (lo, hi) = bounds(&points);
    let extent = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    if !(MIN_EXTENT..=MAX_EXTENT).contains(&extent) || scale.contains(&0.0) {
        return Err(MeshProblem::Scale { scale, extent });
    }
    // A negative scale mirrors the mesh and turns its triangles inside out.
    let mirrored = scale.iter().filter(|s| **s < 0.0).count() % 2 == 1;
    let triangles: Vec<[u32; 3]> = mesh
        .triangles
        .iter()
        .map(|t| t.map(|i| renumber[i as usize]))
        .map(|[a, b, c]| if mirrored { [a, c, b] } else { [a, b, c] })
        .filter(|&[a, b, c]| a != b && b != c && a != c)
        .collect();
    if triangles.is_empty() {
        return Err(MeshProblem::Empty);
    }
    let hull = hull_of(&points)?;
    let surface = Surface::new(&points, &triangles);
    let (open_edges, non_manifold_edges) = surface.edge_defects();
    let closed = open_edges + non_manifold_edges == 0;
    let hull_excess = surface.excess(&hull, false);
    let mut approximation = Approximation {
        pieces: vec![hull.0.clone()],
        excess: hull_excess,
        hull_excess,
        triangles: mesh.triangles.len(),
        open_edges,
        non_manifold_edges,
    };
    if hull_excess <= params.max_excess {
        return Ok(approximation);
    }
    let vhacd = VHACDParameters {
        resolution: params.resolution,
        max_convex_hulls: params.max_pieces,
        ..VHACDParameters::default()
    };
    let parts = VHACD::decompose(&vhacd, &points, &triangles, true)
        .compute_exact_convex_hulls(&points, &triangles);
    let mut sets: Vec<Vec<Point<f64>>> = parts
        .into_iter()
        .map(|(v, _)| v)
        .filter(|v| hull_of(v).is_ok()) // A sliver of coplanar triangles: the others cover it.
        .collect();
    cover(&mut sets, &points);
    let mut pieces = Vec::new();
    let mut excess: f64 = 0.0;
    for set in &sets {
        let Ok(piece) = hull_of(set) else { continue };
        excess = excess.max(surface.excess(&piece, closed));
        pieces.push(piece.0);
    }
    // The decomposition is kept only when it is the closer fit.
    if !pieces.is_empty() && excess < hull_excess {
        approximation.pieces = pieces;
        approximation.excess = excess;
    }
    Ok(approximation)
}

/// Make the pieces contain every point: VHACD's parts can miss a vertex by centimetres, so each
/// point outside all of them joins the point set of the nearest piece.
fn cover(sets: &mut [Vec<Point<f64>>], points: &[Point<f64>]) {
    let shapes: Vec<Option<ConvexPolyhedron>> = sets
        .iter()
        .map(|s| ConvexPolyhedron::from_convex_hull(s))
        .collect();
    let mut joins: Vec<Vec<Point<f64>>> = vec![Vec::new(); sets.len()];
    for p in points {
        let mut nearest = (f64::INFINITY, 0);
        for (k, shape) in shapes.iter().enumerate() {
            let Some(shape) = shape else { continue };
            let d = shape.distance_to_local_point(p, true);
            if d < nearest.0 {
                nearest = (d, k);
            }
        }
        if nearest.0 > 0.0 && nearest.0.is_finite() {
            joins[nearest.1].push(*p);
        }
    }
    for (set, extra) in sets.iter_mut().zip(joins) {
        set.extend(extra);
    }
}

fn bounds(points: &[Point<f64>]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

type Hull = (Vec<[f64; 3]>, Vec<[u32; 3]>);

/// The convex hull's vertices and faces, or why the points span no volume.
fn hull_of(points: &[Point<f64>]) -> Result<Hull, MeshProblem> {
    let flat = |thickness: f64| MeshProblem::Flat { thickness };
    let (vertices, faces) = try_convex_hull(points).map_err(|_| flat(0.0))?;
    if vertices.len() < 4 || faces.is_empty() {
        return Err(flat(0.0));
    }
    // The thinnest width of the hull over its face normals bounds how flat the points are.
    let mut thickness = f64::INFINITY;
    for f in &faces {
        let [a, b, c] = f.map(|i| vertices[i as usize]);
        let Some(n) = (b - a).cross(&(c - a)).try_normalize(1e-18) else {
            continue;
        };
        let depth = vertices
            .iter()
            .map(|v| (v - a).dot(&n))
            .fold(0.0, |m: f64, d| m.max(d.abs()));
        thickness = thickness.min(depth);
    }
    if thickness < MIN_THICKNESS {
        return Err(flat(thickness));
    }
    Ok((vertices.iter().map(|p| [p.x, p.y, p.z]).collect(), faces))
}

/// The mesh surface as a parry triangle mesh with a bounding-volume tree, for distances.
struct Surface {
    mesh: Option<ParryMesh>,
    triangles: Vec<[u32; 3]>,
}

impl Surface {
    fn new(points: &[Point<f64>], triangles: &[[u32; 3]]) -> Surface {
        let mut surface = Surface {
            mesh: None,
            triangles: triangles.to_vec(),
        };
        // Inside and outside are defined only for a closed mesh (parry's pseudo-normals).
        let flags = match surface.edge_defects() {
            (0, 0) => TriMeshFlags::ORIENTED,
            _ => TriMeshFlags::empty(),
        };
        surface.mesh = ParryMesh::with_flags(points.to_vec(), triangles.to_vec(), flags)
            .or_else(|_| ParryMesh::new(points.to_vec(), triangles.to_vec()))
            .ok();
        surface
    }

    /// (edges bounding one triangle, edges bounding three or more), vertices compared by index.
    fn edge_defects(&self) -> (usize, usize) {
        let mut edges: BTreeMap<(u32, u32), usize> = BTreeMap::new();
        for &[a, b, c] in &self.triangles {
            for (u, v) in [(a, b), (b, c), (c, a)] {
                *edges.entry((u.min(v), u.max(v))).or_default() += 1;
            }
        }
        let open = edges.values().filter(|&&n| n == 1).count();
        let over = edges.values().filter(|&&n| n > 2).count();
        (open, over)
    }

    /// The largest distance from the sample points of `hull`'s surface to the mesh; with
    /// `solid`, points inside the (closed) mesh count 0.
    fn excess(&self, hull: &Hull, solid: bool) -> f64 {
        let Some(mesh) = &self.mesh else {
            return f64::INFINITY; // Unmeasured: never taken for a close fit.
        };
        let (vertices, faces) = hull;
        let p = |i: u32| {
            let v = vertices[i as usize];
            Point::new(v[0], v[1], v[2])
        };
        let mut worst: f64 = 0.0;
        for &[a, b, c] in faces {
            let (a, b, c) = (p(a), p(b), p(c));
            for [wa, wb, wc] in SAMPLES {
                let s = Point::from(a.coords * wa + b.coords * wb + c.coords * wc);
                let projection = mesh.project_local_point(&s, solid);
                if solid && projection.is_inside {
                    continue;
                }
                worst = worst.max((projection.point - s).norm());
            }
        }
        worst
    }
}

/// Barycentric weights of the sample points of each hull face.
const SAMPLES: [[f64; 3]; 7] = [
    [1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0],
    [0.5, 0.5, 0.0],
    [0.0, 0.5, 0.5],
    [0.5, 0.0, 0.5],
    [2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0],
    [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0],
    [1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0],
];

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
const FORMAT: &str = "lfoc-hull 3";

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
