//! Path fitting for parameter extraction (`params`): via points of a bring path
//! (Ramer–Douglas–Peucker, then a least-squares polyline fit with both ends fixed) and the
//! circle of a rotation (Kåsa's algebraic fit). The reasons for each tolerance are in the
//! `params` module documentation.

use lfoc_core::geometry::{Matrix3, Vec3};

use super::ObservedRotation;
/// Indices of the points Ramer–Douglas–Peucker keeps at tolerance `epsilon` (m).
pub fn rdp(points: &[Vec3], epsilon: f64) -> Vec<usize> {
    if points.len() < 3 {
        return (0..points.len()).collect();
    }
    let mut keep = vec![false; points.len()];
    keep[0] = true;
    keep[points.len() - 1] = true;
    let mut stack = vec![(0, points.len() - 1)];
    while let Some((a, b)) = stack.pop() {
        let (pa, pb) = (points[a], points[b]);
        let far = (a + 1..b)
            .map(|i| (i, distance_to_segment(points[i], pa, pb)))
            .fold((a, 0.0), |best, x| if x.1 > best.1 { x } else { best });
        if far.1 > epsilon {
            keep[far.0] = true;
            stack.push((a, far.0));
            stack.push((far.0, b));
        }
    }
    (0..points.len()).filter(|&i| keep[i]).collect()
}

fn distance_to_segment(p: Vec3, a: Vec3, b: Vec3) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 < 1e-18 {
        0.0
    } else {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    };
    (p - (a + ab * t)).norm()
}

/// Via points of a bring path: the corners RDP finds, refined by a polyline fit, then the
/// last point. RDP runs on the path lightly smoothed (σ = [`VIA_SMOOTHING`] samples), so single
/// jittery samples do not become corners.
pub fn via_points(path: &[Vec3], epsilon: f64) -> Vec<Vec3> {
    let smoothed = super::segment::smooth(path, VIA_SMOOTHING);
    let keep = rdp(&smoothed, epsilon);
    let last = path.len() - 1;
    let corners: Vec<Vec3> = keep[1..keep.len() - 1]
        .iter()
        .map(|&i| smoothed[i])
        .collect();
    let mut via = fit_polyline(path, path[0], corners, path[last]);
    via.push(path[last]);
    via
}

/// σ of the smoothing before RDP, in samples (0.05 s at 30 fps).
pub const VIA_SMOOTHING: f64 = 1.5;

/// Least-squares corners of a polyline from `start` through `corners` to `end` (both ends
/// fixed: they are stop positions, known far better than any moving sample). Alternates two
/// steps: project every sample onto its nearest piece, which gives it a fixed parameter `t`
/// between the piece's corners `a` and `b`; then choose all corners at once to minimise
/// `Σ |p − ((1 − t) a + t b)|²`, a linear least-squares problem (the same small matrix for the
/// x, y and z columns). Every sample contributes, so a corner is placed much better than by
/// its nearest sample, and a shallow corner much better than by intersecting two lines.
fn fit_polyline(path: &[Vec3], start: Vec3, mut corners: Vec<Vec3>, end: Vec3) -> Vec<Vec3> {
    let k = corners.len();
    if k == 0 {
        return corners;
    }
    for _ in 0..POLYLINE_ITERATIONS {
        let mut vertices = Vec::with_capacity(k + 2);
        vertices.push(start);
        vertices.extend(corners.iter().copied());
        vertices.push(end);
        let mut m = nalgebra::DMatrix::<f64>::zeros(k, k);
        let mut rhs = nalgebra::DMatrix::<f64>::zeros(k, 3);
        for p in path {
            let (piece, t) = nearest_piece(&vertices, *p);
            // Vertex indices piece and piece + 1; free corners are 1..=k (matrix index − 1).
            let coeffs = [(piece, 1.0 - t), (piece + 1, t)];
            let mut target = *p;
            for &(v, c) in &coeffs {
                if v == 0 || v == k + 1 {
                    target -= vertices[v] * c;
                }
            }
            for &(v, c) in &coeffs {
                if v == 0 || v == k + 1 {
                    continue;
                }
                for &(w, d) in &coeffs {
                    if w != 0 && w != k + 1 {
                        m[(v - 1, w - 1)] += c * d;
                    }
                }
                for axis in 0..3 {
                    rhs[(v - 1, axis)] += c * target[axis];
                }
            }
        }
        // A corner no sample projects onto keeps its place (a tiny ridge keeps M regular).
        for i in 0..k {
            m[(i, i)] += 1e-9;
            for axis in 0..3 {
                rhs[(i, axis)] += 1e-9 * corners[i][axis];
            }
        }
        let Some(solution) = m.lu().solve(&rhs) else {
            break;
        };
        let mut moved: f64 = 0.0;
        for (i, c) in corners.iter_mut().enumerate() {
            let new = Vec3::new(solution[(i, 0)], solution[(i, 1)], solution[(i, 2)]);
            moved = moved.max((new - *c).norm());
            *c = new;
        }
        if moved < 1e-5 {
            break;
        }
    }
    corners
}

