//! Labanotation for robot arms: deriving from a target's chain the joint ranges that put its
//! upper arm and forearm in a given pair of symbols (lfo_theory.md §3). The symbols and the rule
//! that classifies a direction ([`classify`]) are the shared vocabulary in `crate::laban`.
//!
//! **Limb vectors** follow a manifest rule ([`LabanRule`]): the upper arm runs from the origin
//! of one named link to another (shoulder → elbow), the forearm likewise (elbow → wrist), both
//! seen in a body frame fixed to a named link. Loading checks the rule makes each limb vector
//! rigid in its first link's frame: every joint between the two links must have the limb's end
//! point on its axis (the arm's roll joints do; a pitch joint would not). Then the vector in the
//! body frame is `R(q) v`, where `R` is the product of the revolute joints from the body frame to
//! the limb's first link, and changing those joints by `Δq` turns it by at most `Σ|Δq_i|`
//! (each rotation about a unit axis by δ moves any unit vector by at most δ on the sphere).
//!
//! **Ranges** ([`derive_ranges`]): for every pair (upper-arm symbol, forearm symbol) the arm can
//! reach, find a configuration deep inside both cells (a grid over the joints that matter, then
//! coordinate ascent), measure the angular margin `m` of each limb to its cell's boundary, and
//! give each relevant joint a half-width so that the half-widths over each limb's joints sum to
//! less than its margin. By the bound above every configuration inside the box keeps both limbs
//! in their cells: the ranges are guaranteed, not sampled. Joints that do not move either limb
//! direction (prismatic lifts, wrist joints) are left at their URDF limits.

use std::collections::BTreeMap;
use std::f64::consts::PI;

use crate::chain::{Chain, JointKind};
use crate::ik::posture::Posture;
use lfoc_core::geometry::{Pose, Vec3};
use lfoc_core::laban::{classify, margin, LabanDirection};

/// The manifest rule from which the ranges are derived: which links' origins bound the upper arm
/// and the forearm, and the body frame (a link, rotated) in which directions are read.
#[derive(Clone, Debug, PartialEq)]
pub struct LabanRule {
    pub body_link: String,
    /// The body frame (x forward, y left, z up) in `body_link`'s frame.
    pub link_from_body: Pose,
    /// (shoulder link, elbow link).
    pub upper_arm: (String, String),
    /// (elbow link, wrist link).
    pub forearm: (String, String),
}

/// How far (m) a limb's end link may lie off the axis of a joint between the limb's two
/// links: the end point is then taken to the nearest point on the axis (docs/targets.md).
/// A vendor arm's elbow or wrist link often sits a few mm off its roll axis (a user's 7-DOF
/// arm: 6 mm and 0.2 mm); 1 cm turns a 0.3 m limb's direction by at most 1.9°.
pub const LIMB_AXIS_TOLERANCE: f64 = 0.01;

/// Why a Labanotation rule does not fit a chain.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LabanError {
    #[error("laban rule: link \"{0}\" is not on the chain or attached to it")]
    UnknownLink(String),
    #[error("laban rule: the {limb} runs from \"{from}\" to \"{to}\", but \"{to}\" is not further along the chain")]
    Backwards {
        limb: &'static str,
        from: String,
        to: String,
    },
    #[error("laban rule: the {limb} is {length} m long at q = 0; its two links must have distinct origins")]
    ZeroLength { limb: &'static str, length: f64 },
    #[error(
        "laban rule: joint \"{joint}\" moves the {limb}'s end point relative to its start link \
         (it is {distance:.4} m off the joint's axis, more than the {LIMB_AXIS_TOLERANCE} m lfoc \
         moves it onto the axis); choose end links whose origins lie on the axes of the joints \
         between them"
    )]
    NotRigid {
        limb: &'static str,
        joint: String,
        distance: f64,
    },
    #[error(
        "laban rule: the body link \"{body}\" comes after the start of the {limb} on the chain"
    )]
    BodyAfterLimb { body: String, limb: &'static str },
}

/// A point fixed in a chain frame.
#[derive(Clone, Debug, PartialEq)]
struct FramePoint {
    frame: usize,
    offset: Pose,
}

/// One limb: its start and end points and the revolute joints that turn it in the body frame.
#[derive(Clone, Debug, PartialEq)]
struct Limb {
    start: FramePoint,
    end: FramePoint,
    turning: Vec<usize>,
}

