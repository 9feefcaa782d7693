//! Primitives fitted to a collision mesh, for `lfoc robot collision-model`: the mesh of a link
//! (in the link's frame) becomes boxes and capsules that contain every point of it.
//!
//! Each piece is the smallest by volume of a box and a capsule (axis along a link axis or a
//! principal axis of the points' hull) that contains the piece's part of the mesh. A body that
//! one primitive fits badly (a concave one, like a waist on a stand) is cut: the part is split
//! by a plane normal to a link axis, each side's triangles clipped to it, wherever the two
//! sides' primitives together are less than [`FitParams::split_ratio`] of the one, best saving
//! first, up to [`FitParams::max_pieces`]. Convex primitives containing every point of their
//! part's triangles contain the triangles, so the union contains the whole mesh surface.
//!
//! Numbers are written with 4 decimals (0.1 mm, 1e-4 rad): the origin is rounded to nearest,
//! then sizes are computed from the rounded origin and rounded up, so the primitives as written
//! still contain every point. [`Piece::outside`] and [`LinkFit::outside`] are measured on the
//! written numbers. Everything is a pure, deterministic function of the mesh.

use nalgebra::Vector3;

use crate::mesh::{hull_volume, Distances};

mod primitive;

use primitive::best_primitive;

/// How meshes are cut into pieces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitParams {
    /// At most this many primitives per link.
    pub max_pieces: usize,
    /// A part is cut only when its two sides' primitives together have less than this fraction
    /// of its own primitive's volume.
    pub split_ratio: f64,
    /// ... and the cut saves at least this volume (m³).
    pub min_saving: f64,
}

impl Default for FitParams {
    fn default() -> FitParams {
        FitParams {
            max_pieces: 6,
            split_ratio: 0.97,
            min_saving: 1e-4,
        }
    }
}

/// A part whose vertices take at most this many coordinates along an axis is also cut at each.
const FEW_LEVELS: usize = 32;

/// The step of every written number (m and rad).
pub const STEP: f64 = 1e-4;

/// A fitted primitive in the link frame, as written: `xyz` and `rpy` as a URDF `<origin>`.
#[derive(Clone, Debug, PartialEq)]
pub enum Primitive {
    /// Full side lengths along the origin's axes.
    Box {
        xyz: [f64; 3],
        rpy: [f64; 3],
        size: [f64; 3],
    },
    /// Along the origin's z, `length` the full height: the shape for a housing that turns
    /// about its own axis (its flat ends stay where they are, a box's corners would sweep).
    Cylinder {
        xyz: [f64; 3],
        rpy: [f64; 3],
        radius: f64,
        length: f64,
    },
    /// Along the origin's z: the segment of `length` swept by a sphere of `radius`, written as
    /// `<collision name="capsule">` with a `<cylinder>`.
    Capsule {
        xyz: [f64; 3],
        rpy: [f64; 3],
        radius: f64,
        length: f64,
    },
}

/// One primitive and how well it fits its part of the mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    pub primitive: Primitive,
    /// The primitive's volume over the volume of its part's convex hull (≥ 1).
    pub hull_ratio: f64,
    /// How far (m, sampled) the primitive lies outside the mesh.
    pub excess: f64,
    /// The largest distance (m) of a point of its part outside it: 0 for a conservative fit.
    pub outside: f64,
}

/// A link's mesh as primitives.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkFit {
    pub pieces: Vec<Piece>,
    pub triangles: usize,
    /// The volume the mesh encloses (m³), `None` for an open mesh.
    pub mesh_volume: Option<f64>,
    /// The largest distance (m) of a mesh vertex outside every piece: 0 when conservative.
    pub outside: f64,
}

/// Fit primitives to a link's mesh, given in the link's frame (m).
pub fn fit(vertices: &[[f64; 3]], triangles: &[[u32; 3]], params: &FitParams) -> LinkFit {
    fit_with_cuts(vertices, triangles, params, &[], &[])
}

