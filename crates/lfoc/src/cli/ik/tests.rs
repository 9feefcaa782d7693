use super::*;
use crate::geometry::{rpy, Unit};
use crate::robot::chain::{ChainJoint, JointKind};

/// A made-up 6-DOF arm (yaw, pitch, pitch, roll, pitch, roll) with 0.3 m links.
fn arm() -> Chain {
    let joint = |name: &str, xyz: [f64; 3], axis: [f64; 3], kind| ChainJoint {
        name: name.to_string(),
        kind,
        parent_from_origin: pose(Vec3::from(xyz), rpy(0.0, 0.0, 0.0)),
        axis: Unit::new_normalize(Vec3::from(axis)),
        lower: if kind == JointKind::Continuous {
            f64::NEG_INFINITY
        } else {
            -2.5
        },
        upper: if kind == JointKind::Continuous {
            f64::INFINITY
        } else {
            2.5
        },
        velocity: 1.0,
    };
    Chain {
        base_link: "base".into(),
        tip_link: "tool".into(),
        joints: vec![
            joint("j0", [0.0, 0.0, 0.2], [0.0, 0.0, 1.0], JointKind::Revolute),
            joint("j1", [0.0, 0.0, 0.1], [0.0, 1.0, 0.0], JointKind::Revolute),
            joint("j2", [0.3, 0.0, 0.0], [0.0, 1.0, 0.0], JointKind::Revolute),
            joint(
                "j3",
                [0.3, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                JointKind::Continuous,
            ),
            joint("j4", [0.1, 0.0, 0.0], [0.0, 1.0, 0.0], JointKind::Revolute),
            joint(
                "j5",
                [0.1, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                JointKind::Continuous,
            ),
        ],
        last_from_tip: pose(Vec3::new(0.05, 0.0, 0.0), rpy(0.0, 0.0, 0.0)),
    }
}

fn args(pose: Option<String>, seed: Vec<f64>) -> IkArgs {
    IkArgs {
        target: "arm".into(),
        pose,
        quat_order: QuatOrder::Xyzw,
        tip: None,
        seed,
        csv: None,
    }
}

/// `x,y,z,qx,qy,qz,qw`, the order of `--pose`.
fn pose_text(p: &Pose) -> String {
    let t = p.translation.vector;
    let q = p.rotation.quaternion();
    format!("{},{},{},{},{},{},{}", t.x, t.y, t.z, q.i, q.j, q.k, q.w)
}

const Q: [f64; 6] = [0.4, -0.3, 1.1, 0.7, -0.9, 0.2];

#[test]
fn a_pose_is_solved_and_printed() {
    let chain = arm();
    let target = chain.base_from_tip(&Q);
    let a = args(Some(pose_text(&target)), vec![]);
    let human = ik_on_chain(&chain, &a, None, Format::Human).unwrap();
    let q: Vec<f64> = human
        .stdout
        .lines()
        .map(|l| l.split_whitespace().nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(q.len(), 6);
    let reached = chain.base_from_tip(&q);
    assert!((reached.translation.vector - target.translation.vector).norm() < 1e-5);
    assert!(reached.rotation.angle_to(&target.rotation) < 1e-4);
    assert!(human.summary.starts_with("reached within"));

    let json = ik_on_chain(&chain, &a, None, Format::Json).unwrap();
    assert!(json.stdout.starts_with(r#"{"status": "ok", "q": {"j0": "#));
}

#[test]
fn a_csv_of_poses_gives_one_row_per_pose() {
    let chain = arm();
    // The CSV's columns are named, so they may come in any order: these rows are w last.
    let mut text = String::from("x,y,z,qx,qy,qz,qw\n");
    for k in 0..3 {
        let q: Vec<f64> = Q.iter().map(|v| v * (1.0 - 0.2 * k as f64)).collect();
        text.push_str(&pose_text(&chain.base_from_tip(&q)));
        text.push('\n');
    }
    let report = ik_on_chain(&chain, &args(None, vec![]), Some(&text), Format::Human).unwrap();
    let lines: Vec<&str> = report.stdout.lines().collect();
    assert_eq!(lines.len(), 4);
    assert!(lines[1..].iter().all(|l| l.contains(",ok,")), "{lines:?}");
    assert_eq!(report.summary, "the CSV file: 3 of 3 poses reached");

    let bad = "x,y,z,qw,qx,qy,qz\n0,0,inf,1,0,0,0\n";
    let err = ik_on_chain(&chain, &args(None, vec![]), Some(bad), Format::Human);
    assert_eq!(
        err,
        Err(IkFailure::Input(
            "the CSV file: line 2: column `z` is inf; every value must be finite".into()
        ))
    );
}

#[test]
fn bad_command_lines_and_unreachable_poses() {
    let chain = arm();
    let usage = |e: Result<IkReport, IkFailure>| match e {
        Err(IkFailure::Usage(m)) => m,
        other => panic!("expected a usage error, got {other:?}"),
    };
    let m = usage(ik_on_chain(
        &chain,
        &args(Some("1,2,3".into()), vec![]),
        None,
        Format::Human,
    ));
    assert!(m.contains("3 values, expected 7"), "{m}");
    let m = usage(ik_on_chain(
        &chain,
        &args(Some("0,0,nan,1,0,0,0".into()), vec![]),
        None,
        Format::Human,
    ));
    assert!(m.contains("z = `nan`"), "{m}");
    let m = usage(ik_on_chain(
        &chain,
        &args(Some("0,0,0,0,0,0,0".into()), vec![]),
        None,
        Format::Human,
    ));
    assert!(m.contains("norm 0.000000"), "{m}");
    let m = usage(ik_on_chain(
        &chain,
        &args(Some("0.3,0,0.3,0,0,0,1".into()), vec![0.0; 4]),
        None,
        Format::Human,
    ));
    assert!(
        m.contains("--seed has 4 values") && m.contains("6 joints"),
        "{m}"
    );
    let m = usage(ik_on_chain(
        &chain,
        &args(None, vec![]),
        None,
        Format::Human,
    ));
    assert!(m.contains("--pose") && m.contains("--csv"), "{m}");

    let far = args(Some("3,0,0,0,0,0,1".into()), vec![]);
    match ik_on_chain(&chain, &far, None, Format::Human) {
        Err(IkFailure::Input(m)) => assert!(m.contains("best attempt is"), "{m}"),
        other => panic!("expected an unreachable pose, got {other:?}"),
    }
}

#[test]
fn the_pose_is_w_last_unless_the_order_says_w_first() {
    let (s, c) = (0.3_f64.sin(), 0.3_f64.cos());
    let w_last = parse_pose(&format!("0.1,0.2,0.3,{s},0,0,{c}"), QuatOrder::Xyzw).unwrap();
    let w_first = parse_pose(&format!("0.1,0.2,0.3,{c},{s},0,0"), QuatOrder::Wxyz).unwrap();
    assert!(w_last.rotation.angle_to(&w_first.rotation) < 1e-12);
    assert!((w_last.rotation.angle() - 0.6).abs() < 1e-12);
    assert_eq!(w_last.rotation.axis().map(|a| a.x), Some(1.0));
    // The identity written w first is a half turn when read w last: the order matters.
    let half = parse_pose("0,0,0,1,0,0,0", QuatOrder::Xyzw).unwrap();
    assert!((half.rotation.angle() - std::f64::consts::PI).abs() < 1e-12);
    let m = parse_pose("0,0,0,2,0,0,0", QuatOrder::Xyzw).unwrap_err();
    assert!(
        m.contains("quaternion qx,qy,qz,qw has norm 2.000000"),
        "{m}"
    );
}

#[test]
fn json_strings_are_escaped() {
    assert_eq!(json_string("a\"b\\c\n"), r#""a\"b\\c\u000a""#);
}
