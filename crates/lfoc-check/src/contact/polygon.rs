//! Convex polygons in plan view (world x, y; metres) for support footprints: the overlap of an
//! object's footprint with its support's top face is where the contacts are.

/// A point in plan view (world frame, m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Xy {
    pub x: f64,
    pub y: f64,
}

impl Xy {
    pub fn new(x: f64, y: f64) -> Xy {
        Xy { x, y }
    }
}

/// Corners of a rectangle with half-extents `(hx, hy)` turned by `yaw` (rad) about its centre,
/// counter-clockwise.
pub(crate) fn rectangle(centre: Xy, hx: f64, hy: f64, yaw: f64) -> Vec<Xy> {
    let (s, c) = yaw.sin_cos();
    [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
        .into_iter()
        .map(|(u, v)| Xy::new(centre.x + c * u - s * v, centre.y + s * u + c * v))
        .collect()
}

/// The inscribed regular `n`-gon of a circle, counter-clockwise from angle 0.
pub(crate) fn disc(centre: Xy, radius: f64, n: usize) -> Vec<Xy> {
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            Xy::new(centre.x + radius * a.cos(), centre.y + radius * a.sin())
        })
        .collect()
}

/// `(b − a) × (p − a)`: positive when `p` is left of the directed line `a → b`.
fn side(a: Xy, b: Xy, p: Xy) -> f64 {
    (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)
}

/// Sutherland–Hodgman: `subject ∩ window`, both convex and counter-clockwise. Vertices closer
/// than 1e-9 m to the previous one are dropped, so touching edges do not duplicate corners.
pub(crate) fn clip(subject: &[Xy], window: &[Xy]) -> Vec<Xy> {
    let mut out = subject.to_vec();
    for i in 0..window.len() {
        if out.is_empty() {
            break;
        }
        let (a, b) = (window[i], window[(i + 1) % window.len()]);
        let input = std::mem::take(&mut out);
        for j in 0..input.len() {
            let (p, q) = (input[j], input[(j + 1) % input.len()]);
            let (sp, sq) = (side(a, b, p), side(a, b, q));
            if sp >= 0.0 {
                out.push(p);
            }
            if (sp >= 0.0) != (sq >= 0.0) {
                let t = sp / (sp - sq);
                out.push(Xy::new(p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)));
            }
        }
    }
    let mut deduped: Vec<Xy> = Vec::with_capacity(out.len());
    for p in out {
        let close = |q: &Xy| (p.x - q.x).hypot(p.y - q.y) <= 1e-9;
        if !deduped.last().is_some_and(close) && !deduped.first().is_some_and(close) {
            deduped.push(p);
        }
    }
    deduped
}

/// Signed area (shoelace), positive for counter-clockwise polygons.
pub(crate) fn area(polygon: &[Xy]) -> f64 {
    let n = polygon.len();
    (0..n)
        .map(|i| {
            let (p, q) = (polygon[i], polygon[(i + 1) % n]);
            p.x * q.y - q.x * p.y
        })
        .sum::<f64>()
        / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlapping_squares_clip_to_their_intersection() {
        let a = rectangle(Xy::new(0.0, 0.0), 1.0, 1.0, 0.0);
        let b = rectangle(Xy::new(1.0, 1.0), 1.0, 1.0, 0.0);
        let overlap = clip(&a, &b);
        assert_eq!(overlap.len(), 4);
        assert!((area(&overlap) - 1.0).abs() < 1e-12);
        let same = clip(&a, &a);
        assert_eq!(same.len(), 4);
        assert!((area(&same) - 4.0).abs() < 1e-12);
        let apart = clip(&a, &rectangle(Xy::new(5.0, 0.0), 1.0, 1.0, 0.0));
        assert!(apart.is_empty() || area(&apart).abs() < 1e-12);
    }

    #[test]
    fn a_disc_inside_a_square_stays_whole() {
        let d = disc(Xy::new(0.0, 0.0), 0.5, 12);
        let square = rectangle(Xy::new(0.0, 0.0), 1.0, 1.0, 0.3);
        let overlap = clip(&d, &square);
        assert_eq!(overlap.len(), 12);
        // The inscribed 12-gon of r = 0.5 has area 3 r².
        assert!((area(&overlap) - 0.75).abs() < 1e-12);
    }
}
