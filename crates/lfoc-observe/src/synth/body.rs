//! The synthetic bodies: the demonstrator (a rigid torso around the demonstrating shoulder, the
//! arm by 2-link IK) and a walking bystander (`synth` module documentation).

use lfoc_check::checked::{Laban, Laterality};
use lfoc_core::geometry::Vec3;

use super::{FOREARM, HAND, UPPER_ARM};
use crate::recording::{joint, JOINT_COUNT};

/// The point at arc length fraction `u ∈ [0, 1]` of a polyline.
pub(super) fn along(path: &[Vec3], u: f64) -> Vec3 {
    let lengths: Vec<f64> = path.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    let total: f64 = lengths.iter().sum();
    let mut target = u.clamp(0.0, 1.0) * total;
    for (w, len) in path.windows(2).zip(&lengths) {
        if target <= *len || len == lengths.last().unwrap_or(&0.0) {
            let t = if *len > 0.0 {
                (target / len).min(1.0)
            } else {
                0.0
            };
            return w[0] + (w[1] - w[0]) * t;
        }
        target -= len;
    }
    path[path.len() - 1]
}

pub(super) fn min_jerk(tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    t * t * t * (10.0 - 15.0 * t + 6.0 * t * t)
}

/// One rest or motion of the hand: the hand position and the body pose as functions of time.
pub(super) struct Phase {
    pub(super) start: f64,
    pub(super) end: f64,
    pub(super) path: Vec<Vec3>,
    /// (shoulder, upper direction, fore direction) at the phase's start and end, world frame.
    pub(super) from: ArmPose,
    pub(super) to: ArmPose,
    /// The hand that works in this phase.
    pub(super) side: Laterality,
    /// Where the other hand rests (world), or `None`: it hangs at the side.
    pub(super) idle: Option<Vec3>,
    /// How high (m) the other hand rises and comes back down over the phase (a gesture), 0 for
    /// none.
    pub(super) gesture: f64,
}

#[derive(Clone, Copy)]
pub(super) struct ArmPose {
    pub(super) shoulder: Vec3,
    pub(super) upper: Vec3,
    pub(super) fore: Vec3,
}

pub(super) struct BodyFrame {
    pub(super) forward: Vec3,
    pub(super) left: Vec3,
    pub(super) up: Vec3,
}

impl BodyFrame {
    pub(super) fn world(&self, body: Vec3) -> Vec3 {
        self.forward * body.x + self.left * body.y + self.up * body.z
    }
}

pub(super) fn arm_pose(frame: &BodyFrame, hand: Vec3, laban: &Laban) -> ArmPose {
    let upper = frame.world(laban.upper_arm.vector());
    let fore = frame.world(laban.forearm.vector());
    ArmPose {
        shoulder: hand - upper * UPPER_ARM - fore * (FOREARM + HAND),
        upper,
        fore,
    }
}

