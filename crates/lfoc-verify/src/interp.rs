//! The motion a controller executes between two points: per joint the quintic that matches
//! position, velocity and acceleration at both ends (the cubic matching position and velocity
//! when the file gives no accelerations), as `joint_trajectory_controller` interpolates.

/// Coefficients `c0 + c1 s + … + c5 s⁵` of one joint on one interval, `s` from its start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Poly([f64; 6]);

impl Poly {
    pub fn quintic(h: f64, p0: f64, v0: f64, a0: f64, p1: f64, v1: f64, a1: f64) -> Poly {
        let (h2, h3) = (h * h, h * h * h);
        let d = p1 - p0;
        Poly([
            p0,
            v0,
            a0 / 2.0,
            (20.0 * d - (8.0 * v1 + 12.0 * v0) * h - (3.0 * a0 - a1) * h2) / (2.0 * h3),
            (-30.0 * d + (14.0 * v1 + 16.0 * v0) * h + (3.0 * a0 - 2.0 * a1) * h2) / (2.0 * h3 * h),
            (12.0 * d - 6.0 * (v1 + v0) * h - (a0 - a1) * h2) / (2.0 * h3 * h2),
        ])
    }

    pub fn cubic(h: f64, p0: f64, v0: f64, p1: f64, v1: f64) -> Poly {
        let d = p1 - p0;
        Poly([
            p0,
            v0,
            (3.0 * d - (2.0 * v0 + v1) * h) / (h * h),
            (-2.0 * d + (v0 + v1) * h) / (h * h * h),
            0.0,
            0.0,
        ])
    }

    /// Position, velocity and acceleration at `s`.
    pub fn at(&self, s: f64) -> (f64, f64, f64) {
        let c = &self.0;
        let p = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
        let v = c[1] + s * (2.0 * c[2] + s * (3.0 * c[3] + s * (4.0 * c[4] + s * 5.0 * c[5])));
        let a = 2.0 * c[2] + s * (6.0 * c[3] + s * (12.0 * c[4] + s * 20.0 * c[5]));
        (p, v, a)
    }
}

/// Every joint's interpolation over every interval between points.
pub struct Motion {
    times: Vec<f64>,
    /// `polys[i][j]`: interval `i`, joint `j`.
    polys: Vec<Vec<Poly>>,
}

impl Motion {
    /// From points with strictly increasing `times`; `accelerations` rows empty for cubics.
    pub fn new(times: &[f64], q: &[Vec<f64>], qd: &[Vec<f64>], qdd: &[Vec<f64>]) -> Motion {
        let polys = (1..times.len())
            .map(|i| {
                let h = times[i] - times[i - 1];
                (0..q[i].len())
                    .map(|j| match (qdd[i - 1].get(j), qdd[i].get(j)) {
                        (Some(&a0), Some(&a1)) => {
                            Poly::quintic(h, q[i - 1][j], qd[i - 1][j], a0, q[i][j], qd[i][j], a1)
                        }
                        _ => Poly::cubic(h, q[i - 1][j], qd[i - 1][j], q[i][j], qd[i][j]),
                    })
                    .collect()
            })
            .collect();
        Motion {
            times: times.to_vec(),
            polys,
        }
    }

    pub fn duration(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0)
    }

    pub fn start(&self) -> f64 {
        self.times.first().copied().unwrap_or(0.0)
    }

    /// The interval `t` is in (clamped to the ends) and the local time in it.
    fn locate(&self, t: f64) -> (usize, f64) {
        let i = self
            .times
            .partition_point(|&x| x <= t)
            .clamp(1, self.polys.len().max(1))
            - 1;
        (i, t - self.times[i])
    }

    /// Positions, velocities and accelerations of every joint at `t`.
    pub fn sample(&self, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        if self.polys.is_empty() {
            return (Vec::new(), Vec::new(), Vec::new());
        }
        let (i, s) = self.locate(t);
        let mut out = (Vec::new(), Vec::new(), Vec::new());
        for p in &self.polys[i] {
            let (a, b, c) = p.at(s);
            out.0.push(a);
            out.1.push(b);
            out.2.push(c);
        }
        out
    }

    /// The instants every `dt` within each interval, both ends included, in order.
    pub fn instants(&self, dt: f64) -> Vec<f64> {
        let mut out = Vec::new();
        for w in self.times.windows(2) {
            let n = ((w[1] - w[0]) / dt).ceil().max(1.0) as usize;
            for k in 0..n {
                out.push(w[0] + (w[1] - w[0]) * k as f64 / n as f64);
            }
        }
        out.extend(self.times.last());
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quintic_and_the_cubic_match_their_ends() {
        let h = 0.02;
        let q = Poly::quintic(h, 0.1, -0.3, 2.0, 0.2, 0.5, -1.0);
        let (p0, v0, a0) = q.at(0.0);
        let (p1, v1, a1) = q.at(h);
        for (x, y) in [
            (p0, 0.1),
            (v0, -0.3),
            (a0, 2.0),
            (p1, 0.2),
            (v1, 0.5),
            (a1, -1.0),
        ] {
            assert!((x - y).abs() < 1e-9, "{x} vs {y}");
        }
        let c = Poly::cubic(h, 0.1, -0.3, 0.2, 0.5);
        let (p0, v0, _) = c.at(0.0);
        let (p1, v1, _) = c.at(h);
        for (x, y) in [(p0, 0.1), (v0, -0.3), (p1, 0.2), (v1, 0.5)] {
            assert!((x - y).abs() < 1e-9, "{x} vs {y}");
        }
    }
}
