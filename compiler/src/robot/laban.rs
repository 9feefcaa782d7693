//! Labanotation for robot arms: classifying a limb direction into one of the 26 symbols, and
//! deriving from a target's chain the joint ranges that put its upper arm and forearm in a given
//! pair of symbols (lfo_theory.md §3).
//!
//! **Classification** ([`classify`]) is the LABAN rule (§3.2) in the body frame (x forward,
//! y left, z up): the zenith angle θ gives the level (Place High below 22.5°, High below 67.5°,
//! Normal below 112.5°, Low below 157.5°, Place Low beyond), the azimuth φ from +x toward +y the
//! direction in 45° bins centred on Forward (0°), Left Forward (45°), … Right Forward (−45°); a
//! bin includes its upper edge.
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
use std::fmt;

use crate::geometry::{Pose, Vec3};
use crate::robot::chain::{Chain, JointKind};

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    High,
    Normal,
    Low,
}

/// The eight horizontal directions, in counter-clockwise order from Forward (azimuth `k · 45°`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Azimuth {
    Forward,
    LeftForward,
    Left,
    LeftBackward,
    Backward,
    RightBackward,
    Right,
    RightForward,
}

impl Azimuth {
    pub const ALL: [Azimuth; 8] = [
        Azimuth::Forward,
        Azimuth::LeftForward,
        Azimuth::Left,
        Azimuth::LeftBackward,
        Azimuth::Backward,
        Azimuth::RightBackward,
        Azimuth::Right,
        Azimuth::RightForward,
    ];

    /// Centre azimuth (rad), from +x toward +y.
    pub fn angle(self) -> f64 {
        let k = self as usize as f64;
        let a = k * PI / 4.0;
        if a > PI {
            a - 2.0 * PI
        } else {
            a
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Azimuth::Forward => "forward",
            Azimuth::LeftForward => "left_forward",
            Azimuth::Left => "left",
            Azimuth::LeftBackward => "left_backward",
            Azimuth::Backward => "backward",
            Azimuth::RightBackward => "right_backward",
            Azimuth::Right => "right",
            Azimuth::RightForward => "right_forward",
        }
    }
}

impl Level {
    pub const ALL: [Level; 3] = [Level::High, Level::Normal, Level::Low];

    /// Zenith-angle band `[lo, hi)` (rad) and centre.
    fn band(self) -> (f64, f64, f64) {
        let d = PI / 8.0; // 22.5°
        match self {
            Level::High => (d, 3.0 * d, PI / 4.0),
            Level::Normal => (3.0 * d, 5.0 * d, PI / 2.0),
            Level::Low => (5.0 * d, 7.0 * d, 3.0 * PI / 4.0),
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Level::High => "high",
            Level::Normal => "normal",
            Level::Low => "low",
        }
    }
}

/// One of the 26 Labanotation direction symbols.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum LabanDirection {
    PlaceHigh,
    Cell(Azimuth, Level),
    PlaceLow,
}

impl LabanDirection {
    /// All 26 symbols: Place High, the 24 cells (azimuth-major), Place Low.
    pub fn all() -> Vec<LabanDirection> {
        let mut all = vec![LabanDirection::PlaceHigh];
        for a in Azimuth::ALL {
            for l in Level::ALL {
                all.push(LabanDirection::Cell(a, l));
            }
        }
        all.push(LabanDirection::PlaceLow);
        all
    }

    /// The symbol's canonical unit vector in the body frame (§3.3 inverse mapping: High 45°,
    /// Normal 90°, Low 135° from up; Place High/Low straight up/down).
    pub fn vector(self) -> Vec3 {
        match self {
            LabanDirection::PlaceHigh => Vec3::z(),
            LabanDirection::PlaceLow => -Vec3::z(),
            LabanDirection::Cell(a, l) => {
                let (theta, phi) = (l.band().2, a.angle());
                Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.sin() * phi.sin(),
                    theta.cos(),
                )
            }
        }
    }

    /// `forward_normal`, `place_high`, ….
    pub fn name(self) -> String {
        match self {
            LabanDirection::PlaceHigh => "place_high".into(),
            LabanDirection::PlaceLow => "place_low".into(),
            LabanDirection::Cell(a, l) => format!("{}_{}", a.as_str(), l.as_str()),
        }
    }

    /// Parse a symbol name; `middle` is accepted for `normal` (the ITES spelling), and
    /// `leftforward` for `left_forward`.
    pub fn parse(name: &str) -> Option<LabanDirection> {
        let n = name.trim().to_ascii_lowercase().replace('-', "_");
        match n.as_str() {
            "place_high" => return Some(LabanDirection::PlaceHigh),
            "place_low" => return Some(LabanDirection::PlaceLow),
            _ => {}
        }
        let (az, level) = n.rsplit_once('_')?;
        let level = match level {
            "high" => Level::High,
            "normal" | "middle" => Level::Normal,
            "low" => Level::Low,
            _ => return None,
        };
        let az = Azimuth::ALL
            .into_iter()
            .find(|a| a.as_str() == az || a.as_str().replace('_', "") == az)?;
        Some(LabanDirection::Cell(az, level))
    }
}

