//! The synthetic recording's JSON: Kinect frames as the offline processor writes them, and the
//! transcript in the speech daemon's shape.

use lfoc_core::geometry::{Quat, Vec3};

use crate::recording::JOINT_COUNT;

pub(super) fn write_frame(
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

pub(super) fn transcript_json(utterances: &[(String, f64, f64)]) -> String {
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