/// The demonstrator's 32 joints (world) at `time` within `phase`.
pub(super) fn demonstrator_joints(
    phase: &Phase,
    time: f64,
    frame: &BodyFrame,
) -> [Vec3; JOINT_COUNT] {
    let side = phase.side;
    let span = (phase.end - phase.start).max(1e-9);
    let s = min_jerk((time - phase.start) / span);
    let hand = along(&phase.path, s);
    let shoulder = phase.from.shoulder * (1.0 - s) + phase.to.shoulder * s;
    let fore = (phase.from.fore * (1.0 - s) + phase.to.fore * s).normalize();
    let upper_hint = (phase.from.upper * (1.0 - s) + phase.to.upper * s).normalize();
    let wrist = hand - fore * HAND;
    let elbow = two_link_elbow(shoulder, wrist, shoulder + upper_hint * UPPER_ARM);

    // The rest of the body, rigid around the demonstrating shoulder.
    let mirror = if side == Laterality::Right { 1.0 } else { -1.0 };
    let b = |x: f64, y: f64, z: f64| shoulder + frame.world(Vec3::new(x, y * mirror, z));
    let mut j = [Vec3::zeros(); JOINT_COUNT];
    let width = 0.36;
    let centre = (0.0, width / 2.0);
    j[joint::PELVIS] = b(-0.02, centre.1, -0.50);
    j[joint::SPINE_NAVEL] = b(-0.02, centre.1, -0.30);
    j[joint::SPINE_CHEST] = b(-0.03, centre.1, -0.10);
    j[joint::NECK] = b(-0.02, centre.1, 0.08);
    j[joint::HEAD] = b(0.0, centre.1, 0.22);
    j[27] = b(0.10, centre.1, 0.20); // nose
    j[28] = b(0.08, centre.1 + 0.03, 0.24);
    j[29] = b(0.0, centre.1 + 0.07, 0.22);
    j[30] = b(0.08, centre.1 - 0.03, 0.24);
    j[31] = b(0.0, centre.1 - 0.07, 0.22);
    let (near, far) = if side == Laterality::Right {
        (
            [
                joint::CLAVICLE_RIGHT,
                joint::SHOULDER_RIGHT,
                joint::ELBOW_RIGHT,
                joint::WRIST_RIGHT,
                joint::HAND_RIGHT,
                joint::HANDTIP_RIGHT,
                joint::THUMB_RIGHT,
            ],
            [
                joint::CLAVICLE_LEFT,
                joint::SHOULDER_LEFT,
                joint::ELBOW_LEFT,
                joint::WRIST_LEFT,
                joint::HAND_LEFT,
                joint::HANDTIP_LEFT,
                joint::THUMB_LEFT,
            ],
        )
    } else {
        (
            [
                joint::CLAVICLE_LEFT,
                joint::SHOULDER_LEFT,
                joint::ELBOW_LEFT,
                joint::WRIST_LEFT,
                joint::HAND_LEFT,
                joint::HANDTIP_LEFT,
                joint::THUMB_LEFT,
            ],
            [
                joint::CLAVICLE_RIGHT,
                joint::SHOULDER_RIGHT,
                joint::ELBOW_RIGHT,
                joint::WRIST_RIGHT,
                joint::HAND_RIGHT,
                joint::HANDTIP_RIGHT,
                joint::THUMB_RIGHT,
            ],
        )
    };
    j[near[0]] = b(-0.02, 0.05, 0.0);
    j[near[1]] = shoulder;
    j[near[2]] = elbow;
    j[near[3]] = wrist;
    j[near[4]] = hand;
    j[near[5]] = hand + fore * 0.07;
    j[near[6]] = hand + frame.up * 0.03;
    let tau = ((time - phase.start) / span).clamp(0.0, 1.0);
    let lift = frame.up * phase.gesture * (std::f64::consts::PI * tau).sin().powi(2);
    j[far[0]] = b(-0.02, width - 0.05, 0.0);
    j[far[1]] = b(0.0, width, 0.0);
    match phase.idle {
        None => {
            j[far[2]] = b(0.0, width + 0.02, -UPPER_ARM) + lift * 0.5;
            j[far[3]] = b(0.02, width + 0.02, -UPPER_ARM - FOREARM) + lift;
            j[far[4]] = b(0.02, width + 0.02, -UPPER_ARM - FOREARM - HAND) + lift;
            j[far[5]] = b(0.02, width + 0.02, -UPPER_ARM - FOREARM - HAND - 0.07) + lift;
            j[far[6]] = b(0.05, width + 0.02, -UPPER_ARM - FOREARM - HAND) + lift;
        }
        Some(rest) => {
            let rest = rest + lift;
            // The hand lies at its rest point, palm down; the arm reaches it by 2-link IK.
            let far_shoulder = j[far[1]];
            let wrist = rest + frame.up * 0.02 - frame.forward * (HAND - 0.02);
            j[far[2]] = two_link_elbow(far_shoulder, wrist, far_shoulder - frame.up * UPPER_ARM);
            j[far[3]] = wrist;
            j[far[4]] = rest;
            j[far[5]] = rest + frame.forward * 0.07;
            j[far[6]] = rest + frame.up * 0.03;
        }
    }
    let pelvis = j[joint::PELVIS];
    legs(&mut j, pelvis, frame);
    j
}