/// A Labanotation rule resolved against a chain: computes limb directions at a configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmModel {
    body: FramePoint,
    upper: Limb,
    fore: Limb,
}

impl ArmModel {
    /// Resolve `rule` on `chain`; `frame_of(link)` places a link on a chain frame (see
    /// `urdf::Body`: frame 0 the base, frame k the child of the k-th movable joint).
    pub fn new(
        chain: &Chain,
        rule: &LabanRule,
        frame_of: &dyn Fn(&str) -> Option<(usize, Pose)>,
    ) -> Result<ArmModel, LabanError> {
        let point = |link: &str| {
            frame_of(link)
                .map(|(frame, offset)| FramePoint { frame, offset })
                .ok_or_else(|| LabanError::UnknownLink(link.to_owned()))
        };
        let mut body = point(&rule.body_link)?;
        body.offset *= rule.link_from_body;
        let limb =
            |name: &'static str, (from, to): &(String, String)| -> Result<Limb, LabanError> {
                let (start, end) = (point(from)?, point(to)?);
                if end.frame < start.frame {
                    return Err(LabanError::Backwards {
                        limb: name,
                        from: from.clone(),
                        to: to.clone(),
                    });
                }
                if body.frame > start.frame {
                    return Err(LabanError::BodyAfterLimb {
                        body: rule.body_link.clone(),
                        limb: name,
                    });
                }
                let q0 = vec![0.0; chain.dof()];
                let frames = frame_poses(chain, &q0);
                let start_base = (frames[start.frame] * start.offset).translation.vector;
                let named_end = (frames[end.frame] * end.offset).translation.vector;
                // Joints between the limb's two frames must leave its end point where it is: a
                // point within LIMB_AXIS_TOLERANCE of their axes is taken to the nearest point
                // on them (a vendor arm's links often sit a few mm off the roll axis).
                let between: Vec<_> = chain.joints[start.frame..end.frame]
                    .iter()
                    .zip(&frames[start.frame..])
                    .collect();
                let off_axis = |point: &Vec3, joint: &crate::chain::ChainJoint, frame: &Pose| {
                    let origin = frame * joint.parent_from_origin;
                    match joint.kind {
                        JointKind::Prismatic => (f64::INFINITY, *point),
                        _ => {
                            let axis = origin.rotation * joint.axis.into_inner();
                            let r = point - origin.translation.vector;
                            let along = origin.translation.vector + axis * axis.dot(&r);
                            ((point - along).norm(), along)
                        }
                    }
                };
                let mut end_base = named_end;
                for _ in 0..8 {
                    let mut moved = false;
                    for (joint, frame) in &between {
                        let (distance, nearest) = off_axis(&end_base, joint, frame);
                        if distance > 1e-12 && distance <= LIMB_AXIS_TOLERANCE {
                            end_base = nearest;
                            moved = true;
                        }
                    }
                    if !moved {
                        break;
                    }
                }
                for (joint, frame) in &between {
                    let distance = off_axis(&named_end, joint, frame).0;
                    if off_axis(&end_base, joint, frame).0 > 1e-9
                        || (end_base - named_end).norm() > LIMB_AXIS_TOLERANCE
                    {
                        return Err(LabanError::NotRigid {
                            limb: name,
                            joint: joint.name.clone(),
                            distance,
                        });
                    }
                }
                let mut end = end;
                let at = frames[end.frame].inverse_transform_point(&end_base.into());
                end.offset.translation.vector = at.coords;
                let length = (end_base - start_base).norm();
                if length < 1e-6 {
                    return Err(LabanError::ZeroLength { limb: name, length });
                }
                let turning = (body.frame..start.frame)
                    .filter(|&j| chain.joints[j].kind != JointKind::Prismatic)
                    .collect();
                Ok(Limb {
                    start,
                    end,
                    turning,
                })
            };
        let upper = limb("upper arm", &rule.upper_arm)?;
        let fore = limb("forearm", &rule.forearm)?;
        Ok(ArmModel { body, upper, fore })
    }

    /// Upper-arm and forearm vectors (m) in the body frame at configuration `q`.
    pub fn limb_vectors(&self, chain: &Chain, q: &[f64]) -> (Vec3, Vec3) {
        let frames = frame_poses(chain, q);
        let body_from_base = (frames[self.body.frame] * self.body.offset).inverse();
        let vector = |limb: &Limb| {
            let start = (frames[limb.start.frame] * limb.start.offset)
                .translation
                .vector;
            let end = (frames[limb.end.frame] * limb.end.offset)
                .translation
                .vector;
            body_from_base.rotation * (end - start)
        };
        (vector(&self.upper), vector(&self.fore))
    }

    /// The Labanotation symbols of upper arm and forearm at `q`.
    pub fn classify(&self, chain: &Chain, q: &[f64]) -> Option<(LabanDirection, LabanDirection)> {
        let (u, f) = self.limb_vectors(chain, q);
        Some((classify(&u)?, classify(&f)?))
    }

    /// Indices of the joints that turn the upper arm, and the forearm, in the body frame.
    pub fn turning_joints(&self) -> (&[usize], &[usize]) {
        (&self.upper.turning, &self.fore.turning)
    }
}

