//! The plan adjusted for one robot: grasps rolled, raised and tilted (`HandPlan::adjusted`).

use lfoc_core::geometry::{Pose, Quat, Translation3, Vec3};

use super::{HandPlan, Motion, OrientationRule, Path};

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
}
