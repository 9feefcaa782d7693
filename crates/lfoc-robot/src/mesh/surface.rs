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

/// A mesh's surface for measuring convex shapes against it: how far a shape lies outside the
/// mesh (sampled as [`super::Approximation::excess`] is), the mesh's enclosed volume and the
/// volume of a point set's hull. Vertices are merged by position first, so an STL's repeated
/// vertices close its surface.
pub struct Distances {
    surface: Surface,
    points: Vec<Point<f64>>,
    closed: bool,
}

impl Distances {
    pub fn new(vertices: &[[f64; 3]], triangles: &[[u32; 3]]) -> Distances {
        let mut index: BTreeMap<[u64; 3], u32> = BTreeMap::new();
        let mut points: Vec<Point<f64>> = Vec::new();
        let renumber: Vec<u32> = vertices
            .iter()
            .map(|v| {
                *index.entry(v.map(f64::to_bits)).or_insert_with(|| {
                    points.push(Point::new(v[0], v[1], v[2]));
                    points.len() as u32 - 1
                })
            })
            .collect();
        let triangles: Vec<[u32; 3]> = triangles
            .iter()
            .map(|t| t.map(|i| renumber[i as usize]))
            .filter(|&[a, b, c]| a != b && b != c && a != c)
            .collect();
        let surface = Surface::new(&points, &triangles);
        let closed = surface.edge_defects() == (0, 0);
        Distances {
            surface,
            points,
            closed,
        }
    }

    /// True when every edge bounds exactly two triangles (inside and outside are defined).
    pub fn closed(&self) -> bool {
        self.closed
    }

    /// The volume (m³) the closed mesh encloses, `None` for an open mesh.
    pub fn volume(&self) -> Option<f64> {
        self.closed.then(|| {
            let p = |i: u32| self.points[i as usize].coords;
            let six: f64 = self
                .surface
                .triangles
                .iter()
                .map(|&[a, b, c]| p(a).dot(&p(b).cross(&p(c))))
                .sum();
            six.abs() / 6.0
        })
    }

    /// The largest sampled distance (m) of the hull of `shape` outside the mesh (points inside
    /// a closed mesh count 0); infinite when `shape` spans no volume.
    pub fn excess(&self, shape: &[[f64; 3]]) -> f64 {
        match hull_of(&to_points(shape)) {
            Ok(hull) => self.surface.excess(&hull, self.closed),
            Err(_) => f64::INFINITY,
        }
    }
}

/// The volume (m³) of the convex hull of `points`, 0 when they span none.
pub fn hull_volume(points: &[[f64; 3]]) -> f64 {
    let Ok((vertices, faces)) = hull_of(&to_points(points)) else {
        return 0.0;
    };
    let v = |i: u32| nalgebra::Vector3::from(vertices[i as usize]);
    let o = v(0);
    let six: f64 = faces
        .iter()
        .map(|&[a, b, c]| (v(a) - o).dot(&(v(b) - o).cross(&(v(c) - o))))
        .sum();
    six.abs() / 6.0
}

fn to_points(points: &[[f64; 3]]) -> Vec<Point<f64>> {
    points
        .iter()
        .map(|p| Point::new(p[0], p[1], p[2]))
        .collect()
}