/// One limb measured against its demonstrated symbol.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimbReading {
    pub demonstrated: LabanDirection,
    /// The symbol the limb classifies into (`None` only for a zero-length limb).
    pub achieved: Option<LabanDirection>,
    /// Angle (rad) between the limb and the demonstrated symbol's vector
    /// ([`LabanDirection::vector`]).
    pub angle: f64,
}

impl LimbReading {
    /// Whether the limb lies in the demonstrated symbol's cell.
    pub fn in_cell(&self) -> bool {
        self.achieved == Some(self.demonstrated)
    }
}

/// Angle (rad) between two non-zero vectors.
fn angle_between(a: &Vec3, b: &Vec3) -> f64 {
    let (na, nb) = (a.norm(), b.norm());
    if !(na > 0.0 && nb > 0.0) {
        return std::f64::consts::PI;
    }
    (a.dot(b) / (na * nb)).clamp(-1.0, 1.0).acos()
}

impl ArmModel {
    /// Upper arm and forearm at `q` against the demonstrated `pair`.
    pub fn read(&self, chain: &Chain, q: &[f64], pair: Pair) -> (LimbReading, LimbReading) {
        let (u, f) = self.limb_vectors(chain, q);
        let reading = |v: &Vec3, d: LabanDirection| LimbReading {
            demonstrated: d,
            achieved: classify(v),
            angle: angle_between(v, &d.vector()),
        };
        (reading(&u, pair.0), reading(&f, pair.1))
    }
}

/// The demonstrated directions of both limbs as a cost on the configuration, for
/// [`crate::ik::IkSolver::improve_posture`]: `(1 − cos α_u) + (1 − cos α_f)`, where `α` is the
/// angle between a limb and its symbol's canonical vector (lfo_theory.md §3.3). Its minimum is
/// the demonstrated posture; it is smooth everywhere (unlike the angles or the cells).
pub struct PostureGoal<'a> {
    chain: &'a Chain,
    model: &'a ArmModel,
    pub pair: Pair,
    upper: Vec3,
    fore: Vec3,
}

/// Step of the forward differences of [`PostureGoal`]'s gradient (rad or m).
const GRADIENT_STEP: f64 = 1e-7;

impl<'a> PostureGoal<'a> {
    pub fn new(chain: &'a Chain, model: &'a ArmModel, pair: Pair) -> Self {
        PostureGoal {
            chain,
            model,
            pair,
            upper: pair.0.vector(),
            fore: pair.1.vector(),
        }
    }

    /// A configuration that puts the limbs as close to the demonstrated directions as the
    /// joint `bounds` allow, whatever the tool does: projected gradient descent from `from`.
    /// A seed for the pose solve, which then moves every joint as little as it must.
    pub fn posture_only(&self, from: &[f64], bounds: &[(f64, f64)]) -> Vec<f64> {
        let n = from.len();
        let clip = |i: usize, v: f64| {
            let (lo, hi) = bounds[i];
            if lo.is_finite() && hi.is_finite() {
                v.clamp(lo, hi)
            } else {
                v
            }
        };
        let mut q: Vec<f64> = (0..n).map(|i| clip(i, from[i])).collect();
        let mut cost = self.cost(&q);
        let mut g = vec![0.0; n];
        let mut step = 0.5;
        for _ in 0..60 {
            self.gradient(&q, &mut g);
            let largest = g.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            if largest < 1e-9 {
                break;
            }
            let mut accepted = false;
            while step > 1e-4 {
                let trial: Vec<f64> = (0..n)
                    .map(|i| clip(i, q[i] - step * g[i] / largest))
                    .collect();
                let c = self.cost(&trial);
                if c < cost {
                    (q, cost, accepted) = (trial, c, true);
                    break;
                }
                step *= 0.5;
            }
            if !accepted {
                break;
            }
            step = (step * 2.0).min(0.5);
        }
        q
    }
}

