//! A synthetic demonstration: renders an [`Observation`] (the task sequence with its hand
//! positions, via points, rotations and Labanotation cells) into the four files a real one has,
//! so observation can be tested without a camera. Pure and deterministic: the same input and
//! seed give the same bytes.
//!
//! **Timing.** The hand rests [`SynthOptions::pause`] at every stop (longer at both ends) and
//! moves between stops along the task's path (straight from start to end; through the via
//! points for bring; along the arc about the hinge for rotate) with a minimum-jerk profile over
//! the path's arc length, at a mean speed of [`SynthOptions::speed`]. The utterance of each task
//! is spoken from just after the hand stops to just after it starts again.
//!
//! **Body.** A standing person facing `facing`, with the demonstrating arm as a 2-link chain
//! (upper arm [`UPPER_ARM`], forearm [`FOREARM`], wrist to hand joint [`HAND`]). At each stop the
//! arm takes exactly the requested Labanotation cells (their centre directions): the shoulder
//! sits at `hand − L1·upper − (L2 + L3)·fore`, and the whole body is placed rigidly around it,
//! as a person leans or steps to reach. Between stops the body moves with the hand's time
//! profile, the forearm direction is interpolated, and the elbow is placed by 2-link IK on the
//! circle of solutions nearest to the interpolated upper-arm direction. The other arm hangs.
//!
//! **Sensor.** Joint positions go to the depth camera frame by `world_from_camera⁻¹`, in mm,
//! with Gaussian jitter ([`SynthOptions::jitter`]); frames are dropped at random (never more than
//! two in a row; their `frame_id` is skipped, as the offline processor does), and in a few frames
//! the tracker loses the demonstrator. An optional bystander walks past behind the table
//! swinging their arms.

use lfoc_check::checked::{Laban, Laterality};
use lfoc_core::geometry::{pose, Point3, Pose, Quat, Vec3};
use lfoc_core::rng::SplitMix64;

use super::recording::{joint, JOINT_COUNT, JOINT_NAMES};
use super::{DemoTexts, Observation, ObservedTask, TaskKind, TimeRange};

pub const UPPER_ARM: f64 = 0.29;
pub const FOREARM: f64 = 0.25;
pub const HAND: f64 = 0.08;

#[derive(Clone, Debug, PartialEq)]
pub struct SynthOptions {
    pub seed: u64,
    pub fps: f64,
    /// Rest at each stop between tasks (s); the first and last stops rest 1.5× as long.
    pub pause: f64,
    /// Mean hand speed during a motion (m/s).
    pub speed: f64,
    /// Standard deviation of the per-coordinate joint jitter (m).
    pub jitter: f64,
    /// Probability that a frame is dropped.
    pub drop_rate: f64,
    /// Probability that a (kept) frame lacks the demonstrator.
    pub lost_rate: f64,
    pub demonstrator_id: u32,
    /// A walking bystander with this body id, if any.
    pub bystander_id: Option<u32>,
    /// The direction the demonstrator faces (world, horizontal).
    pub facing: Vec3,
}

impl Default for SynthOptions {
    fn default() -> Self {
        SynthOptions {
            seed: 1,
            fps: 30.0,
            pause: 0.9,
            speed: 0.22,
            jitter: 0.003,
            drop_rate: 0.03,
            lost_rate: 0.01,
            demonstrator_id: 1,
            bystander_id: None,
            facing: Vec3::x(),
        }
    }
}

/// A camera 1.6 m in front of the demonstrator's table side, 0.5 m up, looking back at them
/// (toward −x) and slightly down: the depth frame has x right, y down, z forward.
pub fn default_camera() -> Pose {
    let forward = Vec3::new(-1.0, 0.0, -0.25).normalize();
    let right = forward.cross(&Vec3::z()).normalize();
    let down = forward.cross(&right);
    let r = nalgebra::Rotation3::from_basis_unchecked(&[right, down, forward]);
    pose(Vec3::new(1.2, 0.1, 0.5), Quat::from_rotation_matrix(&r))
}

/// The synthetic demonstration, and what it truly contains.
#[derive(Clone, Debug)]
pub struct Synthetic {
    pub texts: DemoTexts,
    /// The motion interval of each task (s from the first frame).
    pub motions: Vec<TimeRange>,
}

/// The hand path of one task, as points from its start to its end.
fn task_path(task: &ObservedTask, start: Vec3) -> Vec<Vec3> {
    match task.kind {
        TaskKind::Bring => std::iter::once(start)
            .chain(task.via.iter().copied())
            .collect(),
        TaskKind::Rotate => match &task.rotation {
            Some(r) => {
                let steps = 32;
                let radial = start - r.center;
                (0..=steps)
                    .map(|i| {
                        let q = Quat::from_axis_angle(&r.axis, r.angle * i as f64 / steps as f64);
                        r.center + q * radial
                    })
                    .collect()
            }
            None => vec![start, task.end],
        },
        _ => vec![start, task.end],
    }
}

