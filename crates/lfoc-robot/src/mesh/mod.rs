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
use parry3d_f64::shape::ConvexPolyhedron;
use parry3d_f64::transformation::vhacd::{VHACDParameters, VHACD};

mod cache;
mod surface;

pub use cache::{cache_key, decode, encode};
use surface::{bounds, hull_of, Surface};
pub use surface::{hull_volume, Distances};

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
    // Each mesh of the file separately, merged below: mesh-loader 0.1.13's own merge offsets
    // the faces of each next mesh by the last face's third index, not by the vertex count, so
    // a Collada file of several indexed geometries (Nextage's waist: 4) came out with the
    // faces of all but the first naming the wrong vertices.
    let loader = mesh_loader::Loader::default().merge_meshes(false);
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