/// [`fit`], the mesh first cut by the given planes (axis 0, 1, 2 = the link's x, y, z, and
/// the value along it), each dividing every part it crosses; then cut by volume as [`fit`].
/// A forced cut separates a part that turns beside another body (a joint's flange) so that it
/// gets its own primitive, a cylinder about the joint axis whose ends stay put, where the
/// volume alone would merge it into a box whose corners sweep. `frames` (rpy in the link
/// frame) are more orientations to try besides the link's axes and the principal axes: the
/// frames of the joints the link carries, so that a surface the child turns above (a cradle
/// under a shoulder flange, flat in the shoulder's frame) gets a box that is flat there too.
pub fn fit_with_cuts(
    vertices: &[[f64; 3]],
    triangles: &[[u32; 3]],
    params: &FitParams,
    cuts: &[(usize, f64)],
    frames: &[[f64; 3]],
) -> LinkFit {
    let mut tris: Vec<Tri> = triangles
        .iter()
        .map(|t| t.map(|i| Vector3::from(vertices[i as usize])))
        .collect();
    // A vertex no triangle names (a reader's leftover, or a point primitive) is still covered,
    // as the hull of the load covers it: a degenerate triangle of it.
    let mut named = vec![false; vertices.len()];
    for t in triangles {
        for &i in t {
            named[i as usize] = true;
        }
    }
    for (v, _) in vertices.iter().zip(&named).filter(|(_, n)| !**n) {
        tris.push([Vector3::from(*v); 3]);
    }
    let mut parts = vec![Part::new(tris, frames)];
    for &(axis, at) in cuts {
        parts = parts
            .into_iter()
            .flat_map(|part| {
                let (below, above) = clip(&part.tris, axis.min(2), at);
                if below.is_empty() || above.is_empty() {
                    vec![part]
                } else {
                    vec![Part::new(below, frames), Part::new(above, frames)]
                }
            })
            .collect();
    }
    while parts.len() < params.max_pieces.max(1) {
        let best = parts
            .iter_mut()
            .enumerate()
            .filter_map(|(k, p)| p.best_cut(params, frames).map(|c| (k, c)))
            .max_by(|a, b| a.1.saving.total_cmp(&b.1.saving));
        let Some((k, cut)) = best else { break };
        parts.remove(k);
        parts.insert(k, cut.sides.1);
        parts.insert(k, cut.sides.0);
    }
    let distances = Distances::new(vertices, triangles);
    let pieces: Vec<Piece> = parts
        .iter()
        .map(|part| Piece {
            hull_ratio: part.primitive.volume() / hull_volume(&part.points()).max(1e-12),
            excess: distances.excess(&part.primitive.surface_points()),
            outside: part
                .points()
                .iter()
                .map(|&p| part.primitive.outside(p))
                .fold(0.0, f64::max),
            primitive: part.primitive.clone(),
        })
        .collect();
    let outside = vertices
        .iter()
        .map(|&p| {
            pieces
                .iter()
                .map(|q| q.primitive.outside(p))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max);
    LinkFit {
        pieces,
        triangles: triangles.len(),
        mesh_volume: distances.volume(),
        outside,
    }
}

type Tri = [Vector3<f64>; 3];

/// A part of the mesh (its triangles, clipped at the cuts) and its primitive.
struct Part {
    tris: Vec<Tri>,
    primitive: Primitive,
}

struct Cut {
    saving: f64,
    sides: (Part, Part),
}

impl Part {
    fn new(tris: Vec<Tri>, frames: &[[f64; 3]]) -> Part {
        let mut points: Vec<Vector3<f64>> = tris.iter().flatten().copied().collect();
        points.sort_by(|a, b| {
            (a.x, a.y, a.z)
                .partial_cmp(&(b.x, b.y, b.z))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        points.dedup();
        Part {
            primitive: best_primitive(&points, frames),
            tris,
        }
    }

    fn points(&self) -> Vec<[f64; 3]> {
        self.tris.iter().flatten().map(|&v| v.into()).collect()
    }

    /// The cut with the largest saving that passes `params`: planes normal to each link axis at
    /// the sixteenths of the part's extent, and at each coordinate its vertices take when they
    /// take at most [`FEW_LEVELS`] (a mesh of flat faces: the cut where its faces meet).
    fn best_cut(&self, params: &FitParams, frames: &[[f64; 3]]) -> Option<Cut> {
        let volume = self.primitive.volume();
        let mut best: Option<Cut> = None;
        for axis in 0..3 {
            let values = self.tris.iter().flatten().map(|v| v[axis]);
            let mut levels: Vec<f64> = values.collect();
            levels.sort_by(f64::total_cmp);
            levels.dedup();
            let (lo, hi) = (levels[0], levels[levels.len() - 1]);
            let mut at_values: Vec<f64> = (1..16)
                .map(|i| lo + (hi - lo) * f64::from(i) / 16.0)
                .collect();
            if levels.len() <= FEW_LEVELS {
                at_values.extend(&levels[1..levels.len() - 1]);
            }
            for at in at_values {
                let (below, above) = clip(&self.tris, axis, at);
                if below.is_empty() || above.is_empty() {
                    continue;
                }
                let sides = (Part::new(below, frames), Part::new(above, frames));
                let both = sides.0.primitive.volume() + sides.1.primitive.volume();
                let saving = volume - both;
                let passes = both < params.split_ratio * volume && saving >= params.min_saving;
                if passes && best.as_ref().map_or(true, |b| saving > b.saving) {
                    best = Some(Cut { saving, sides });
                }
            }
        }
        best
    }
}

/// The part of a mesh on one side of the plane `v[axis] = at` (`above`: where `v[axis] >= at`),
/// triangles clipped at the plane, as a new mesh: for a link whose mesh shows a part the
/// target does not carry (the stock hand that the manifest's hand replaces).
pub fn keep_side(
    vertices: &[[f64; 3]],
    triangles: &[[u32; 3]],
    axis: usize,
    at: f64,
    above: bool,
) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let tris: Vec<Tri> = triangles
        .iter()
        .map(|t| t.map(|i| Vector3::from(vertices[i as usize])))
        .collect();
    let (below_part, above_part) = clip(&tris, axis.min(2), at);
    let kept = if above { above_part } else { below_part };
    let mut out_vertices = Vec::with_capacity(kept.len() * 3);
    let mut out_triangles = Vec::with_capacity(kept.len());
    for t in kept {
        let base = out_vertices.len() as u32;
        out_vertices.extend(t.iter().map(|v| [v.x, v.y, v.z]));
        out_triangles.push([base, base + 1, base + 2]);
    }
    (out_vertices, out_triangles)
}

/// The triangles split by the plane `v[axis] = at`: the parts below and above it.
fn clip(tris: &[Tri], axis: usize, at: f64) -> (Vec<Tri>, Vec<Tri>) {
    let (mut below, mut above) = (Vec::new(), Vec::new());
    for t in tris {
        if t.iter().all(|v| v[axis] == at) {
            // In the plane: on the side of the solid it bounds (behind its outward normal),
            // not on both, so that a face where two boxes meet does not stretch the other.
            let normal = (t[1] - t[0]).cross(&(t[2] - t[0]));
            if normal[axis] < 0.0 {
                above.push(*t);
            } else {
                below.push(*t);
            }
            continue;
        }
        for (side, out) in [(-1.0, &mut below), (1.0, &mut above)] {
            let polygon = clip_polygon(t, axis, at, side);
            for k in 1..polygon.len().saturating_sub(1) {
                out.push([polygon[0], polygon[k], polygon[k + 1]]);
            }
        }
    }
    (below, above)
}

/// Sutherland–Hodgman: the part of triangle `t` where `side * (v[axis] - at) >= 0`.
fn clip_polygon(t: &Tri, axis: usize, at: f64, side: f64) -> Vec<Vector3<f64>> {
    // A vertex on the plane is on both sides; an edge crosses only from strictly one side to
    // strictly the other (so no sliver of points on the plane is made).
    let d = |v: &Vector3<f64>| side * (v[axis] - at);
    let mut out = Vec::with_capacity(4);
    for k in 0..3 {
        let (a, b) = (t[k], t[(k + 1) % 3]);
        if d(&a) >= 0.0 {
            out.push(a);
        }
        if (d(&a) > 0.0 && d(&b) < 0.0) || (d(&a) < 0.0 && d(&b) > 0.0) {
            let s = (at - a[axis]) / (b[axis] - a[axis]);
            let mut p = a + (b - a) * s;
            p[axis] = at;
            out.push(p);
        }
    }
    out
}
