//! A target's collision meshes become convex pieces when the target loads: each `<mesh>` of a
//! link is resolved ([`crate::package`]), read through `World`, approximated
//! ([`crate::mesh::approximate`]) or taken from a [`HullCache`], and replaced in the link by
//! [`Shape::Convex`] elements, so the collision stage sees convex shapes only.
//!
//! The cache is a trait so that the library writes no files: the command line stores entries
//! under `$XDG_CACHE_HOME/lfoc/hulls` (or `~/.cache/lfoc/hulls`, or `--cache-dir`), tests use
//! memory. An entry's key is a digest of the mesh bytes, the scale and the [`HullParams`], so
//! an edited mesh or a changed parameter is a miss, never a stale hit.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use lfoc_core::geometry::{self, Quat, Vec3};
use lfoc_core::world::{FileError, World};

use crate::mesh::{self, HullParams, MeshProblem};
use crate::package::{self, SearchPath};
use crate::urdf::Robot;
use crate::{Collision, Shape};

/// Where approximations are kept between runs. `get` of a key `put` before returns its text.
pub trait HullCache {
    fn get(&self, key: &str) -> Option<String>;
    fn put(&self, key: &str, text: &str);
}

/// No cache: every load approximates every mesh.
pub struct NoCache;

impl HullCache for NoCache {
    fn get(&self, _: &str) -> Option<String> {
        None
    }
    fn put(&self, _: &str, _: &str) {}
}

/// A cache in memory (tests, one process compiling many programs).
#[derive(Default)]
pub struct MemoryCache {
    pub entries: RefCell<BTreeMap<String, String>>,
}

impl HullCache for MemoryCache {
    fn get(&self, key: &str) -> Option<String> {
        self.entries.borrow().get(key).cloned()
    }
    fn put(&self, key: &str, text: &str) {
        self.entries
            .borrow_mut()
            .insert(key.to_owned(), text.to_owned());
    }
}

/// How a user's target is loaded besides its directory.
pub struct LoadOptions<'a> {
    /// `--package-path NAME=DIR`, tried before any root.
    pub packages: Vec<(String, PathBuf)>,
    /// Roots after the manifest's `search_path` (from `ROS_PACKAGE_PATH`, `AMENT_PREFIX_PATH`).
    pub roots: Vec<PathBuf>,
    pub cache: &'a dyn HullCache,
    pub hull: HullParams,
}

impl Default for LoadOptions<'_> {
    fn default() -> Self {
        LoadOptions {
            packages: Vec::new(),
            roots: Vec::new(),
            cache: &NoCache,
            hull: HullParams::default(),
        }
    }
}

impl std::fmt::Debug for LoadOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LoadOptions")
            .field("packages", &self.packages)
            .field("roots", &self.roots)
            .field("hull", &self.hull)
            .finish_non_exhaustive()
    }
}

/// What became of one collision mesh, for `lfoc robot check`.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshReport {
    pub link: String,
    pub uri: String,
    pub path: PathBuf,
    pub triangles: usize,
    pub pieces: usize,
    /// Hull vertices over all pieces.
    pub points: usize,
    /// How far (m, sampled) the pieces lie outside the mesh, and the single hull.
    pub excess: f64,
    pub hull_excess: f64,
    pub open_edges: usize,
    pub non_manifold_edges: usize,
    /// True when the approximation came from the cache.
    pub cached: bool,
}

/// Why a collision mesh could not become geometry.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{urdf}: link \"{link}\": collision mesh \"{uri}\": {problem}")]
pub struct MeshError {
    pub urdf: PathBuf,
    pub link: String,
    pub uri: String,
    pub problem: MeshErrorKind,
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MeshErrorKind {
    #[error(
        "not found; searched: {}. Give --package-path NAME=DIR, a search_path in the manifest, \
         or ROS_PACKAGE_PATH", searched.join(", ")
    )]
    NotFound { searched: Vec<String> },
    #[error("{0}")]
    File(FileError),
    #[error("{file}: {problem}")]
    Mesh { file: PathBuf, problem: MeshProblem },
}

/// Replace every mesh of `robot`'s links by convex pieces; the report per mesh, in link order.
pub fn convert(
    world: &dyn World,
    robot: &mut Robot,
    search: &SearchPath,
    options: &LoadOptions,
) -> Result<Vec<MeshReport>, Box<MeshError>> {
    let mut reports = Vec::new();
    let urdf = robot.file.clone();
    for link in &mut robot.links {
        let mut collisions = Vec::with_capacity(link.collisions.len());
        for c in std::mem::take(&mut link.collisions) {
            let Shape::Mesh { uri, path, scale } = &c.shape else {
                collisions.push(c);
                continue;
            };
            let fail = |problem| {
                Box::new(MeshError {
                    urdf: urdf.clone(),
                    link: link.name.clone(),
                    uri: uri.clone(),
                    problem,
                })
            };
            let Some(path) = path else {
                let searched = package::resolve(world, search, &urdf, uri).searched;
                return Err(fail(MeshErrorKind::NotFound { searched }));
            };
            let (a, cached) = approximation(world, path, *scale, options).map_err(fail)?;
            reports.push(MeshReport {
                link: link.name.clone(),
                uri: uri.clone(),
                path: path.clone(),
                triangles: a.triangles,
                pieces: a.pieces.len(),
                points: a.pieces.iter().map(Vec::len).sum(),
                excess: a.excess,
                hull_excess: a.hull_excess,
                open_edges: a.open_edges,
                non_manifold_edges: a.non_manifold_edges,
                cached,
            });
            for piece in a.pieces {
                collisions.push(centred(&c, piece));
            }
        }
        link.collisions = collisions;
    }
    Ok(reports)
}