fn legs(j: &mut [Vec3; JOINT_COUNT], pelvis: Vec3, frame: &BodyFrame) {
    for (side, hip) in [(1.0, 18), (-1.0, 22)] {
        let p = |z: f64, x: f64| pelvis + frame.world(Vec3::new(x, 0.09 * side, z));
        j[hip] = p(0.0, 0.0);
        j[hip + 1] = p(-0.42, 0.02);
        j[hip + 2] = p(-0.82, 0.0);
        j[hip + 3] = p(-0.86, 0.12);
    }
}

/// The elbow of a 2-link arm from `shoulder` to `wrist`, on the circle of solutions, nearest to
/// `hint`. A wrist out of reach straightens the arm toward it.
fn two_link_elbow(shoulder: Vec3, wrist: Vec3, hint: Vec3) -> Vec3 {
    let d_vec = wrist - shoulder;
    let d = d_vec.norm().clamp(1e-6, UPPER_ARM + FOREARM - 1e-9);
    let axis = d_vec / d_vec.norm().max(1e-9);
    let a = (UPPER_ARM * UPPER_ARM - FOREARM * FOREARM + d * d) / (2.0 * d);
    let r = (UPPER_ARM * UPPER_ARM - a * a).max(0.0).sqrt();
    let centre = shoulder + axis * a;
    let off = hint - centre;
    let perp = off - axis * off.dot(&axis);
    let perp = if perp.norm() > 1e-9 {
        perp.normalize()
    } else {
        axis.cross(&Vec3::x())
            .try_normalize(1e-9)
            .unwrap_or(Vec3::y())
    };
    centre + perp * r
}

/// A person walking slowly along y 1.3 m behind the demonstrator's side, arms swinging.
pub(super) fn bystander_joints(time: f64) -> [Vec3; JOINT_COUNT] {
    let frame = BodyFrame {
        forward: Vec3::y(),
        left: -Vec3::x(),
        up: Vec3::z(),
    };
    let y = -1.0 + 0.15 * time;
    let swing = 0.25 * (std::f64::consts::TAU * 0.9 * time).sin();
    let shoulder_right = Vec3::new(-1.6, y, 0.55) + frame.world(Vec3::new(0.0, -0.18, 0.0));
    let mut j = [Vec3::zeros(); JOINT_COUNT];
    let c = shoulder_right + frame.world(Vec3::new(0.0, 0.18, 0.0));
    j[joint::PELVIS] = c - Vec3::z() * 0.5;
    j[joint::SPINE_NAVEL] = c - Vec3::z() * 0.3;
    j[joint::SPINE_CHEST] = c - Vec3::z() * 0.1;
    j[joint::NECK] = c + Vec3::z() * 0.08;
    for head in &mut j[26..32] {
        *head = c + Vec3::z() * 0.22;
    }
    for (sign, ids) in [
        (
            -1.0,
            [
                joint::CLAVICLE_RIGHT,
                joint::SHOULDER_RIGHT,
                joint::ELBOW_RIGHT,
                joint::WRIST_RIGHT,
                joint::HAND_RIGHT,
                joint::HANDTIP_RIGHT,
                joint::THUMB_RIGHT,
            ],
        ),
        (
            1.0,
            [
                joint::CLAVICLE_LEFT,
                joint::SHOULDER_LEFT,
                joint::ELBOW_LEFT,
                joint::WRIST_LEFT,
                joint::HAND_LEFT,
                joint::HANDTIP_LEFT,
                joint::THUMB_LEFT,
            ],
        ),
    ] {
        let s = c + frame.world(Vec3::new(0.0, 0.18 * sign, 0.0));
        let dir = (frame.world(Vec3::new(swing * sign, 0.0, -1.0))).normalize();
        j[ids[0]] = c + frame.world(Vec3::new(0.0, 0.05 * sign, 0.0));
        j[ids[1]] = s;
        j[ids[2]] = s + dir * UPPER_ARM;
        j[ids[3]] = s + dir * (UPPER_ARM + FOREARM);
        j[ids[4]] = s + dir * (UPPER_ARM + FOREARM + HAND);
        j[ids[5]] = s + dir * (UPPER_ARM + FOREARM + HAND + 0.07);
        j[ids[6]] = j[ids[4]];
    }
    let pelvis = j[joint::PELVIS];
    legs(&mut j, pelvis, &frame);
    j
}
