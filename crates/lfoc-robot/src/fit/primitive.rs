//! The primitives themselves: volume, distance outside, the surface samples, and the fit of
//! each kind (box, cylinder, capsule) to a point set in a given orientation, numbers as written.

use lfoc_core::geometry;
use nalgebra::{Matrix3, Rotation3, SymmetricEigen, UnitQuaternion, Vector3};

use super::{Primitive, STEP};

impl Primitive {
    pub fn volume(&self) -> f64 {
        match *self {
            Primitive::Box { size, .. } => size[0] * size[1] * size[2],
            Primitive::Cylinder { radius, length, .. } => {
                std::f64::consts::PI * radius * radius * length
            }
            Primitive::Capsule { radius, length, .. } => {
                std::f64::consts::PI * radius * radius * (length + 4.0 / 3.0 * radius)
            }
        }
    }

    fn frame(&self) -> (Vector3<f64>, Rotation3<f64>) {
        let (Primitive::Box { xyz, rpy, .. }
        | Primitive::Cylinder { xyz, rpy, .. }
        | Primitive::Capsule { xyz, rpy, .. }) = self;
        (Vector3::from(*xyz), rotation(*rpy))
    }

    /// How far (m) `p` (link frame) lies outside the primitive, 0 inside.
    pub fn outside(&self, p: [f64; 3]) -> f64 {
        let (t, r) = self.frame();
        let l = r.inverse() * (Vector3::from(p) - t);
        match *self {
            Primitive::Box { size, .. } => (0..3)
                .map(|k| (l[k].abs() - size[k] / 2.0).max(0.0).powi(2))
                .sum::<f64>()
                .sqrt(),
            Primitive::Cylinder { radius, length, .. } => {
                let radial = (l.x.hypot(l.y) - radius).max(0.0);
                let axial = (l.z.abs() - length / 2.0).max(0.0);
                radial.hypot(axial)
            }
            Primitive::Capsule { radius, length, .. } => {
                let z = l.z.clamp(-length / 2.0, length / 2.0);
                ((l - Vector3::new(0.0, 0.0, z)).norm() - radius).max(0.0)
            }
        }
    }

    /// Points on the primitive's surface (link frame) whose hull approximates it.
    pub(super) fn surface_points(&self) -> Vec<[f64; 3]> {
        let (t, r) = self.frame();
        let mut local = Vec::new();
        match *self {
            Primitive::Box { size, .. } => {
                for k in 0..8 {
                    let s = |b: usize| if k >> b & 1 == 1 { 0.5 } else { -0.5 };
                    local.push(Vector3::new(s(0) * size[0], s(1) * size[1], s(2) * size[2]));
                }
            }
            Primitive::Cylinder { radius, length, .. } => {
                for end in [length / 2.0, -length / 2.0] {
                    for k in 0..24 {
                        let a = f64::from(k) * std::f64::consts::TAU / 24.0;
                        local.push(Vector3::new(radius * a.cos(), radius * a.sin(), end));
                    }
                }
            }
            Primitive::Capsule { radius, length, .. } => {
                for (end, sign) in [(length / 2.0, 1.0), (-length / 2.0, -1.0)] {
                    for ring in 0..4 {
                        let lat = f64::from(ring) * std::f64::consts::FRAC_PI_2 / 4.0;
                        for k in 0..24 {
                            let a = f64::from(k) * std::f64::consts::TAU / 24.0;
                            let (rho, h) = (radius * lat.cos(), radius * lat.sin());
                            local.push(Vector3::new(rho * a.cos(), rho * a.sin(), end + sign * h));
                        }
                    }
                    local.push(Vector3::new(0.0, 0.0, end + sign * radius));
                }
            }
        }
        local.iter().map(|l| (r * l + t).into()).collect()
    }
}

fn rotation(rpy: [f64; 3]) -> Rotation3<f64> {
    geometry::rpy(rpy[0], rpy[1], rpy[2]).to_rotation_matrix()
}

/// A value as written with 4 decimals and read back.
fn written(v: f64) -> f64 {
    let v: f64 = format!("{v:.4}").parse().unwrap_or(v);
    if v == 0.0 {
        0.0
    } else {
        v
    }
}

