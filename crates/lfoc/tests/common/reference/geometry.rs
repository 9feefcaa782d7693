//! The reference's own contact geometry: the object's surface is sampled (a grid on each box
//! face, rings and lines on a cylinder, a parametric net on a superquadric), and every sample
//! that lies on the surface of an environment body (within [`TOL`]) is a contact with that
//! body's outward normal there; where the body's surface has an edge at that point, the normal
//! is the object's own surface normal, negated. A sample inside a body deeper than [`TOL`] is
//! interference. Scenes for this classifier are written with exact contacts, so the tolerance
//! is tight enough that a curved surface touches a plane at one point, not a patch.

use super::{Row, Vec3};
use lfoc::checked::{Scene, Shape};
use lfoc::geometry::Pose;

pub const TOL: f64 = 1e-5;

/// An environment body in the world.
#[derive(Clone, Debug)]
pub enum Body {
    /// Material on the side `n · p < offset`.
    HalfSpace { n: Vec3, offset: f64 },
    /// A box of half extents `half` at `pose`.
    Cuboid { pose: Pose, half: Vec3 },
    /// A cylinder along its frame's z at `pose`.
    Cylinder {
        pose: Pose,
        radius: f64,
        half_height: f64,
    },
}

/// What a sample finds against one body.
enum Touch {
    None,
    Contact(Vec3),
    Inside(f64),
}

impl Body {
    fn touch(&self, p: &Vec3, own: Option<Vec3>) -> Touch {
        let pick = |normals: Vec<Vec3>| match normals.len() {
            0 => Touch::None,
            1 => Touch::Contact(normals[0]),
            _ => own.map_or(Touch::None, |n| Touch::Contact(-n)),
        };
        match self {
            Body::HalfSpace { n, offset } => {
                let sd = n.dot(p) - offset;
                if sd.abs() <= TOL {
                    Touch::Contact(*n)
                } else if sd < -TOL {
                    Touch::Inside(-sd)
                } else {
                    Touch::None
                }
            }
            Body::Cuboid { pose, half } => {
                let q = pose.inverse_transform_point(&(*p).into()).coords;
                let d = [q.x.abs() - half.x, q.y.abs() - half.y, q.z.abs() - half.z];
                let worst = d[0].max(d[1]).max(d[2]);
                if worst < -TOL {
                    return Touch::Inside(-worst);
                }
                let mut normals = Vec::new();
                for i in 0..3 {
                    let within = (0..3).all(|j| j == i || d[j] <= TOL);
                    if d[i].abs() <= TOL && within {
                        let mut local = Vec3::zeros();
                        local[i] = q[i].signum();
                        normals.push(pose.rotation * local);
                    }
                }
                pick(normals)
            }
            Body::Cylinder {
                pose,
                radius,
                half_height,
            } => {
                let q = pose.inverse_transform_point(&(*p).into()).coords;
                let rho = q.x.hypot(q.y);
                let side = rho - radius;
                let cap = q.z.abs() - half_height;
                if side < -TOL && cap < -TOL {
                    return Touch::Inside(-side.max(cap));
                }
                let mut normals = Vec::new();
                if side.abs() <= TOL && cap <= TOL && rho > 1e-12 {
                    normals.push(pose.rotation * Vec3::new(q.x / rho, q.y / rho, 0.0));
                }
                if cap.abs() <= TOL && side <= TOL {
                    normals.push(pose.rotation * Vec3::new(0.0, 0.0, q.z.signum()));
                }
                pick(normals)
            }
        }
    }
}

/// A body for a shape at a pose (superquadrics as bodies: not modelled, `None`).
pub fn body_of(shape: &Shape, pose: Pose) -> Option<Body> {
    match *shape {
        Shape::Box { size } => Some(Body::Cuboid {
            pose,
            half: size / 2.0,
        }),
        Shape::Cylinder { radius, height } => Some(Body::Cylinder {
            pose,
            radius,
            half_height: height / 2.0,
        }),
        Shape::Superquadric { .. } => None,
    }
}

/// Every environment body of `object` with the objects at `poses`: surfaces, fixtures, the
/// other objects. Each with its name.
pub fn environment(scene: &Scene, poses: &[Pose], object: usize) -> Vec<(String, Body)> {
    let mut out = Vec::new();
    for s in &scene.surfaces {
        out.push((
            s.name.clone(),
            Body::HalfSpace {
                n: s.normal.into_inner(),
                offset: s.offset,
            },
        ));
    }
    for f in &scene.fixtures {
        out.push((
            f.name.clone(),
            Body::Cuboid {
                pose: f.world_from_fixture,
                half: f.size / 2.0,
            },
        ));
    }
    for (k, o) in scene.objects.iter().enumerate() {
        if k != object {
            if let Some(b) = body_of(&o.shape, poses[k]) {
                out.push((o.name.clone(), b));
            }
        }
    }
    out
}

