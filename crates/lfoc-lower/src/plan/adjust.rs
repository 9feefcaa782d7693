//! The plan adjusted for one robot: grasps rolled, raised and tilted (`HandPlan::adjusted`), and
//! the start and end transits added (`HandPlan::with_start`, `with_end`).

use lfoc_core::geometry::{Pose, Quat, Translation3, Vec3};

use super::{CartesianMotion, HandPlan, Motion, OrientationRule, Path, Segment};

impl HandPlan {
    /// The plan with grasp `g` turned by `rolls[g]` (rad) about its approach axis, as
    /// [`GraspRolls`] says; missing entries count as 0. `rolled(&[])` is the plan itself.
    pub fn rolled(&self, rolls: &[f64]) -> HandPlan {
        self.adjusted(rolls, &[], &[])
    }

    /// The plan with grasp `g` raised by `lifts[g]` (m, world +z at the grasp, along the object),
    /// tilted by `tilts[g]` (rad, `expand::grasp_frame::tilt`) and turned by `rolls[g]` (rad)
    /// about its approach axis; missing entries count as 0. The hand's poses from the grasp's
    /// pre-pose to the next grasp move with it (the via points of a polyline within the grasp
    /// too), and the held object's motion is unchanged (`tool_from_object` takes the inverse).
    pub fn adjusted(&self, rolls: &[f64], lifts: &[f64], tilts: &[f64]) -> HandPlan {
        self.adjusted_standing_off(rolls, lifts, tilts, &[])
    }

    /// [`HandPlan::adjusted`], with grasp `g` then backed off by `standoffs[g]` (m) along its
    /// (rolled and tilted) approach axis, toward the hand: where the open hand no longer sinks
    /// into what it grasps (`pipeline`'s standoff, issue 20 item 2).
    pub fn adjusted_standing_off(
        &self,
        rolls: &[f64],
        lifts: &[f64],
        tilts: &[f64],
        standoffs: &[f64],
    ) -> HandPlan {
        let mut plan = self.clone();
        if rolls
            .iter()
            .chain(lifts)
            .chain(tilts)
            .chain(standoffs)
            .all(|r| *r == 0.0)
        {
            return plan;
        }
        plan.applied_tilts = (0..self.grasps.len())
            .map(|g| tilts.get(g).copied().unwrap_or(0.0))
            .collect();
        plan.applied_rolls = (0..self.grasps.len())
            .map(|g| rolls.get(g).copied().unwrap_or(0.0))
            .collect();
        plan.applied_lifts = (0..self.grasps.len())
            .map(|g| lifts.get(g).copied().unwrap_or(0.0))
            .collect();
        if !standoffs.is_empty() {
            plan.applied_standoffs = (0..self.grasps.len())
                .map(|g| standoffs.get(g).copied().unwrap_or(0.0))
                .collect();
        }
        // Per grasp, the tool-frame motion `G = T(o) · Rz(roll)` every pose of the grasp takes:
        // `o` is the raise along world +z in the tool frame of the grasp pose (the end of its
        // approach), so it is the same point of the object for every pose that holds it.
        let adjust: Vec<Pose> = self
            .grasps
            .iter()
            .enumerate()
            .map(|(g, grasp)| {
                let lift = lifts.get(g).copied().unwrap_or(0.0);
                let roll = rolls.get(g).copied().unwrap_or(0.0);
                let tilt = tilts.get(g).copied().unwrap_or(0.0);
                let at = self.segments[grasp.first].motion.end();
                let standoff = standoffs.get(g).copied().unwrap_or(0.0);
                let rotation = crate::expand::grasp_frame::tilt(&at, tilt)
                    * Quat::from_axis_angle(&Vec3::z_axis(), roll);
                let offset = at.rotation.inverse() * Vec3::new(0.0, 0.0, lift)
                    - rotation * Vec3::new(0.0, 0.0, standoff);
                Pose::from_parts(Translation3::from(offset), rotation)
            })
            .collect();
        let roll_of = |g: usize| g;
        // The grasp whose adjustment each segment's start and end take (`None`: before the first).
        let n = plan.segments.len();
        let mut at: Vec<(Option<usize>, Option<usize>)> = vec![(None, None); n];
        for (g, grasp) in self.grasps.iter().enumerate() {
            let end = self
                .grasps
                .get(g + 1)
                .map_or(n, |next| next.transit.unwrap_or(next.first));
            for slot in at.iter_mut().take(end).skip(grasp.first) {
                *slot = (Some(roll_of(g)), Some(roll_of(g)));
            }
            if let Some(t) = grasp.transit {
                let before = g.checked_sub(1);
                at[t] = (before, Some(roll_of(g)));
            }
        }
        let turn = |pose: &Pose, g: Option<usize>| match g {
            Some(g) if adjust[g] != Pose::identity() => pose * adjust[g],
            _ => *pose,
        };
        for (seg, &(g0, g1)) in plan.segments.iter_mut().zip(&at) {
            match &mut seg.motion {
                Motion::Cartesian(m) => {
                    // A polyline's via points are tool origins on the way: within one grasp they
                    // move as the poses there do (a wipe's path, raised with its grasp).
                    if let (Path::Polyline { via }, Some(g), true) = (&m.path, g0, g0 == g1) {
                        let corners = m.corners();
                        let total = m.length();
                        let mut along = 0.0;
                        let moved: Vec<Vec3> = corners
                            .windows(2)
                            .take(via.len())
                            .map(|w| {
                                along += (w[1] - w[0]).norm();
                                let s = if total > 0.0 { along / total } else { 0.0 };
                                turn(&m.pose_at(s), Some(g)).translation.vector
                            })
                            .collect();
                        m.path = Path::Polyline { via: moved };
                    }
                    m.start = turn(&m.start, g0);
                    m.end = turn(&m.end, g1);
                    let rotation =
                        |g: Option<usize>| g.map_or(Quat::identity(), |g| adjust[g].rotation);
                    if m.orientation == OrientationRule::Keep && rotation(g0) != rotation(g1) {
                        m.orientation = OrientationRule::Slerp;
                    }
                }
                Motion::Posture(p) => p.world_from_tool = turn(&p.world_from_tool, g0),
                Motion::Guarded(g) => {
                    g.start = turn(&g.start, g0);
                    for step in &mut g.steps {
                        *step = turn(step, g0);
                    }
                }
            }
            if let Some(h) = &mut seg.holding {
                if let Some(g) = g0 {
                    h.tool_from_object = adjust[g].inverse() * h.tool_from_object;
                }
            }
        }
        if let Some(first) = plan.segments.first() {
            plan.initial_pose = first.motion.start();
        }
        plan
    }