/// The smallest written value ≥ `v`.
fn written_up(v: f64) -> f64 {
    let up = written((v / STEP - 1e-6).ceil() * STEP);
    if up < v {
        written(up + STEP)
    } else {
        up
    }
}

/// The smallest of the candidate boxes and capsules containing `points`.
pub(super) fn best_primitive(points: &[Vector3<f64>], frames: &[[f64; 3]]) -> Primitive {
    let pca = principal_frame(points);
    let axis_rpys = [
        [0.0, 0.0, 0.0],
        [0.0, std::f64::consts::FRAC_PI_2, 0.0],
        [-std::f64::consts::FRAC_PI_2, 0.0, 0.0],
    ];
    let mut candidates = Vec::new();
    for rpy in [axis_rpys[0], pca[0]].iter().chain(frames) {
        candidates.push(fit_box(points, rounded(*rpy)));
    }
    for rpy in axis_rpys.iter().chain(&pca) {
        candidates.push(fit_capsule(points, rounded(*rpy)));
        candidates.push(fit_cylinder(points, rounded(*rpy)));
    }
    candidates
        .into_iter()
        .min_by(|a, b| a.volume().total_cmp(&b.volume()))
        .expect("candidates")
}

fn rounded(rpy: [f64; 3]) -> [f64; 3] {
    rpy.map(written)
}

/// The rpy of the points' principal frames: frame k has principal axis k as its z (the
/// largest-variance axis first), so it orients capsules; frame 0 orients boxes too.
fn principal_frame(points: &[Vector3<f64>]) -> [[f64; 3]; 3] {
    let n = points.len().max(1) as f64;
    let mean = points.iter().sum::<Vector3<f64>>() / n;
    let mut cov = Matrix3::zeros();
    for p in points {
        let d = p - mean;
        cov += d * d.transpose();
    }
    let eigen = SymmetricEigen::new(cov / n);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eigen.eigenvalues[b].total_cmp(&eigen.eigenvalues[a]));
    let axis = |k: usize| {
        let v: Vector3<f64> = eigen.eigenvectors.column(order[k]).into();
        // A fixed sign: the largest component positive.
        let big = (0..3)
            .max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs()))
            .unwrap_or(0);
        if v[big] < 0.0 {
            -v
        } else {
            v
        }
    };
    [0, 1, 2].map(|k| {
        let z = axis(k);
        let x = axis((k + 1) % 3);
        let y = z.cross(&x);
        let m = Matrix3::from_columns(&[x, y, z]);
        let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&m));
        let (r, p, yaw) = q.euler_angles();
        [r, p, yaw]
    })
}

fn fit_box(points: &[Vector3<f64>], rpy: [f64; 3]) -> Primitive {
    let r = rotation(rpy);
    let local: Vec<Vector3<f64>> = points.iter().map(|p| r.inverse() * p).collect();
    let (lo, hi) = extent(&local);
    let xyz = (r * ((lo + hi) / 2.0)).map(written);
    let c = r.inverse() * xyz;
    let size = [0, 1, 2].map(|k| {
        let half = local
            .iter()
            .map(|l| (l[k] - c[k]).abs())
            .fold(0.0, f64::max);
        written_up(2.0 * half)
    });
    Primitive::Box {
        xyz: xyz.into(),
        rpy,
        size,
    }
}