const POLYLINE_ITERATIONS: usize = 50;

/// The piece of a polyline nearest to `p`, and the parameter of `p`'s projection on it.
fn nearest_piece(vertices: &[Vec3], p: Vec3) -> (usize, f64) {
    let mut best = (0, 0.0, f64::INFINITY);
    for (i, w) in vertices.windows(2).enumerate() {
        let ab = w[1] - w[0];
        let len2 = ab.norm_squared();
        let t = if len2 < 1e-18 {
            0.0
        } else {
            ((p - w[0]).dot(&ab) / len2).clamp(0.0, 1.0)
        };
        let d = (p - (w[0] + ab * t)).norm_squared();
        if d < best.2 {
            best = (i, t, d);
        }
    }
    (best.0, best.1)
}

/// Kåsa circle fit of the XY projection; `None` for a straight or too short path.
pub fn fit_rotation(path: &[Vec3]) -> Option<ObservedRotation> {
    if path.len() < 5 {
        return None;
    }
    // Minimise Σ (x² + y² + D x + E y + F)² over (D, E, F).
    let mut ata = Matrix3::zeros();
    let mut atb = Vec3::zeros();
    for p in path {
        let row = Vec3::new(p.x, p.y, 1.0);
        ata += row * row.transpose();
        atb -= row * (p.x * p.x + p.y * p.y);
    }
    let sol = ata.lu().solve(&atb)?;
    let (cx, cy) = (-sol.x / 2.0, -sol.y / 2.0);
    let r2 = cx * cx + cy * cy - sol.z;
    if !(r2.is_finite() && r2 > 0.0) {
        return None;
    }
    let radius = r2.sqrt();
    let span = path
        .iter()
        .map(|p| (p.xy() - path[0].xy()).norm())
        .fold(0.0, f64::max);
    if radius > 20.0 * span.max(1e-6) {
        return None;
    }
    let mut swept = 0.0;
    for w in path.windows(2) {
        let a = (w[0].y - cy).atan2(w[0].x - cx);
        let b = (w[1].y - cy).atan2(w[1].x - cx);
        let mut d = b - a;
        if d > std::f64::consts::PI {
            d -= 2.0 * std::f64::consts::PI;
        } else if d < -std::f64::consts::PI {
            d += 2.0 * std::f64::consts::PI;
        }
        swept += d;
    }
    let mut zs: Vec<f64> = path.iter().map(|p| p.z).collect();
    zs.sort_by(f64::total_cmp);
    let axis = if swept >= 0.0 {
        Vec3::z_axis()
    } else {
        -Vec3::z_axis()
    };
    Some(ObservedRotation {
        axis,
        center: Vec3::new(cx, cy, zs[zs.len() / 2]),
        radius,
        angle: swept.abs(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rdp_keeps_a_detour_corner_and_refines_it() {
        // Up 20 cm, then across 15 cm, sampled every 5 mm with a 2 mm zig-zag.
        let mut path = Vec::new();
        for i in 0..=40 {
            let z = 0.005 * i as f64;
            path.push(Vec3::new(if i % 2 == 0 { 0.002 } else { -0.002 }, 0.0, z));
        }
        for i in 1..=30 {
            let y = 0.005 * i as f64;
            path.push(Vec3::new(
                0.0,
                y,
                0.2 + if i % 2 == 0 { 0.002 } else { -0.002 },
            ));
        }
        let via = via_points(&path, crate::params::VIA_TOLERANCE);
        assert_eq!(via.len(), 2);
        assert!(
            (via[0] - Vec3::new(0.0, 0.0, 0.2)).norm() < 0.003,
            "{:?}",
            via[0]
        );
        assert!((via[1] - Vec3::new(0.0, 0.15, 0.2 + 0.002)).norm() < 1e-9);
    }

    #[test]
    fn circle_fit_finds_hinge_and_angle() {
        let c = Vec3::new(0.14, 0.1, 0.1);
        let path: Vec<Vec3> = (0..=30)
            .map(|i| {
                let a = -1.5 - i as f64 / 30.0; // turning clockwise seen from above
                c + Vec3::new(0.2 * a.cos(), 0.2 * a.sin(), 0.0)
            })
            .collect();
        let rot = fit_rotation(&path).unwrap();
        assert!((rot.center - c).norm() < 1e-9);
        assert!((rot.radius - 0.2).abs() < 1e-9);
        assert!((rot.angle - 1.0).abs() < 1e-9);
        assert_eq!(rot.axis, -Vec3::z_axis());
    }
}
