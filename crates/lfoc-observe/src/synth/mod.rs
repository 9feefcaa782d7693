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
//! circle of solutions nearest to the interpolated upper-arm direction. Each task is made by its
//! own hand (`ObservedTask::hand`); the other arm hangs, or its hand rests at a point
//! ([`SynthOptions::idle_rest`], with extra jitter [`SynthOptions::idle_jitter`]), reached by
//! 2-link IK, and may wave during one task's motion ([`SynthOptions::idle_gesture`]). When the hands change, the body shifts in the middle 8% of the rest between
//! them, both hands still; before the shift the hand that worked keeps its end pose, after it
//! the other hand has its start pose.
//!
//! **Sensor.** Joint positions go to the depth camera frame by `world_from_camera⁻¹`, in mm,
//! with Gaussian jitter ([`SynthOptions::jitter`]); frames are dropped at random (never more than
//! two in a row; their `frame_id` is skipped, as the offline processor does), and in a few frames
//! the tracker loses the demonstrator. An optional bystander walks past behind the table
//! swinging their arms.

use lfoc_core::geometry::{pose, Point3, Pose, Quat, Vec3};
use lfoc_core::rng::SplitMix64;

use lfoc_check::checked::Laterality;

use super::recording::{joint, JOINT_COUNT, JOINT_NAMES};
use super::{DemoTexts, Observation, ObservedTask, TaskKind, TimeRange};

mod body;
mod json;

use body::{arm_pose, bystander_joints, demonstrator_joints, ArmPose, BodyFrame, Phase};
use json::{transcript_json, write_frame};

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
    /// Where the hand that does not work rests (world, m) until it first works, or `None`: it
    /// hangs at the side. A hand that has worked rests where it stopped while the other works;
    /// a demonstration that changes hands needs this at the second hand's first start.
    pub idle_rest: Option<Vec3>,
    /// Extra jitter on the resting hand's joints (m, standard deviation per coordinate): a
    /// hand the tracker sees poorly (occluded, at the edge of the view).
    pub idle_jitter: f64,
    /// `(task, A)`: during the motion of task number `task`, the hand that does not work rises
    /// `A` metres and comes back down (a gesture while the demonstrator speaks): a motion of the
    /// other hand at the same time as the working one, faster than it when `A` is large.
    pub idle_gesture: Option<(usize, f64)>,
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
            idle_rest: None,
            idle_jitter: 0.0,
            idle_gesture: None,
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
    let mut side = tasks.first().map_or(observation.laterality, |k| k.hand);
    // Where each hand rests while the other works: [left, right].
    let slot = |s: Laterality| usize::from(s == Laterality::Right);
    let mut resting = [options.idle_rest; 2];
    for (i, task) in tasks.iter().enumerate() {
        let rest = if i == 0 {
            1.5 * options.pause
        } else {
            options.pause
        };
        if task.hand != side {
            // The hands change over the rest: the hand that worked stays where it stopped, the
            // other is at its start, and the body shifts between them.
            // Until the shift the hand that worked keeps its pose (the stop shows its end
            // cells), after it the other hand has its start pose.
            let (a, b) = (t + 0.46 * rest, t + 0.54 * rest);
            phases.push(Phase {
                start: t,
                end: a,
                path: vec![hand],
                from: pose_now,
                to: pose_now,
                side,
                idle: resting[slot(side) ^ 1],
                gesture: 0.0,
            });
            resting[slot(side)] = Some(hand);
            let mirror = if side == Laterality::Right { 1.0 } else { -1.0 };
            let shoulder = pose_now.shoulder + frame.world(Vec3::new(0.0, 0.36 * mirror, 0.0));
            side = task.hand;
            hand = task.start;
            let next = arm_pose(&frame, hand, &task.start_laban);
            phases.push(Phase {
                start: a,
                end: b,
                path: vec![hand],
                from: ArmPose { shoulder, ..next },
                to: next,
                side,
                idle: resting[slot(side) ^ 1],
                gesture: 0.0,
            });
            phases.push(Phase {
                start: b,
                end: t + rest,
                path: vec![hand],
                from: next,
                to: next,
                side,
                idle: resting[slot(side) ^ 1],
                gesture: 0.0,
            });
            pose_now = next;
        } else {
            phases.push(Phase {
                start: t,
                end: t + rest,
                path: vec![hand],
                from: pose_now,
                to: pose_now,
                side,
                idle: resting[slot(side) ^ 1],
                gesture: 0.0,
            });
        }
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
            side,
            idle: resting[slot(side) ^ 1],
            gesture: options
                .idle_gesture
                .filter(|(task, _)| *task == i)
                .map_or(0.0, |(_, a)| a),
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
        side,
        idle: resting[slot(side) ^ 1],
        gesture: 0.0,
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
        let demonstrator = demonstrator_joints(&phases[phase], time, &frame);
        let idle_joints = if phases[phase].side == Laterality::Right {
            [
                joint::WRIST_LEFT,
                joint::HAND_LEFT,
                joint::HANDTIP_LEFT,
                joint::THUMB_LEFT,
            ]
        } else {
            [
                joint::WRIST_RIGHT,
                joint::HAND_RIGHT,
                joint::HANDTIP_RIGHT,
                joint::THUMB_RIGHT,
            ]
        };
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
                let mut camera = joints.map(|w| {
                    let jitter = Vec3::new(rng.gauss(), rng.gauss(), rng.gauss()) * options.jitter;
                    (camera_from_world * Point3::from(w)).coords + jitter
                });
                if id == options.demonstrator_id && options.idle_jitter > 0.0 {
                    for j in idle_joints {
                        camera[j] +=
                            Vec3::new(rng.gauss(), rng.gauss(), rng.gauss()) * options.idle_jitter;
                    }
                }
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