fn fit_capsule(points: &[Vector3<f64>], rpy: [f64; 3]) -> Primitive {
    let r = rotation(rpy);
    let local: Vec<Vector3<f64>> = points.iter().map(|p| r.inverse() * p).collect();
    let (cu, cv, r0) = enclosing_circle(&local);
    let radial =
        |l: &Vector3<f64>, cu: f64, cv: f64| ((l.x - cu).powi(2) + (l.y - cv).powi(2)).sqrt();
    let cap = |l: &Vector3<f64>, rad: f64, cu: f64, cv: f64| {
        (rad * rad - radial(l, cu, cv).powi(2)).max(0.0).sqrt()
    };
    let top = local
        .iter()
        .map(|l| l.z - cap(l, r0, cu, cv))
        .fold(f64::NEG_INFINITY, f64::max);
    let bottom = local
        .iter()
        .map(|l| l.z + cap(l, r0, cu, cv))
        .fold(f64::INFINITY, f64::min);
    let xyz = (r * Vector3::new(cu, cv, (top + bottom) / 2.0)).map(written);
    let c = r.inverse() * xyz;
    let radius = written_up(
        local
            .iter()
            .map(|l| radial(l, c.x, c.y))
            .fold(0.0, f64::max),
    );
    let half = local
        .iter()
        .map(|l| (l.z - c.z).abs() - cap(l, radius, c.x, c.y))
        .fold(0.0, f64::max);
    Primitive::Capsule {
        xyz: xyz.into(),
        rpy,
        radius,
        length: written_up(2.0 * half),
    }
}

fn fit_cylinder(points: &[Vector3<f64>], rpy: [f64; 3]) -> Primitive {
    let r = rotation(rpy);
    let local: Vec<Vector3<f64>> = points.iter().map(|p| r.inverse() * p).collect();
    let (cu, cv, _) = enclosing_circle(&local);
    let (lo, hi) = extent(&local);
    let xyz = (r * Vector3::new(cu, cv, (lo.z + hi.z) / 2.0)).map(written);
    let c = r.inverse() * xyz;
    let radius = written_up(
        local
            .iter()
            .map(|l| (l.x - c.x).hypot(l.y - c.y))
            .fold(0.0, f64::max),
    );
    let half = local.iter().map(|l| (l.z - c.z).abs()).fold(0.0, f64::max);
    Primitive::Cylinder {
        xyz: xyz.into(),
        rpy,
        radius,
        length: written_up(2.0 * half),
    }
}

fn extent(points: &[Vector3<f64>]) -> (Vector3<f64>, Vector3<f64>) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (lo, hi)
}

/// The smallest circle containing the points' (x, y): (centre x, centre y, radius). Welzl's
/// algorithm in its iterative form, over the points in a fixed pseudo-random order (expected
/// linear time; the same order every run).
fn enclosing_circle(points: &[Vector3<f64>]) -> (f64, f64, f64) {
    let mut p: Vec<[f64; 2]> = points.iter().map(|v| [v.x, v.y]).collect();
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    for i in (1..p.len()).rev() {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        p.swap(i, (state >> 33) as usize % (i + 1));
    }
    let inside = |c: (f64, f64, f64), q: [f64; 2]| {
        (q[0] - c.0).hypot(q[1] - c.1) <= c.2 * (1.0 + 1e-12) + 1e-12
    };
    let two = |a: [f64; 2], b: [f64; 2]| {
        let (x, y) = ((a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0);
        (x, y, (a[0] - x).hypot(a[1] - y))
    };
    let three = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        let (bx, by, cx, cy) = (b[0] - a[0], b[1] - a[1], c[0] - a[0], c[1] - a[1]);
        let d = 2.0 * (bx * cy - by * cx);
        if d.abs() < 1e-18 {
            // Collinear: the circle on the farthest pair.
            let pairs = [two(a, b), two(b, c), two(a, c)];
            return pairs
                .into_iter()
                .max_by(|u, v| u.2.total_cmp(&v.2))
                .unwrap_or(two(a, b));
        }
        let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
        let ux = (cy * b2 - by * c2) / d;
        let uy = (bx * c2 - cx * b2) / d;
        (a[0] + ux, a[1] + uy, ux.hypot(uy))
    };
    let Some(&first) = p.first() else {
        return (0.0, 0.0, 0.0);
    };
    let mut c = (first[0], first[1], 0.0);
    for i in 1..p.len() {
        if inside(c, p[i]) {
            continue;
        }
        c = (p[i][0], p[i][1], 0.0);
        for j in 0..i {
            if inside(c, p[j]) {
                continue;
            }
            c = two(p[i], p[j]);
            for k in 0..j {
                if !inside(c, p[k]) {
                    c = three(p[i], p[j], p[k]);
                }
            }
        }
    }
    c
}