impl fmt::Display for LabanDirection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

/// Zenith θ ∈ [0, π] and azimuth φ ∈ (−π, π] of a non-zero vector.
fn spherical(v: &Vec3) -> Option<(f64, f64)> {
    let n = v.norm();
    if !(n > 1e-12 && n.is_finite()) {
        return None;
    }
    Some(((v.z / n).clamp(-1.0, 1.0).acos(), v.y.atan2(v.x)))
}

/// The Labanotation symbol of a direction given in the body frame (x forward, y left, z up);
/// `None` for a zero or non-finite vector, which has no direction.
pub fn classify(v: &Vec3) -> Option<LabanDirection> {
    let (theta, phi) = spherical(v)?;
    let d = PI / 8.0;
    let level = if theta < d {
        return Some(LabanDirection::PlaceHigh);
    } else if theta < 3.0 * d {
        Level::High
    } else if theta < 5.0 * d {
        Level::Normal
    } else if theta < 7.0 * d {
        Level::Low
    } else {
        return Some(LabanDirection::PlaceLow);
    };
    // Bins of 45° centred on k·45°, each including its upper edge: (c − 22.5°, c + 22.5°].
    let k = ((phi + d) / (PI / 4.0)).ceil() as i64 - 1;
    Some(LabanDirection::Cell(
        Azimuth::ALL[k.rem_euclid(8) as usize],
        level,
    ))
}

/// Angular distance (rad) from direction `v` to the boundary of `cell`, when `v` lies in it; 0
/// when it does not. A lower bound for `Cell` symbols (meridian boundaries are taken as whole
/// half great circles), exact for the places.
pub fn margin(v: &Vec3, cell: LabanDirection) -> f64 {
    if classify(v) != Some(cell) {
        return 0.0;
    }
    let Some((theta, phi)) = spherical(v) else {
        return 0.0;
    };
    let d = PI / 8.0;
    match cell {
        LabanDirection::PlaceHigh => d - theta,
        LabanDirection::PlaceLow => theta - 7.0 * d,
        LabanDirection::Cell(a, l) => {
            let (lo, hi, _) = l.band();
            let to_meridian = |boundary: f64| {
                let delta = wrap(phi - boundary);
                if delta.abs() <= PI / 2.0 {
                    (theta.sin() * delta.sin().abs()).clamp(0.0, 1.0).asin()
                } else {
                    theta.min(PI - theta)
                }
            };
            (theta - lo)
                .min(hi - theta)
                .min(to_meridian(a.angle() - d))
                .min(to_meridian(a.angle() + d))
        }
    }
}

fn wrap(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w <= -PI {
        w + 2.0 * PI
    } else {
        w
    }
}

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
         (it is {distance} m off the joint's axis); choose end links whose origins lie on the axes \
         of the joints between them"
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
                let end_base = (frames[end.frame] * end.offset).translation.vector;
                let start_base = (frames[start.frame] * start.offset).translation.vector;
                let length = (end_base - start_base).norm();
                if length < 1e-6 {
                    return Err(LabanError::ZeroLength { limb: name, length });
                }
                // Joints between the limb's two frames must leave its end point where it is.
                for (joint, frame) in chain.joints[start.frame..end.frame]
                    .iter()
                    .zip(&frames[start.frame..])
                {
                    let origin = frame * joint.parent_from_origin;
                    let distance = match joint.kind {
                        JointKind::Prismatic => f64::INFINITY,
                        _ => {
                            let axis = origin.rotation * joint.axis.into_inner();
                            let r = end_base - origin.translation.vector;
                            (r - axis * axis.dot(&r)).norm()
                        }
                    };
                    if distance > 1e-9 {
                        return Err(LabanError::NotRigid {
                            limb: name,
                            joint: joint.name.clone(),
                            distance,
                        });
                    }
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
    let mid: Vec<f64> = chain
        .joints
        .iter()
        .map(|j| {
            if j.is_limited() {
                0.5 * (j.lower + j.upper)
            } else {
                0.0
            }
        })
        .collect();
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
