//! Reading the Azure Kinect body-tracking JSON that the SDK's `offline_processor` writes
//! (formats.md §6.2): `frames[]`, each with `timestamp_usec` and `bodies[]`, each body with a
//! stable `body_id`, 32 `joint_positions` in millimetres in the depth camera's frame, and 32
//! `joint_orientations` (quaternions, w first). This module is the only one that names the
//! file's shape; it converts to metres and keeps only what observation uses (positions). The
//! orientations are skipped without converting their numbers, which is most of the parse time
//! saved. `frame_id` is not used: it counts skipped captures too, so time comes from the
//! timestamps.

use serde::de::IgnoredAny;
use serde::Deserialize;

use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::Vec3;

/// Number of joints of the Azure Kinect body model (`K4ABT_JOINT_COUNT`).
pub const JOINT_COUNT: usize = 32;

/// Joint indices (`k4abt_joint_id_t`) that observation reads.
pub mod joint {
    pub const PELVIS: usize = 0;
    pub const SPINE_NAVEL: usize = 1;
    pub const SPINE_CHEST: usize = 2;
    pub const NECK: usize = 3;
    pub const CLAVICLE_LEFT: usize = 4;
    pub const SHOULDER_LEFT: usize = 5;
    pub const ELBOW_LEFT: usize = 6;
    pub const WRIST_LEFT: usize = 7;
    pub const HAND_LEFT: usize = 8;
    pub const HANDTIP_LEFT: usize = 9;
    pub const THUMB_LEFT: usize = 10;
    pub const CLAVICLE_RIGHT: usize = 11;
    pub const SHOULDER_RIGHT: usize = 12;
    pub const ELBOW_RIGHT: usize = 13;
    pub const WRIST_RIGHT: usize = 14;
    pub const HAND_RIGHT: usize = 15;
    pub const HANDTIP_RIGHT: usize = 16;
    pub const THUMB_RIGHT: usize = 17;
    pub const HEAD: usize = 26;
}

/// The joint names in index order, as the offline processor writes them.
pub const JOINT_NAMES: [&str; JOINT_COUNT] = [
    "PELVIS",
    "SPINE_NAVEL",
    "SPINE_CHEST",
    "NECK",
    "CLAVICLE_LEFT",
    "SHOULDER_LEFT",
    "ELBOW_LEFT",
    "WRIST_LEFT",
    "HAND_LEFT",
    "HANDTIP_LEFT",
    "THUMB_LEFT",
    "CLAVICLE_RIGHT",
    "SHOULDER_RIGHT",
    "ELBOW_RIGHT",
    "WRIST_RIGHT",
    "HAND_RIGHT",
    "HANDTIP_RIGHT",
    "THUMB_RIGHT",
    "HIP_LEFT",
    "KNEE_LEFT",
    "ANKLE_LEFT",
    "FOOT_LEFT",
    "HIP_RIGHT",
    "KNEE_RIGHT",
    "ANKLE_RIGHT",
    "FOOT_RIGHT",
    "HEAD",
    "NOSE",
    "EYE_LEFT",
    "EAR_LEFT",
    "EYE_RIGHT",
    "EAR_RIGHT",
];

/// A body-tracking recording: every frame, in file order (timestamps strictly increasing).
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    pub frames: Vec<Frame>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Device timestamp (µs).
    pub timestamp_usec: u64,
    pub bodies: Vec<Body>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub id: u32,
    /// Joint positions in the depth camera's frame (m), indexed by [`joint`].
    pub camera_joints: [Vec3; JOINT_COUNT],
}

#[derive(Deserialize)]
struct RawRecording {
    frames: Vec<RawFrame>,
}

#[derive(Deserialize)]
struct RawFrame {
    timestamp_usec: u64,
    bodies: Vec<RawBody>,
}

#[derive(Deserialize)]
struct RawBody {
    body_id: u32,
    joint_positions: [[f64; 3]; JOINT_COUNT],
    #[allow(dead_code)]
    #[serde(default)]
    joint_orientations: IgnoredAny,
}

/// Parse the offline processor's JSON. Syntax and shape errors carry line and column.
pub fn parse(text: &str) -> Result<Recording, Diagnostic> {
    let raw: RawRecording = serde_json::from_str(text)
        .map_err(|e| super::error::json("body-tracking recording", text, &e))?;
    let mut frames = Vec::with_capacity(raw.frames.len());
    let mut previous: Option<u64> = None;
    for (index, f) in raw.frames.into_iter().enumerate() {
        if let Some(p) = previous {
            if f.timestamp_usec <= p {
                return Err(super::error::bad_value(
                    "lfoc::observe::timestamps",
                    format!(
                        "frame {index} of the recording has timestamp_usec {} which is not after \
                         the previous frame's {p}",
                        f.timestamp_usec
                    ),
                    "frames must be in recording order with strictly increasing device \
                     timestamps, as the offline processor writes them"
                        .into(),
                ));
            }
        }
        previous = Some(f.timestamp_usec);
        let bodies = f
            .bodies
            .into_iter()
            .map(|b| Body {
                id: b.body_id,
                camera_joints: b.joint_positions.map(|[x, y, z]| Vec3::new(x, y, z) * 1e-3),
            })
            .collect();
        frames.push(Frame {
            timestamp_usec: f.timestamp_usec,
            bodies,
        });
    }
    Ok(Recording { frames })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body_json(id: u32) -> String {
        let joints: Vec<String> = (0..JOINT_COUNT)
            .map(|i| format!("[{}, 2.0, 1000.0]", i))
            .collect();
        let quats = vec!["[1.0, 0.0, 0.0, 0.0]"; JOINT_COUNT].join(",");
        format!(
            r#"{{"body_id": {id}, "joint_positions": [{}], "joint_orientations": [{quats}]}}"#,
            joints.join(",")
        )
    }

    #[test]
    fn reads_frames_in_metres() {
        let text = format!(
            r#"{{"k4abt_sdk_version": "1.1.2", "joint_names": [], "frames": [
                {{"timestamp_usec": 100, "frame_id": 0, "num_bodies": 1, "bodies": [{}]}},
                {{"timestamp_usec": 133433, "frame_id": 2, "num_bodies": 0, "bodies": []}}]}}"#,
            body_json(3)
        );
        let r = parse(&text).unwrap();
        assert_eq!(r.frames.len(), 2);
        assert_eq!(r.frames[0].bodies[0].id, 3);
        let j = r.frames[0].bodies[0].camera_joints[joint::HAND_RIGHT];
        assert!((j - Vec3::new(0.015, 0.002, 1.0)).norm() < 1e-12);
        assert!(r.frames[1].bodies.is_empty());
    }

    #[test]
    fn wrong_joint_count_names_line_and_column() {
        let text = "{\"frames\": [\n {\"timestamp_usec\": 1, \"bodies\": [\n  {\"body_id\": 1, \"joint_positions\": [[1, 2, 3]]}]}]}";
        let d = parse(text).unwrap_err();
        assert!(d.message.contains("line 3"), "{}", d.message);
        assert!(d.message.contains("length"), "{}", d.message);
    }

    #[test]
    fn timestamps_must_increase() {
        let text = r#"{"frames": [{"timestamp_usec": 5, "bodies": []}, {"timestamp_usec": 5, "bodies": []}]}"#;
        let d = parse(text).unwrap_err();
        assert_eq!(d.code, "lfoc::observe::timestamps");
    }
}
