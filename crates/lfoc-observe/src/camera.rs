//! Reading `camera.json`: the pose of the depth camera in the world (marker) frame, found from
//! the AR marker before the demonstration. The Kinect's depth frame has x right, y down and z
//! along the optical axis; `world_from_camera` maps it to the world frame (z up).
//!
//! ```json
//! { "world_from_camera": { "translation_m": [x, y, z], "rotation_wxyz": [w, x, y, z] } }
//! ```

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
    rotation_wxyz: [f64; 4],
}

/// How far from 1 a quaternion's norm may be before it is an error rather than rounding.
const UNIT_TOLERANCE: f64 = 1e-3;

pub fn parse(text: &str) -> Result<Pose, Diagnostic> {
    let raw: RawCamera =
        serde_json::from_str(text).map_err(|e| super::error::json("camera transform", text, &e))?;
    let [w, x, y, z] = raw.world_from_camera.rotation_wxyz;
    let q = Quaternion::new(w, x, y, z);
    let norm = q.norm();
    if (norm - 1.0).abs() > UNIT_TOLERANCE {
        return Err(super::error::bad_value(
            "lfoc::observe::camera",
            format!(
                "the camera rotation [{w}, {x}, {y}, {z}] is not a unit quaternion (norm {norm:.6})"
            ),
            "write `rotation_wxyz` as a unit quaternion, w first".into(),
        ));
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
         \"rotation_wxyz\": [{:.9}, {:.9}, {:.9}, {:.9}]\n  }}\n}}\n",
        t.x, t.y, t.z, q.w, q.i, q.j, q.k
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
            r#"{"world_from_camera": {"translation_m": [0,0,0], "rotation_wxyz": [2,0,0,0]}}"#,
        )
        .unwrap_err();
        assert!(d.message.contains("norm 2.000000"), "{}", d.message);
    }
}
