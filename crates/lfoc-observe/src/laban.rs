//! Labanotation of the demonstrating arm (lfo_theory.md §3.2, the LABAN convention).
//!
//! **Body frame.** With `v1 = shoulder_left − shoulder_right` and `v2 = spine − shoulder_right`,
//! forward is `x = v2 × v1` (the normal of the torso plane), left is `y = v1`, up is
//! `z = x × y`. The spine point is the Kinect's SPINE_NAVEL: the LABAN code uses the mid-spine
//! joint of the older Kinect, and only the torso *plane* matters, which the navel spans more
//! robustly than the chest joint just below the shoulders.
//!
//! **Cells.** A limb vector (upper arm: shoulder → elbow; forearm: elbow → wrist) in the body
//! frame goes into its cell by the shared LABAN rule, `lfoc_core::laban::classify`; a zero vector
//! reads as place low.

use lfoc_check::checked::{Laban, Laterality};
use lfoc_core::geometry::{Matrix3, Vec3};
use lfoc_core::laban::{classify, LabanDirection};

use super::recording::{joint, JOINT_COUNT};

/// The body frame's axes as the rows of `body_from_world` (a rotation), or `None` when the
/// shoulders and spine are degenerate (coincident or collinear).
pub fn body_from_world(
    shoulder_left: Vec3,
    shoulder_right: Vec3,
    spine: Vec3,
) -> Option<Matrix3<f64>> {
    let v1 = shoulder_left - shoulder_right;
    let v2 = spine - shoulder_right;
    let x = v2.cross(&v1);
    let (xn, yn) = (x.norm(), v1.norm());
    if xn < 1e-9 || yn < 1e-9 {
        return None;
    }
    let x = x / xn;
    let y = v1 / yn;
    let z = x.cross(&y);
    Some(Matrix3::from_rows(&[
        x.transpose(),
        y.transpose(),
        z.transpose(),
    ]))
}

/// The cell of a limb vector given in the body frame. A zero vector reads as place low.
pub fn cell(body_limb: Vec3) -> LabanDirection {
    classify(&body_limb).unwrap_or(LabanDirection::PlaceLow)
}

/// The joints of one arm side: (shoulder, elbow, wrist, hand).
pub fn arm_joints(side: Laterality) -> (usize, usize, usize, usize) {
    match side {
        Laterality::Right => (
            joint::SHOULDER_RIGHT,
            joint::ELBOW_RIGHT,
            joint::WRIST_RIGHT,
            joint::HAND_RIGHT,
        ),
        Laterality::Left => (
            joint::SHOULDER_LEFT,
            joint::ELBOW_LEFT,
            joint::WRIST_LEFT,
            joint::HAND_LEFT,
        ),
    }
}

/// The Labanotation of one arm in one (averaged) skeleton; `None` for a degenerate torso.
pub fn of_arm(joints: &[Vec3; JOINT_COUNT], side: Laterality) -> Option<Laban> {
    let frame = body_from_world(
        joints[joint::SHOULDER_LEFT],
        joints[joint::SHOULDER_RIGHT],
        joints[joint::SPINE_NAVEL],
    )?;
    let (shoulder, elbow, wrist, _) = arm_joints(side);
    Some(Laban {
        upper_arm: cell(frame * (joints[elbow] - joints[shoulder])),
        forearm: cell(frame * (joints[wrist] - joints[elbow])),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn body_frame_faces_forward() {
        // Shoulders along world y, spine below: forward is world +x.
        let f = body_from_world(
            Vec3::new(0.0, 0.2, 1.4),
            Vec3::new(0.0, -0.2, 1.4),
            Vec3::new(0.0, 0.0, 1.0),
        )
        .unwrap();
        assert!((f * Vec3::x() - Vec3::x()).norm() < 1e-12);
        assert!((f * Vec3::z() - Vec3::z()).norm() < 1e-12);
    }

    #[test]
    fn a_zero_limb_reads_as_place_low() {
        assert_eq!(cell(Vec3::zeros()), LabanDirection::PlaceLow);
    }
}