/// The point at arc length fraction `u ∈ [0, 1]` of a polyline.
fn along(path: &[Vec3], u: f64) -> Vec3 {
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

fn min_jerk(tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    t * t * t * (10.0 - 15.0 * t + 6.0 * t * t)
}

/// One rest or motion of the hand: the hand position and the body pose as functions of time.
struct Phase {
    start: f64,
    end: f64,
    path: Vec<Vec3>,
    /// (shoulder, upper direction, fore direction) at the phase's start and end, world frame.
    from: ArmPose,
    to: ArmPose,
}

#[derive(Clone, Copy)]
struct ArmPose {
    shoulder: Vec3,
    upper: Vec3,
    fore: Vec3,
}

struct BodyFrame {
    forward: Vec3,
    left: Vec3,
    up: Vec3,
}

impl BodyFrame {
    fn world(&self, body: Vec3) -> Vec3 {
        self.forward * body.x + self.left * body.y + self.up * body.z
    }
}

fn arm_pose(frame: &BodyFrame, hand: Vec3, laban: &Laban) -> ArmPose {
    let upper = frame.world(laban.upper_arm.vector());
    let fore = frame.world(laban.forearm.vector());
    ArmPose {
        shoulder: hand - upper * UPPER_ARM - fore * (FOREARM + HAND),
        upper,
        fore,
    }
}

/// Render the observation's task sequence into a demonstration.
pub fn render(observation: &Observation, options: &SynthOptions) -> Synthetic {
    let facing = Vec3::new(options.facing.x, options.facing.y, 0.0).normalize();
    let frame = BodyFrame {
        forward: facing,
        left: Vec3::z().cross(&facing),
        up: Vec3::z(),
    };
    let tasks = &observation.tasks;
    let mut phases = Vec::new();
    let mut utterances = Vec::new();
    let mut motions = Vec::new();
    let mut t = 0.0;
    let mut hand = tasks.first().map_or(Vec3::zeros(), |k| k.start);
    let mut pose_now = tasks
        .first()
        .map(|k| arm_pose(&frame, hand, &k.start_laban))
        .unwrap_or(ArmPose {
            shoulder: hand,
            upper: -Vec3::z(),
            fore: -Vec3::z(),
        });
    for (i, task) in tasks.iter().enumerate() {
        let rest = if i == 0 {
            1.5 * options.pause
        } else {
            options.pause
        };
        phases.push(Phase {
            start: t,
            end: t + rest,
            path: vec![hand],
            from: pose_now,
            to: pose_now,
        });
        let path = task_path(task, hand);
        let length: f64 = path.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        let duration = (length / options.speed).max(0.8);
        let motion = TimeRange {
            start: t + rest,
            end: t + rest + duration,
        };
        utterances.push((task.utterance.clone(), t + 0.1, motion.start + 0.3));
        motions.push(motion);
        let end = path[path.len() - 1];
        let next = arm_pose(&frame, end, &task.end_laban);
        phases.push(Phase {
            start: motion.start,
            end: motion.end,
            path,
            from: pose_now,
            to: next,
        });
        t = motion.end;
        hand = end;
        pose_now = next;
    }
    phases.push(Phase {
        start: t,
        end: t + 1.5 * options.pause,
        path: vec![hand],
        from: pose_now,
        to: pose_now,
    });
    let duration = t + 1.5 * options.pause;

    let camera_from_world = observation.world_from_camera.inverse();
    let mut rng = SplitMix64::new(options.seed);
    let dt = 1.0 / options.fps;
    let frames = (duration / dt).floor() as usize + 1;
    let mut json = String::with_capacity(frames * 4000);
    json.push_str("{\n    \"k4abt_sdk_version\": \"1.1.2\",\n    \"source_file\": \"synthetic.mkv\",\n    \"joint_names\": [");
    let names: Vec<String> = JOINT_NAMES.iter().map(|n| format!("\"{n}\"")).collect();
    json.push_str(&names.join(", "));
    json.push_str("],\n    \"frames\": [");
    let mut first = true;
    let mut dropped_run = 0;
    let mut phase = 0;
    for f in 0..frames {
        let time = f as f64 * dt;
        // Draw every random number in a fixed order, so dropping does not shift the others.
        let drop = rng.open_unit() < options.drop_rate;
        let lost = rng.open_unit() < options.lost_rate;
        while phase + 1 < phases.len() && time > phases[phase].end {
            phase += 1;
        }
        let demonstrator =
            demonstrator_joints(&phases[phase], time, &frame, observation.laterality);
        let mut bodies = Vec::new();
        if !lost || f == 0 || f + 1 == frames {
            bodies.push((options.demonstrator_id, demonstrator));
        }
        if let Some(id) = options.bystander_id {
            bodies.push((id, bystander_joints(time)));
        }
        let noisy: Vec<(u32, [Vec3; JOINT_COUNT])> = bodies
            .into_iter()
            .map(|(id, joints)| {
                let camera = joints.map(|w| {
                    let jitter = Vec3::new(rng.gauss(), rng.gauss(), rng.gauss()) * options.jitter;
                    (camera_from_world * Point3::from(w)).coords + jitter
                });
                (id, camera)
            })
            .collect();
        if drop && dropped_run < 2 && f > 0 && f + 1 < frames {
            dropped_run += 1;
            continue;
        }
        dropped_run = 0;
        if !first {
            json.push(',');
        }
        first = false;
        let yaw = camera_from_world.rotation * Quat::face_towards(&frame.forward, &frame.up);
        write_frame(
            &mut json,
            f,
            1_000_000 + (time * 1e6).round() as u64,
            &noisy,
            &yaw,
        );
    }
    json.push_str("\n    ]\n}\n");

    let transcript = transcript_json(&utterances);
    Synthetic {
        texts: DemoTexts {
            dir: std::path::PathBuf::from("synthetic"),
            body: json,
            transcript,
            camera: super::camera::to_json(&observation.world_from_camera),
            scene: format!("{}\n", observation.scene_text.trim_end()),
        },
        motions,
    }
}

fn write_frame(
    out: &mut String,
    id: usize,
    usec: u64,
    bodies: &[(u32, [Vec3; JOINT_COUNT])],
    q: &Quat,
) {
    use std::fmt::Write;
    let _ = write!(
        out,
        "\n        {{\n            \"timestamp_usec\": {usec},\n            \"frame_id\": {id},\n            \"num_bodies\": {},\n            \"bodies\": [",
        bodies.len()
    );
    for (b, (body_id, joints)) in bodies.iter().enumerate() {
        if b > 0 {
            out.push(',');
        }
        let _ = write!(out, "\n                {{\n                    \"body_id\": {body_id},\n                    \"joint_positions\": [");
        for (j, p) in joints.iter().enumerate() {
            let sep = if j > 0 { "," } else { "" };
            let mm = p * 1000.0;
            let _ = write!(
                out,
                "{sep}\n                        [{:.4}, {:.4}, {:.4}]",
                mm.x, mm.y, mm.z
            );
        }
        out.push_str("\n                    ],\n                    \"joint_orientations\": [");
        let qq = q.quaternion();
        for j in 0..JOINT_COUNT {
            let sep = if j > 0 { "," } else { "" };
            let _ = write!(
                out,
                "{sep}\n                        [{:.6}, {:.6}, {:.6}, {:.6}]",
                qq.w, qq.i, qq.j, qq.k
            );
        }
        out.push_str("\n                    ]\n                }");
    }
    out.push_str("\n            ]\n        }");
}

fn transcript_json(utterances: &[(String, f64, f64)]) -> String {
    let texts: Vec<String> = utterances
        .iter()
        .map(|(t, _, _)| serde_json::to_string(t).unwrap_or_else(|_| "\"\"".into()))
        .collect();
    let starts: Vec<String> = utterances
        .iter()
        .map(|(_, s, _)| format!("{s:.3}"))
        .collect();
    let ends: Vec<String> = utterances
        .iter()
        .map(|(_, _, e)| format!("{e:.3}"))
        .collect();
    format!(
        "{{\n  \"recognized_text\": [{}],\n  \"segment_time_start\": [{}],\n  \"segment_time_end\": [{}]\n}}\n",
        texts.join(", "),
        starts.join(", "),
        ends.join(", ")
    )
}

/// The demonstrator's 32 joints (world) at `time` within `phase`.
fn demonstrator_joints(
    phase: &Phase,
    time: f64,
    frame: &BodyFrame,
    side: Laterality,
) -> [Vec3; JOINT_COUNT] {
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
    j[far[0]] = b(-0.02, width - 0.05, 0.0);
    j[far[1]] = b(0.0, width, 0.0);
    j[far[2]] = b(0.0, width + 0.02, -UPPER_ARM);
    j[far[3]] = b(0.02, width + 0.02, -UPPER_ARM - FOREARM);
    j[far[4]] = b(0.02, width + 0.02, -UPPER_ARM - FOREARM - HAND);
    j[far[5]] = b(0.02, width + 0.02, -UPPER_ARM - FOREARM - HAND - 0.07);
    j[far[6]] = b(0.05, width + 0.02, -UPPER_ARM - FOREARM - HAND);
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
fn bystander_joints(time: f64) -> [Vec3; JOINT_COUNT] {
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