fn approximation(
    world: &dyn World,
    path: &Path,
    scale: [f64; 3],
    options: &LoadOptions,
) -> Result<(mesh::Approximation, bool), MeshErrorKind> {
    let bytes = world
        .read_bytes(path, mesh::MAX_MESH_BYTES)
        .map_err(|e| match e {
            FileError::NotFound { .. } => MeshErrorKind::NotFound {
                searched: vec![format!("{} (no such file)", path.display())],
            },
            e => MeshErrorKind::File(e),
        })?;
    let key = mesh::cache_key(&bytes, scale, &options.hull);
    if let Some(a) = options.cache.get(&key).as_deref().and_then(mesh::decode) {
        return Ok((a, true));
    }
    let problem = |problem| MeshErrorKind::Mesh {
        file: path.to_owned(),
        problem,
    };
    let m = mesh::read(&bytes, path).map_err(problem)?;
    let a = mesh::approximate(&m, scale, &options.hull).map_err(problem)?;
    options.cache.put(&key, &mesh::encode(&a));
    Ok((a, false))
}

/// A piece as a collision element centred on its bounding box, so that its bounding sphere
/// about the element's origin is small.
fn centred(mesh: &Collision, piece: Vec<[f64; 3]>) -> Collision {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in &piece {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let c = [0, 1, 2].map(|k| (lo[k] + hi[k]) / 2.0);
    Collision {
        body_from_shape: mesh.body_from_shape
            * geometry::pose(Vec3::new(c[0], c[1], c[2]), Quat::identity()),
        shape: Shape::Convex {
            points: piece
                .into_iter()
                .map(|p| [p[0] - c[0], p[1] - c[1], p[2] - c[2]])
                .collect(),
        },
    }
}

/// One link's collision meshes merged into one triangle mesh in the link's frame (scaled and
/// placed by each `<collision>`'s origin), for fitting primitives (`lfoc robot collision-model`).
#[derive(Clone, Debug, PartialEq)]
pub struct LinkMesh {
    pub link: String,
    /// The `<mesh filename>` of each merged mesh and the file it resolved to.
    pub sources: Vec<(String, PathBuf)>,
    pub mesh: mesh::TriMesh,
    /// Collision elements of the link that are not meshes (kept as they are).
    pub primitives: usize,
    /// How the mesh was cut down after reading, for the record (`--keep` of the command).
    pub kept: Vec<String>,
}

/// The collision meshes of every link of `robot` that has any, in link order; a mesh that is
/// missing or unreadable is the same error as when the target loads.
pub fn link_meshes(world: &dyn World, robot: &Robot) -> Result<Vec<LinkMesh>, Box<MeshError>> {
    let mut out = Vec::new();
    for link in &robot.links {
        let mut merged = LinkMesh {
            link: link.name.clone(),
            sources: Vec::new(),
            mesh: mesh::TriMesh::default(),
            primitives: 0,
            kept: Vec::new(),
        };
        for c in &link.collisions {
            let Shape::Mesh { uri, path, scale } = &c.shape else {
                merged.primitives += 1;
                continue;
            };
            let fail = |problem| {
                Box::new(MeshError {
                    urdf: robot.file.clone(),
                    link: link.name.clone(),
                    uri: uri.clone(),
                    problem,
                })
            };
            let Some(path) = path else {
                let searched = package::resolve(world, &SearchPath::default(), &robot.file, uri);
                return Err(fail(MeshErrorKind::NotFound {
                    searched: searched.searched,
                }));
            };
            let bytes = world
                .read_bytes(path, mesh::MAX_MESH_BYTES)
                .map_err(|e| match e {
                    FileError::NotFound { .. } => MeshErrorKind::NotFound {
                        searched: vec![format!("{} (no such file)", path.display())],
                    },
                    e => MeshErrorKind::File(e),
                })
                .map_err(fail)?;
            let problem = |problem| MeshErrorKind::Mesh {
                file: path.clone(),
                problem,
            };
            let m = mesh::read(&bytes, path).map_err(|p| fail(problem(p)))?;
            // Checked for size as the load checks it (the approximation is not used).
            mesh::approximate(
                &m,
                *scale,
                &HullParams {
                    max_excess: f64::INFINITY,
                    ..HullParams::default()
                },
            )
            .map_err(|p| fail(problem(p)))?;
            let base = merged.mesh.vertices.len() as u32;
            merged.mesh.vertices.extend(m.vertices.iter().map(|v| {
                let p = c.body_from_shape
                    * geometry::Point3::new(v[0] * scale[0], v[1] * scale[1], v[2] * scale[2]);
                [p.x, p.y, p.z]
            }));
            let mirrored = scale.iter().filter(|s| **s < 0.0).count() % 2 == 1;
            merged.mesh.triangles.extend(m.triangles.iter().map(|t| {
                let [a, b, c] = t.map(|i| i + base);
                if mirrored {
                    [a, c, b]
                } else {
                    [a, b, c]
                }
            }));
            merged.sources.push((uri.clone(), path.clone()));
        }
        if !merged.sources.is_empty() {
            out.push(merged);
        }
    }
    Ok(out)
}