/// Surface samples of a shape in its own frame: `(point, outward normal where smooth)`.
pub fn samples(shape: &Shape) -> Vec<(Vec3, Option<Vec3>)> {
    let mut out = Vec::new();
    match *shape {
        Shape::Box { size } => {
            let h = size / 2.0;
            const N: i32 = 6;
            for i in 0..3 {
                for s in [1.0, -1.0] {
                    let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                    for a in -N..=N {
                        for b in -N..=N {
                            let mut p = Vec3::zeros();
                            p[i] = s * h[i];
                            p[j] = h[j] * f64::from(a) / f64::from(N);
                            p[k] = h[k] * f64::from(b) / f64::from(N);
                            let edge = a.abs() == N || b.abs() == N;
                            let mut n = Vec3::zeros();
                            n[i] = s;
                            out.push((p, (!edge).then_some(n)));
                        }
                    }
                }
            }
        }
        Shape::Cylinder { radius, height } => {
            const A: usize = 48;
            let hh = height / 2.0;
            for a in 0..A {
                let t = a as f64 * std::f64::consts::TAU / A as f64;
                let (s, c) = t.sin_cos();
                for k in 0..=6 {
                    let z = -hh + height * k as f64 / 6.0;
                    let rim = k == 0 || k == 6;
                    out.push((
                        Vec3::new(radius * c, radius * s, z),
                        (!rim).then_some(Vec3::new(c, s, 0.0)),
                    ));
                }
                for k in 0..4 {
                    let r = radius * k as f64 / 4.0;
                    for z in [hh, -hh] {
                        out.push((
                            Vec3::new(r * c, r * s, z),
                            Some(Vec3::new(0.0, 0.0, z.signum())),
                        ));
                    }
                }
            }
        }
        Shape::Superquadric { semi_axes, e1, e2 } => {
            let f = |w: f64, e: f64| w.signum() * w.abs().powf(e);
            const E: usize = 16;
            const W: usize = 32;
            for i in 0..=E {
                let eta = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / E as f64;
                for j in 0..W {
                    let om = std::f64::consts::TAU * j as f64 / W as f64;
                    let (ce, se) = (eta.cos(), eta.sin());
                    let p = Vec3::new(
                        semi_axes.x * f(ce, e1) * f(om.cos(), e2),
                        semi_axes.y * f(ce, e1) * f(om.sin(), e2),
                        semi_axes.z * f(se, e1),
                    );
                    // The gradient of the inside-outside function, as the surface normal.
                    let g =
                        |x: f64, a: f64, e: f64| (x / a).abs().powf(2.0 / e - 1.0) * x.signum() / a;
                    let n = Vec3::new(
                        g(p.x, semi_axes.x, e2),
                        g(p.y, semi_axes.y, e2),
                        g(p.z, semi_axes.z, e1),
                    );
                    let smooth = n.norm() > 1e-9 && e1 >= 1.0 && e2 >= 1.0;
                    out.push((p, smooth.then(|| n.normalize())));
                }
            }
        }
    }
    out
}

/// The deepest interference: `(depth m, body name)`.
pub type Inside = (f64, String);

/// The contacts of an object of `shape` at `pose` with `bodies`, and the deepest interference
/// `(depth m, body name)` if any.
pub fn contacts(
    shape: &Shape,
    pose: &Pose,
    bodies: &[(String, Body)],
) -> (Vec<(String, Row)>, Option<Inside>) {
    let mut rows = Vec::new();
    let mut inside: Option<Inside> = None;
    for (p, n) in samples(shape) {
        let world = pose.transform_point(&p.into()).coords;
        let own = n.map(|n| pose.rotation * n);
        for (name, b) in bodies {
            match b.touch(&world, own) {
                Touch::None => {}
                Touch::Contact(normal) => rows.push((
                    name.clone(),
                    Row {
                        point: world,
                        normal,
                    },
                )),
                Touch::Inside(depth) => {
                    if inside.as_ref().map_or(true, |(d, _)| depth > *d) {
                        inside = Some((depth, name.clone()));
                    }
                }
            }
        }
    }
    (rows, inside)
}