impl Posture for PostureGoal<'_> {
    fn cost(&self, q: &[f64]) -> f64 {
        let (u, f) = self.model.limb_vectors(self.chain, q);
        let term = |v: &Vec3, t: &Vec3| {
            let n = v.norm();
            if n > 0.0 {
                1.0 - v.dot(t) / n
            } else {
                2.0
            }
        };
        term(&u, &self.upper) + term(&f, &self.fore)
    }

    fn gradient(&self, q: &[f64], out: &mut [f64]) {
        let c0 = self.cost(q);
        let mut x = q.to_vec();
        for i in 0..q.len() {
            x[i] = q[i] + GRADIENT_STEP;
            out[i] = (self.cost(&x) - c0) / GRADIENT_STEP;
            x[i] = q[i];
        }
    }
}

/// Chain frame poses in the base frame: frame 0 the base, frame k the child of joint k−1.
fn frame_poses(chain: &Chain, q: &[f64]) -> Vec<Pose> {
    let mut frames = Vec::with_capacity(chain.dof() + 1);
    frames.push(Pose::identity());
    let mut links = chain.link_poses(q);
    links.pop(); // the tip
    frames.extend(links);
    frames
}

/// Joint ranges guaranteeing one (upper arm, forearm) symbol pair: `(joint index, lower, upper)`
/// for each joint that turns either limb. Other joints keep their URDF limits.
#[derive(Clone, Debug, PartialEq)]
pub struct JointBox {
    pub ranges: Vec<(usize, f64, f64)>,
    /// The configuration the box is centred on (one value per chain joint).
    pub centre: Vec<f64>,
    /// Angular margins (rad) of upper arm and forearm to their cells' boundaries at the centre.
    pub margins: (f64, f64),
}

impl JointBox {
    /// Per-joint bounds for the whole chain: the box where it constrains, the limits elsewhere
    /// (continuous joints ±π around the centre).
    pub fn bounds(&self, chain: &Chain) -> Vec<(f64, f64)> {
        let mut bounds: Vec<(f64, f64)> = chain
            .joints
            .iter()
            .zip(&self.centre)
            .map(|(j, &c)| {
                if j.is_limited() {
                    (j.lower, j.upper)
                } else {
                    (c - PI, c + PI)
                }
            })
            .collect();
        for &(j, lo, hi) in &self.ranges {
            bounds[j] = (lo, hi);
        }
        bounds
    }

    pub fn contains(&self, q: &[f64]) -> bool {
        self.ranges
            .iter()
            .all(|&(j, lo, hi)| q[j] >= lo && q[j] <= hi)
    }
}

/// The derived ranges of a target: one box per reachable (upper arm, forearm) pair.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct LabanRanges {
    pub boxes: BTreeMap<Pair, JointBox>,
}

impl LabanRanges {
    pub fn get(&self, upper: LabanDirection, forearm: LabanDirection) -> Option<&JointBox> {
        self.boxes.get(&(upper, forearm))
    }
}

/// An (upper arm, forearm) symbol pair.
pub type Pair = (LabanDirection, LabanDirection);

/// How close to the cell boundary a range may come: margins are used at this fraction.
const SAFETY: f64 = 0.95;

