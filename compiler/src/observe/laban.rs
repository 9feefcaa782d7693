//! Labanotation of the demonstrating arm (lfo_theory.md §3.2, the LABAN convention).
//!
//! **Body frame.** With `v1 = shoulder_left − shoulder_right` and `v2 = spine − shoulder_right`,
//! forward is `x = v2 × v1` (the normal of the torso plane), left is `y = v1`, up is
//! `z = x × y`. The spine point is the Kinect's SPINE_NAVEL: the LABAN code uses the mid-spine
//! joint of the older Kinect, and only the torso *plane* matters, which the navel spans more
//! robustly than the chest joint just below the shoulders.
//!
//! **Cells.** A limb vector (upper arm: shoulder → elbow; forearm: elbow → wrist) in the body
//! frame has zenith θ from +z and azimuth φ from +x toward +y (left positive). θ < 22.5° is
//! place high, θ ≥ 157.5° place low; otherwise the level is high / middle / low in 45° bands
//! centred on 45°, 90°, 135°, and the direction is the 45° sector (−22.5°, 22.5°] around
//! forward, counter-clockwise through left.

use crate::checked::{Laban, LabanDirection, Laterality};
use crate::geometry::{Matrix3, Vec3};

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
    let norm = body_limb.norm();
    if norm < 1e-12 {
        return LabanDirection::PlaceLow;
    }
    let theta = (body_limb.z / norm).clamp(-1.0, 1.0).acos().to_degrees();
    if theta < 22.5 {
        return LabanDirection::PlaceHigh;
    }
    if theta >= 157.5 {
        return LabanDirection::PlaceLow;
    }
    let level = if theta < 67.5 {
        1
    } else if theta < 112.5 {
        0
    } else {
        -1
    };
    let phi = body_limb.y.atan2(body_limb.x).to_degrees();
    let sector = ((phi - 22.5) / 45.0).ceil() as i32;
    LabanDirection::Cell {
        azimuth: sector.rem_euclid(8) as u8,
        level,
    }
}

/// The unit vector (body frame) at the centre of a cell.
pub fn cell_centre(direction: LabanDirection) -> Vec3 {
    match direction {
        LabanDirection::PlaceHigh => Vec3::z(),
        LabanDirection::PlaceLow => -Vec3::z(),
        LabanDirection::Cell { azimuth, level } => {
            let theta = (90.0 - 45.0 * f64::from(level)).to_radians();
            let phi = (45.0 * f64::from(azimuth)).to_radians();
            Vec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            )
        }
    }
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

/// The cell as the language writes it: `right forward low`, `place high`.
pub fn text(direction: LabanDirection) -> String {
    const AZIMUTH: [&str; 8] = [
        "forward",
        "left forward",
        "left",
        "left backward",
        "backward",
        "right backward",
        "right",
        "right forward",
    ];
    match direction {
        LabanDirection::PlaceHigh => "place high".into(),
        LabanDirection::PlaceLow => "place low".into(),
        LabanDirection::Cell { azimuth, level } => {
            let level = match level {
                1 => "high",
                0 => "middle",
                _ => "low",
            };
            format!("{} {level}", AZIMUTH[usize::from(azimuth % 8)])
        }
    }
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
    fn every_cell_centre_maps_to_its_cell() {
        let mut cells = vec![LabanDirection::PlaceHigh, LabanDirection::PlaceLow];
        for level in [-1, 0, 1] {
            for azimuth in 0..8 {
                cells.push(LabanDirection::Cell { azimuth, level });
            }
        }
        assert_eq!(cells.len(), 26);
        for c in cells {
            assert_eq!(cell(cell_centre(c)), c, "{}", text(c));
        }
    }

    #[test]
    fn bin_edges_follow_the_table() {
        let at = |theta: f64, phi: f64| {
            let (t, p) = (theta.to_radians(), phi.to_radians());
            cell(Vec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos()))
        };
        assert_eq!(at(22.4, 0.0), LabanDirection::PlaceHigh);
        assert_eq!(
            at(67.4, 22.4),
            LabanDirection::Cell {
                azimuth: 0,
                level: 1
            }
        );
        assert_eq!(
            at(67.6, 22.6),
            LabanDirection::Cell {
                azimuth: 1,
                level: 0
            }
        );
        assert_eq!(
            at(120.0, -100.0),
            LabanDirection::Cell {
                azimuth: 6,
                level: -1
            }
        );
        assert_eq!(
            at(90.0, 179.0),
            LabanDirection::Cell {
                azimuth: 4,
                level: 0
            }
        );
        assert_eq!(
            at(90.0, -170.0),
            LabanDirection::Cell {
                azimuth: 4,
                level: 0
            }
        );
        assert_eq!(at(157.6, 50.0), LabanDirection::PlaceLow);
    }
}
