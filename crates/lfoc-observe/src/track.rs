//! From a recording to the demonstrator's track: one body's joints in the world frame on a
//! uniform time grid.
//!
//! - **Who demonstrates.** Other people may walk through the view. The demonstrator is the
//!   body (by `body_id`) that works at the scene: the one whose nearer hand is, in the median
//!   frame, closest to a scene object (a bystander may swing their arms a lot, but far from the
//!   table). Without scene positions the body whose hands travel furthest relative to its own
//!   pelvis is taken. Ties go to the lower id; the choice is made once for the whole recording,
//!   so a bystander never takes over mid-task.
//! - **Time grid.** The period is the median spacing of the frame timestamps (33.3 ms at 30 fps).
//!   Every grid instant is interpolated linearly between the two frames of the demonstrator
//!   around it. A frame the tracker dropped, or one where the demonstrator was not found, is a
//!   hole; holes up to [`MAX_BRIDGED_GAP`] (a few frames) are bridged, longer ones are a
//!   diagnostic, since a stop or a motion could hide in them.
//! - **World frame.** Positions are mapped by `world_from_camera` (camera.json).

use std::collections::BTreeMap;

use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::{Point3, Pose, Vec3};

use super::recording::{joint, Recording, JOINT_COUNT};

/// The longest hole in the demonstrator's frames that is bridged by interpolation (s).
pub const MAX_BRIDGED_GAP: f64 = 0.25;

/// The demonstrator's joints, world frame (m), sampled every `dt` seconds from `t0`.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    pub body_id: u32,
    /// Time of sample 0, in seconds from the recording's first frame.
    pub t0: f64,
    pub dt: f64,
    pub world_joints: Vec<[Vec3; JOINT_COUNT]>,
}

impl Track {
    pub fn len(&self) -> usize {
        self.world_joints.len()
    }

    pub fn is_empty(&self) -> bool {
        self.world_joints.is_empty()
    }

    pub fn time(&self, sample: usize) -> f64 {
        self.t0 + sample as f64 * self.dt
    }

    pub fn joint(&self, sample: usize, joint: usize) -> Vec3 {
        self.world_joints[sample][joint]
    }
}

/// `scene_points` are world positions of the scene's objects (m), used to tell the demonstrator
/// from bystanders.
pub fn build(
    recording: &Recording,
    world_from_camera: &Pose,
    scene_points: &[Vec3],
) -> Result<Track, Diagnostic> {
    let frames = &recording.frames;
    if frames.is_empty() {
        return Err(super::error::no_frames());
    }
    let body_id = demonstrator(recording, world_from_camera, scene_points)
        .ok_or_else(|| super::error::no_body(frames.len()))?;
    let first_usec = frames[0].timestamp_usec;
    let seconds = |usec: u64| (usec - first_usec) as f64 * 1e-6;

    // The demonstrator's frames: (time, camera-frame joints).
    let present: Vec<(f64, &[Vec3; JOINT_COUNT])> = frames
        .iter()
        .filter_map(|f| {
            f.bodies
                .iter()
                .find(|b| b.id == body_id)
                .map(|b| (seconds(f.timestamp_usec), &b.camera_joints))
        })
        .collect();
    let dt = median_period(recording);
    let duration = present[present.len() - 1].0 - present[0].0;
    if present.len() < 2 || dt <= 0.0 {
        return Err(super::error::too_short(present.len(), duration));
    }
    for pair in present.windows(2) {
        if pair[1].0 - pair[0].0 > MAX_BRIDGED_GAP {
            return Err(super::error::gap(
                pair[0].0,
                pair[1].0,
                MAX_BRIDGED_GAP,
                body_id,
            ));
        }
    }
    let t0 = present[0].0;
    let samples = (duration / dt + 1e-9).floor() as usize + 1;
    let mut world_joints = Vec::with_capacity(samples);
    let mut k = 0; // present[k].0 <= t < present[k + 1].0
    for s in 0..samples {
        let t = t0 + s as f64 * dt;
        while k + 2 < present.len() && present[k + 1].0 <= t {
            k += 1;
        }
        let (ta, a) = present[k];
        let (tb, b) = present[k + 1];
        let w = ((t - ta) / (tb - ta)).clamp(0.0, 1.0);
        let mut joints = [Vec3::zeros(); JOINT_COUNT];
        for (j, out) in joints.iter_mut().enumerate() {
            let camera = a[j] * (1.0 - w) + b[j] * w;
            *out = (world_from_camera * Point3::from(camera)).coords;
        }
        world_joints.push(joints);
    }
    Ok(Track {
        body_id,
        t0,
        dt,
        world_joints,
    })
}

/// The body working at the scene (module doc).
fn demonstrator(
    recording: &Recording,
    world_from_camera: &Pose,
    scene_points: &[Vec3],
) -> Option<u32> {
    if scene_points.is_empty() {
        return most_moving(recording);
    }
    let mut distances: BTreeMap<u32, Vec<f64>> = BTreeMap::new();
    for frame in &recording.frames {
        for body in &frame.bodies {
            let d = [joint::HAND_LEFT, joint::HAND_RIGHT]
                .iter()
                .map(|&h| (world_from_camera * Point3::from(body.camera_joints[h])).coords)
                .flat_map(|hand| scene_points.iter().map(move |p| (hand - p).norm()))
                .fold(f64::INFINITY, f64::min);
            distances.entry(body.id).or_default().push(d);
        }
    }
    distances
        .into_iter()
        .map(|(id, mut ds)| {
            ds.sort_by(f64::total_cmp);
            (id, ds[ds.len() / 2])
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(id, _)| id)
}

/// The body whose hands move most relative to its pelvis.
fn most_moving(recording: &Recording) -> Option<u32> {
    let mut travel: BTreeMap<u32, f64> = BTreeMap::new();
    let mut last: BTreeMap<u32, (Vec3, Vec3)> = BTreeMap::new();
    for frame in &recording.frames {
        for body in &frame.bodies {
            let j = &body.camera_joints;
            let rel = (
                j[joint::HAND_LEFT] - j[joint::PELVIS],
                j[joint::HAND_RIGHT] - j[joint::PELVIS],
            );
            let entry = travel.entry(body.id).or_insert(0.0);
            if let Some((l, r)) = last.get(&body.id) {
                *entry += (rel.0 - l).norm() + (rel.1 - r).norm();
            }
            last.insert(body.id, rel);
        }
    }
    // max_by keeps the last maximum; iterate in descending id so ties go to the lower id.
    travel
        .iter()
        .rev()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(id, _)| *id)
}

fn median_period(recording: &Recording) -> f64 {
    let mut steps: Vec<u64> = recording
        .frames
        .windows(2)
        .map(|w| w[1].timestamp_usec - w[0].timestamp_usec)
        .collect();
    if steps.is_empty() {
        return 0.0;
    }
    steps.sort_unstable();
    steps[steps.len() / 2] as f64 * 1e-6
}