/// Derive the ranges of every reachable symbol pair (see the module doc). Deterministic.
pub fn derive_ranges(chain: &Chain, model: &ArmModel) -> LabanRanges {
    let (su, sf) = model.turning_joints();
    let mut joints: Vec<usize> = su.iter().chain(sf).copied().collect();
    joints.sort_unstable();
    joints.dedup();
    let span = |j: usize| {
        let joint = &chain.joints[j];
        if joint.is_limited() {
            (joint.lower, joint.upper)
        } else {
            (-PI, PI)
        }
    };
    let mid = chain.mid_range();
    let score = |q: &[f64]| -> Option<(Pair, f64, (f64, f64))> {
        let (u, f) = model.limb_vectors(chain, q);
        let pair = (classify(&u)?, classify(&f)?);
        let margins = (margin(&u, pair.0), margin(&f, pair.1));
        Some((pair, half_width(margins, su, sf), margins))
    };

    // 1. Grid search: the best-scoring configuration per pair.
    let n = grid_size(joints.len());
    let mut best: BTreeMap<Pair, (f64, Vec<f64>)> = BTreeMap::new();
    let total = n.pow(joints.len() as u32);
    let mut q = mid.clone();
    for index in 0..total {
        let mut rest = index;
        for &j in &joints {
            let (lo, hi) = span(j);
            let step = rest % n;
            rest /= n;
            q[j] = lo + (hi - lo) * (step as f64 + 0.5) / n as f64;
        }
        if let Some((pair, s, _)) = score(&q) {
            let entry = best.entry(pair).or_insert((f64::NEG_INFINITY, q.clone()));
            if s > entry.0 {
                *entry = (s, q.clone());
            }
        }
    }

    // 2. Coordinate ascent from each pair's best grid point, then the box.
    let mut ranges = LabanRanges::default();
    for (pair, (mut s, mut q)) in best {
        let mut step = joints
            .iter()
            .map(|&j| (span(j).1 - span(j).0) / n as f64)
            .fold(0.0, f64::max)
            / 2.0;
        for _ in 0..40 {
            let mut improved = false;
            for &j in &joints {
                for sign in [-1.0, 1.0] {
                    let (lo, hi) = span(j);
                    let mut trial = q.clone();
                    trial[j] = (q[j] + sign * step).clamp(lo, hi);
                    if let Some((p, t, _)) = score(&trial) {
                        if p == pair && t > s {
                            (s, q, improved) = (t, trial, true);
                        }
                    }
                }
            }
            if !improved {
                step /= 2.0;
                if step < 1e-4 {
                    break;
                }
            }
        }
        let Some((_, _, margins)) = score(&q) else {
            continue;
        };
        let (a, b) = widths(margins, su, sf);
        if a <= 0.0 && b <= 0.0 {
            continue;
        }
        let ranges_for = joints
            .iter()
            .map(|&j| {
                let h = if su.contains(&j) { a } else { b };
                let joint = &chain.joints[j];
                let (lo, hi) = (q[j] - h, q[j] + h);
                if joint.is_limited() {
                    (j, lo.max(joint.lower), hi.min(joint.upper))
                } else {
                    (j, lo, hi)
                }
            })
            .collect();
        ranges.boxes.insert(
            pair,
            JointBox {
                ranges: ranges_for,
                centre: q,
                margins,
            },
        );
    }
    ranges
}

/// Points per joint of the search grid: about 60 000 configurations in all.
fn grid_size(joints: usize) -> usize {
    if joints == 0 {
        return 1;
    }
    ((60_000f64).powf(1.0 / joints as f64).floor() as usize).clamp(5, 41)
}

/// Half-widths (upper-arm joints, forearm-only joints) that keep both limbs inside their cells:
/// the upper arm's joints share its margin, and the forearm's joints (which include the upper
/// arm's in a serial arm) share the forearm's.
fn widths((mu, mf): (f64, f64), su: &[usize], sf: &[usize]) -> (f64, f64) {
    let (mu, mf) = (SAFETY * mu, SAFETY * mf);
    let shared = su.iter().filter(|j| sf.contains(j)).count() as f64;
    let fore_only = sf.iter().filter(|j| !su.contains(j)).count() as f64;
    let mut a = if su.is_empty() {
        f64::INFINITY
    } else {
        mu / su.len() as f64
    };
    if !sf.is_empty() {
        a = a.min(mf / sf.len() as f64);
    }
    if !a.is_finite() {
        a = 0.0;
    }
    let b = if fore_only > 0.0 {
        (mf - shared * a) / fore_only
    } else {
        a
    };
    (a.max(0.0), b.max(0.0))
}

/// The score of a candidate centre: the smallest half-width it allows.
fn half_width(margins: (f64, f64), su: &[usize], sf: &[usize]) -> f64 {
    let (a, b) = widths(margins, su, sf);
    if sf.iter().any(|j| !su.contains(j)) {
        a.min(b)
    } else {
        a
    }
}
