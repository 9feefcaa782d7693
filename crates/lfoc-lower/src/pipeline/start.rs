//! Where the robot starts and where it ends: the start state a front end gives (`lfoc compile
//! --start q0,q1,…` or `--start-from` a ROS `sensor_msgs/JointState`), the target's `[home]`
//! otherwise, and `--end home|stay`. Checked against the target's chain here (its count, its
//! names, its limits); whether it collides is the transit stage's check.

use lfoc_core::diag::Diagnostic;
use lfoc_robot::target::Target;

/// The robot's start configuration as a front end was given it.
#[derive(Clone, Debug, PartialEq)]
pub enum StartState {
    /// One value per chain joint, in chain order (`--start`).
    Positions(Vec<f64>),
    /// Joint names and values (`--start-from`: a `sensor_msgs/JointState`'s `name` and
    /// `position`): every chain joint must be named; other names (fingers, head, wheels) are
    /// ignored, as a robot's `/joint_states` lists every joint it has.
    Named(Vec<(String, f64)>),
}

impl StartState {
    /// A ROS `sensor_msgs/JointState` as JSON (`--start-from FILE`): its `name` and `position`
    /// arrays, of equal length, finite numbers; other keys (`header`, `velocity`, `effort`) are
    /// ignored. A name given twice is an error.
    pub fn from_joint_state(text: &str, file: &str) -> Result<StartState, Diagnostic> {
        let bad = |message: String| {
            Diagnostic::error("lfoc::start::joint-state", format!("{file}: {message}")).with_help(
                "a sensor_msgs/JointState as JSON: {\"name\": [\"joint\", …], \"position\": \
                 [0.0, …]} (docs/output.md, \"Start state\")",
            )
        };
        let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
            bad(format!(
                "not valid JSON ({e}); JSON has no NaN or infinity, so every number must be finite"
            ))
        })?;
        let names = value
            .get("name")
            .and_then(|n| n.as_array())
            .ok_or_else(|| bad("missing \"name\": an array of joint names".to_string()))?;
        let positions = value
            .get("position")
            .and_then(|p| p.as_array())
            .ok_or_else(|| bad("missing \"position\": an array of numbers".to_string()))?;
        if names.len() != positions.len() {
            return Err(bad(format!(
                "\"name\" has {} entries but \"position\" has {}",
                names.len(),
                positions.len()
            )));
        }
        let mut pairs: Vec<(String, f64)> = Vec::with_capacity(names.len());
        for (k, (n, p)) in names.iter().zip(positions).enumerate() {
            let name = n
                .as_str()
                .ok_or_else(|| bad(format!("name[{k}] is not a string")))?;
            let v = p
                .as_f64()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(format!("position[{k}] ({name}) is not a finite number")))?;
            if pairs.iter().any(|(m, _)| m == name) {
                return Err(bad(format!("joint `{name}` is named twice")));
            }
            pairs.push((name.to_string(), v));
        }
        Ok(StartState::Named(pairs))
    }
}

/// Where the trajectory ends.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EndState {
    /// A planned transit back to the home configuration (the target's `[home]`, or the start
    /// state given when the target has none); the same as `Stay` when there is neither.
    #[default]
    Home,
    /// The trajectory ends where the last task leaves the arm.
    Stay,
}

/// The start configuration in chain order: `start` when given, else the target's `[home]`,
/// else `None` (the trajectory starts at the first pre-grasp). An error names the joint, its
/// value and its limits, or says how many values the chain needs.
pub fn start_configuration(
    target: &Target,
    start: Option<&StartState>,
) -> Result<Option<Vec<f64>>, Diagnostic> {
    let chain = &target.chain;
    let names = chain.joint_names();
    let q = match start {
        None => return Ok(target.home.clone()),
        Some(StartState::Positions(q)) => {
            if q.len() != chain.dof() {
                return Err(Diagnostic::error(
                    "lfoc::start::count",
                    format!(
                        "the start state has {} values, but {}'s chain has {} joints",
                        q.len(),
                        target.name,
                        chain.dof()
                    ),
                )
                .with_help(format!(
                    "give one value per chain joint, in this order: {}",
                    names.join(", ")
                )));
            }
            q.clone()
        }
        Some(StartState::Named(pairs)) => {
            let mut q = Vec::with_capacity(chain.dof());
            for name in &names {
                let Some(&(_, v)) = pairs.iter().find(|(n, _)| n == name) else {
                    return Err(Diagnostic::error(
                        "lfoc::start::missing-joint",
                        format!(
                            "the start state names no position for `{name}`, a joint of {}'s chain",
                            target.name
                        ),
                    )
                    .with_help(format!(
                        "a JointState for {} names every chain joint: {}",
                        target.name,
                        names.join(", ")
                    )));
                };
                q.push(v);
            }
            q
        }
    };
    for (j, (joint, &v)) in chain.joints.iter().zip(&q).enumerate() {
        let inside =
            v.is_finite() && (!joint.is_limited() || (v >= joint.lower && v <= joint.upper));
        if !inside {
            return Err(Diagnostic::error(
                "lfoc::start::limits",
                format!(
                    "the start state's {} (joint {j}) is {v}, outside its limits [{}, {}]",
                    joint.name, joint.lower, joint.upper
                ),
            )
            .with_help(format!(
                "give {} a value within [{}, {}] (rad, or m for a prismatic joint)",
                joint.name, joint.lower, joint.upper
            )));
        }
    }
    Ok(Some(q))
}

/// The two ends of the executed motion in chain order, resolved against the target: where the
/// trajectory starts (`None`: at the first pre-grasp) and where it ends (`None`: where the last
/// task leaves the arm).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Ends {
    pub start: Option<Vec<f64>>,
    pub end: Option<Vec<f64>>,
    /// True when the start came from the front end (`--start`), not the target's `[home]`.
    pub start_given: bool,
}

impl Ends {
    /// The ends `start` and `end` ask for on `target` (see [`start_configuration`], and
    /// [`EndState::Home`]: the target's `[home]`, else the start given).
    pub fn resolve(
        target: &Target,
        start: Option<&StartState>,
        end: EndState,
    ) -> Result<Ends, Diagnostic> {
        let first = start_configuration(target, start)?;
        let end = match end {
            EndState::Stay => None,
            EndState::Home => target.home.clone().or_else(|| first.clone()),
        };
        Ok(Ends {
            start: first,
            end,
            start_given: start.is_some(),
        })
    }

    /// The default ends: from the target's `[home]` back to it.
    pub fn home(target: &Target) -> Ends {
        Ends {
            start: target.home.clone(),
            end: target.home.clone(),
            start_given: false,
        }
    }
}
