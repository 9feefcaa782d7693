//! Reading `camera.json`: the pose of the depth camera in the world (marker) frame, found from
//! the AR marker before the demonstration. The Kinect's depth frame has x right, y down and z
//! along the optical axis; `world_from_camera` maps it to the world frame (z up).
//!
//! ```json
//! { "world_from_camera": { "translation_m": [x, y, z], "rotation_xyzw": [x, y, z, w] } }
//! ```
//!
//! The quaternion is lfoc's one convention, `w` last (docs/cli.md, "Quaternions"). The earlier
//! key `rotation_wxyz` (`w` first) is refused with the same rotation spelt the new way, so a
//! file in the old order is never read as a different rotation.

use serde::Deserialize;

use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::{pose, Pose, Quat, Vec3};
use nalgebra::Quaternion;

#[derive(Deserialize)]
struct RawCamera {
    world_from_camera: RawPose,
}

#[derive(Deserialize)]
struct RawPose {
    translation_m: [f64; 3],
    #[serde(default)]
    rotation_xyzw: Option<[f64; 4]>,
    /// The key before the one convention: read only to say how to rewrite it.
    #[serde(default)]
    rotation_wxyz: Option<[f64; 4]>,
}

/// How far from 1 a quaternion's norm may be before it is an error rather than rounding.
const UNIT_TOLERANCE: f64 = 1e-3;

pub fn parse(text: &str) -> Result<Pose, Diagnostic> {
    let raw: RawCamera =
        serde_json::from_str(text).map_err(|e| super::error::json("camera transform", text, &e))?;
    let [x, y, z, w] = match raw.world_from_camera {
        RawPose {
            rotation_wxyz: Some(wxyz),
            ..
        } => return Err(super::error::camera_wxyz(wxyz)),
        RawPose {
            rotation_xyzw: Some(xyzw),
            ..
        } => xyzw,
        RawPose { .. } => return Err(super::error::camera_no_rotation()),
    };
    let q = Quaternion::new(w, x, y, z);
    let norm = q.norm();
    if (norm - 1.0).abs() > UNIT_TOLERANCE {
        return Err(super::error::camera_not_unit([x, y, z, w], norm));
    }
    let [tx, ty, tz] = raw.world_from_camera.translation_m;
    Ok(pose(Vec3::new(tx, ty, tz), Quat::from_quaternion(q)))
}

/// The JSON text of a camera pose, as [`parse`] reads it (fixed precision).
pub fn to_json(world_from_camera: &Pose) -> String {
    let t = world_from_camera.translation.vector;
    let q = world_from_camera.rotation.quaternion();
    format!(
        "{{\n  \"world_from_camera\": {{\n    \"translation_m\": [{:.6}, {:.6}, {:.6}],\n    \
         \"rotation_xyzw\": [{:.9}, {:.9}, {:.9}, {:.9}]\n  }}\n}}\n",
        t.x, t.y, t.z, q.i, q.j, q.k, q.w
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use lfoc_core::geometry::rpy;

    #[test]
    fn round_trips_through_json() {
        let p = pose(Vec3::new(1.0, -0.5, 0.7), rpy(0.3, -1.2, 2.0));
        let back = parse(&to_json(&p)).unwrap();
        assert!((back.translation.vector - p.translation.vector).norm() < 1e-6);
        assert!(back.rotation.angle_to(&p.rotation) < 1e-8);
    }

    #[test]
    fn rejects_non_unit_rotation() {
        let d = parse(
            r#"{"world_from_camera": {"translation_m": [0,0,0], "rotation_xyzw": [0,0,0,2]}}"#,
        )
        .unwrap_err();
        assert!(d.message.contains("norm 2.000000"), "{}", d.message);
    }

    #[test]
    fn the_rotation_is_w_last_and_the_w_first_key_is_refused_with_its_rewrite() {
        // A quarter turn about z, w last.
        let (s, c) = (
            std::f64::consts::FRAC_PI_4.sin(),
            std::f64::consts::FRAC_PI_4.cos(),
        );
        let text = format!(
            r#"{{"world_from_camera": {{"translation_m": [0,0,0], "rotation_xyzw": [0,0,{s},{c}]}}}}"#
        );
        let p = parse(&text).unwrap();
        assert!((p.rotation.angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
        assert!((p.rotation.axis().unwrap().z - 1.0).abs() < 1e-9);
        assert!(to_json(&p)
            .contains("\"rotation_xyzw\": [0.000000000, 0.000000000, 0.707106781, 0.707106781]"));
        let old = r#"{"world_from_camera": {"translation_m": [0,0,0], "rotation_wxyz": [0.5,0.5,-0.5,0.5]}}"#;
        let d = parse(old).unwrap_err();
        assert_eq!(d.code, "lfoc::observe::camera");
        let help = d.help.as_deref().unwrap_or_default();
        assert!(
            help.contains("\"rotation_xyzw\": [0.5, -0.5, 0.5, 0.5]"),
            "{help}"
        );
        let none = r#"{"world_from_camera": {"translation_m": [0,0,0]}}"#;
        assert!(parse(none).unwrap_err().message.contains("rotation_xyzw"));
    }
}
