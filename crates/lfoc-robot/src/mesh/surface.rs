//! The convex hull of a point set and the mesh surface as a distance query: how far a convex
//! piece lies outside the mesh it approximates.

use std::collections::BTreeMap;

use parry3d_f64::math::Point;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{TriMesh as ParryMesh, TriMeshFlags};
use parry3d_f64::transformation::try_convex_hull;

use super::{MeshProblem, MIN_THICKNESS};

pub(super) fn bounds(points: &[Point<f64>]) -> ([f64; 3], [f64; 3]) {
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

pub(super) type Hull = (Vec<[f64; 3]>, Vec<[u32; 3]>);

/// The convex hull's vertices and faces, or why the points span no volume.
pub(super) fn hull_of(points: &[Point<f64>]) -> Result<Hull, MeshProblem> {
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
pub(super) struct Surface {
    mesh: Option<ParryMesh>,
    triangles: Vec<[u32; 3]>,
}

impl Surface {
    pub(super) fn new(points: &[Point<f64>], triangles: &[[u32; 3]]) -> Surface {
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
    pub(super) fn edge_defects(&self) -> (usize, usize) {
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
    pub(super) fn excess(&self, hull: &Hull, solid: bool) -> f64 {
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