    /// The plan a robot standing at tool pose `home` (world) executes: a first segment, step
    /// `start` of the first task, from `home` to the plan's initial pose, at rest at both ends,
    /// holding and touching nothing; every other segment keeps its order one index later.
    /// Its Cartesian line is nominal: the pipeline lowers the start transit in joint space.
    pub fn with_start(&self, home: Pose) -> HandPlan {
        let mut plan = self.clone();
        let Some(first) = self.segments.first() else {
            return plan;
        };
        plan.segments.insert(
            0,
            Segment {
                origin: first.origin,
                task_kind: first.task_kind.clone(),
                step: START_STEP.to_string(),
                motion: Motion::Cartesian(CartesianMotion {
                    start: home,
                    end: self.initial_pose,
                    path: Path::Line,
                    orientation: OrientationRule::Slerp,
                }),
                rest_at_start: true,
                rest_at_end: true,
                holding: None,
                touching: None,
            },
        );
        plan.segments[1].rest_at_start = true;
        for g in &mut plan.grasps {
            g.first += 1;
            g.transit = g.transit.map(|t| t + 1);
        }
        plan.initial_pose = home;
        plan
    }

    /// The plan that ends at tool pose `home` (world): a last segment, step `end` of the last
    /// task, from the plan's last pose to `home`, at rest at both ends, holding what the last
    /// segment holds (a program that ends holding carries it home) and touching nothing. Its
    /// Cartesian line is nominal: the pipeline lowers the end transit in joint space.
    pub fn with_end(&self, home: Pose) -> HandPlan {
        let mut plan = self.clone();
        let Some(last) = self.segments.last() else {
            return plan;
        };
        plan.segments.push(Segment {
            origin: last.origin,
            task_kind: last.task_kind.clone(),
            step: END_STEP.to_string(),
            motion: Motion::Cartesian(CartesianMotion {
                start: last.motion.end(),
                end: home,
                path: Path::Line,
                orientation: OrientationRule::Slerp,
            }),
            rest_at_start: true,
            rest_at_end: true,
            holding: last.holding,
            touching: None,
        });
        let n = plan.segments.len();
        plan.segments[n - 2].rest_at_end = true;
        plan
    }

    /// The segments no task fixes the path of: the start transit (`with_start`), the transit
    /// into each grasp and the end transit (`with_end`), in order.
    pub fn transit_segments(&self) -> Vec<usize> {
        let mut out: Vec<usize> = self.grasps.iter().filter_map(|g| g.transit).collect();
        if self.segments.first().is_some_and(|s| s.step == START_STEP) {
            out.insert(0, 0);
        }
        if self.segments.len() > 1 && self.segments.last().is_some_and(|s| s.step == END_STEP) {
            out.push(self.segments.len() - 1);
        }
        out
    }
}

/// The step name of the start transit (`HandPlan::with_start`).
pub const START_STEP: &str = "start";
/// The step name of the end transit (`HandPlan::with_end`).
pub const END_STEP: &str = "end";
