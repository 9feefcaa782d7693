//! The fixed vocabulary of motion primitives that skills are written in. Each primitive reads the
//! hand's state (where the tool is, its posture, what it holds), the task's parameters and the
//! checked world state, appends segments to the plan and updates the hand's state. Geometry only:
//! feasibility was settled by the checker.

use crate::plan::{
    rotation_about, CartesianMotion, GraspRolls, GuardedMotion, Holding, Motion, OrientationRule,
    Path, PostureChange, Segment, StopCondition,
};
use lfoc_check::checked::{FixtureJoint, GraspType, Grasped, Program, SurfaceId, Task};
use lfoc_core::geometry::{Pose, Translation3, Unit, Vec3};

use super::error::ExpandErrorKind as Kind;
use super::grasp_frame::{
    grasp_pose, grasp_rolls, lift_range, tilt, GraspTarget, HIGHER_HOLD, TILTS,
};
use super::hand::HandSpec;
use super::skills::{Arg, GraspTypeName, PostureName, Primitive, StopName};

mod args;
mod geometry;

pub(crate) use geometry::world_from_held;
use geometry::{handle_point, line, same_pose, translated};

type Result<T> = std::result::Result<T, Kind>;

/// Below this (m, rad) two poses or points are the same.
const SAME: f64 = 1e-12;

/// What the hand is doing between primitives.
#[derive(Clone, Debug)]
pub(crate) struct HandState {
    /// Where the tool is; `None` until the first primitive places the hand.
    pub pose: Option<Pose>,
    pub posture: String,
    pub holding: Option<Holding>,
    /// What the hand just let go of: the next motion starts touching it.
    pub released: Option<Grasped>,
    /// The grasps approached so far, with their equivalent rolls.
    pub grasps: Vec<GraspRolls>,
}

/// One primitive of one task's skill, with what it may read.
pub(crate) struct Step<'a> {
    pub program: &'a Program,
    pub task: &'a Task,
    pub hand: &'a HandSpec,
    pub primitive: &'a Primitive,
}

impl Step<'_> {
    /// Run the primitive: append its segments to `out` and update `state`.
    pub fn run(&self, state: &mut HandState, out: &mut Vec<Segment>) -> Result<()> {
        match self.primitive {
            Primitive::Approach {
                direction,
                back,
                grasp_type,
            } => self.approach(state, out, direction, back, grasp_type),
            Primitive::Translate {
                direction,
                distance,
            }
            | Primitive::Depart {
                direction,
                distance,
            } => {
                let start = self.pose(state)?;
                let offset =
                    self.direction(direction, "direction")?.into_inner() * self.length(distance)?;
                let end = translated(&start, &offset);
                self.emit(state, out, self.primitive.name(), line(start, end), None);
                Ok(())
            }
            Primitive::Through { via } => {
                let points = self.points(via)?;
                self.carry(state, out, "through", points)
            }
            Primitive::Wipe { on, via } => {
                let surface = self.surface(on)?;
                let points = self.points(via)?;
                self.wipe(state, out, surface, points)
            }
            Primitive::GuardedPlace {
                face,
                short,
                step,
                max_steps,
                stop,
            } => {
                let descent = -self.direction(face, "face")?;
                let short = self.length(short)?;
                let step = self.length(step)?;
                let stop = match stop {
                    StopName::Contact => StopCondition::Contact,
                };
                self.guarded_place(state, out, descent, short, step, *max_steps, stop)
            }
            Primitive::Posture { to } => self.posture(state, out, *to),
            Primitive::Slide {} => self.slide(state, out),
            Primitive::Rotate {
                axis,
                centre,
                angle,
            } => {
                let start = self.pose(state)?;
                let axis = self.direction(axis, "axis")?;
                let centre = self.position(centre)?;
                let angle = self.angle(angle)?;
                let end = rotation_about(&axis, &centre, angle) * start;
                let motion = Motion::Cartesian(CartesianMotion {
                    start,
                    end,
                    path: Path::Arc {
                        axis,
                        centre,
                        angle,
                    },
                    orientation: OrientationRule::Rigid,
                });
                self.emit(state, out, "rotate", motion, None);
                Ok(())
            }
        }
    }

    /// Transit to the pre-pose (unless the hand is already there or nowhere yet), then straight
    /// in to the grasp pose.
    fn approach(
        &self,
        state: &mut HandState,
        out: &mut Vec<Segment>,
        direction: &Arg<[f64; 3]>,
        back: &Arg<f64>,
        grasp_type: &Arg<GraspTypeName>,
    ) -> Result<()> {
        let target = self.task.target.ok_or(Kind::NoTarget {
            primitive: self.name(),
        })?;
        if state.holding.is_some() {
            return Err(self.holding_error("nothing", state));
        }
        let approach = self.direction(direction, "direction")?;
        let back = self.length(back)?;
        let grasp_type = self.grasp_type(grasp_type)?;
        let scene = &self.program.scene;
        let before = &self.task.before;
        let grasp_target = match target {
            Grasped::Object(id) => GraspTarget::Object {
                shape: &scene.objects[id.0].shape,
                world_from_object: &before.objects[id.0],
            },
            Grasped::Handle(id) => GraspTarget::Handle {
                point: handle_point(&scene.articulated[id.0], before.articulated[id.0]),
            },
        };
        let grasp = grasp_pose(
            &approach,
            grasp_target,
            grasp_type,
            self.hand.precision_depth,
        );
        let (all_angles, all_equivalent) = grasp_rolls(&approach, grasp_target);
        // What the program leaves free, per (tilt, roll), untilted first: a side grasp of an
        // object holds it high enough for the hand to clear its support, and a variant for
        // which no hold on the object clears is not offered (unless none clears: then the
        // untilted rolls stay, and the collision check names the contact).
        let (mut angles, mut lifts, mut tilts, mut equivalent) =
            (Vec::new(), Vec::new(), Vec::new(), 0);
        // The highest holds, offered after every lowest one (`grasp_frame::lift_range`).
        let mut higher = Vec::new();
        for &angle in &TILTS {
            let tilted = grasp * tilt(&grasp, angle);
            if angle != 0.0 && tilted == grasp {
                continue;
            }
            let raise = match target {
                Grasped::Object(id) => lift_range(
                    &tilted,
                    &all_angles,
                    self.hand.sweep_for(grasp_type),
                    &scene.objects[id.0].shape,
                    &before.objects[id.0],
                ),
                Grasped::Handle(_) => vec![Some((0.0, 0.0)); all_angles.len()],
            };
            for (k, (&a, range)) in all_angles.iter().zip(&raise).enumerate() {
                if let Some((lift, highest)) = *range {
                    angles.push(a);
                    lifts.push(lift);
                    tilts.push(angle);
                    equivalent += usize::from(angle == 0.0 && k < all_equivalent);
                    if highest > lift + HIGHER_HOLD {
                        higher.push((a, highest, angle));
                    }
                }
            }
        }
        for (a, lift, angle) in higher {
            angles.push(a);
            lifts.push(lift);
            tilts.push(angle);
        }
        if angles.is_empty() {
            (angles, lifts, tilts, equivalent) = (
                all_angles.clone(),
                vec![0.0; all_angles.len()],
                vec![0.0; all_angles.len()],
                all_equivalent,
            );
        }
        let pre = translated(&grasp, &(-approach.into_inner() * back));
        let mut transit = None;
        match state.pose {
            None => state.pose = Some(pre),
            Some(current) if !same_pose(&current, &pre) => {
                transit = Some(out.len());
                self.emit(state, out, "transit", line(current, pre), None);
            }
            Some(_) => {}
        }
        state.grasps.push(GraspRolls {
            origin: self.task.origin,
            first: out.len(),
            transit,
            angles,
            lifts,
            tilts,
            equivalent,
        });
        self.emit(state, out, "approach", line(pre, grasp), Some(target));
        Ok(())
    }

    /// Close on the task's target (`grasp`) or open (`open`); closing starts holding, opening
    /// ends it.
    fn posture(
        &self,
        state: &mut HandState,
        out: &mut Vec<Segment>,
        to: PostureName,
    ) -> Result<()> {
        let pose = self.pose(state)?;
        let (name, touching) = match to {
            PostureName::Grasp => {
                if state.holding.is_some() {
                    return Err(self.holding_error("nothing", state));
                }
                let (what, grasp_type): (Grasped, GraspType) =
                    self.task.after.held.ok_or_else(|| Kind::HeldMismatch {
                        expected: "nothing".to_string(),
                        found: "a grasp".to_string(),
                    })?;
                let world_from_object = world_from_held(self.program, what, &self.task.before);
                state.holding = None;
                let name = self.hand.posture_for(grasp_type).to_string();
                self.emit_posture(state, out, pose, name, Some(what));
                state.holding = Some(Holding {
                    what,
                    tool_from_object: pose.inverse() * world_from_object,
                });
                return Ok(());
            }
            PostureName::Open => {
                let touching = state.holding.take().map(|h| h.what);
                (self.hand.open.clone(), touching)
            }
        };
        self.emit_posture(state, out, pose, name, touching);
        state.released = touching;
        Ok(())
    }

    fn emit_posture(
        &self,
        state: &mut HandState,
        out: &mut Vec<Segment>,
        pose: Pose,
        to: String,
        touching: Option<Grasped>,
    ) {
        if state.posture == to {
            return;
        }
        let motion = Motion::Posture(PostureChange {
            from: std::mem::replace(&mut state.posture, to.clone()),
            to,
            world_from_tool: pose,
        });
        self.emit(state, out, "posture", motion, touching);
    }

    /// Carry the held object's origin through `points` (or, holding nothing, the tool origin),
    /// orientation kept.
    fn carry(
        &self,
        state: &mut HandState,
        out: &mut Vec<Segment>,
        step: &str,
        points: Vec<Vec3>,
    ) -> Result<()> {
        let start = self.pose(state)?;
        if points.is_empty() {
            return Err(Kind::NoViaPoints {
                primitive: self.name(),
            });
        }
        // With the orientation constant, the tool origin is the object origin plus a fixed
        // offset: world_from_tool = world_from_object * object_from_tool, so the tool origin is
        // p_object + R_object * t(object_from_tool) = p_object - R_tool * t(tool_from_object)
        // (R_object = R_tool * R(tool_from_object)). Rotating `object_from_tool`'s translation
        // by R_tool instead agrees only when the grasp's rotation leaves its translation fixed;
        // otherwise the object ends up to twice the grasp depth off (issue 15: every active and
        // lazy grasp of an object followed by stg12 was a state mismatch).
        let offset = match state.holding {
            Some(h) => -(start.rotation * h.tool_from_object.translation.vector),
            None => Vec3::zeros(),
        };
        let mut corners: Vec<Vec3> = Vec::new();
        for p in points {
            let tool = p + offset;
            let last = corners.last().unwrap_or(&start.translation.vector);
            if (tool - last).norm() > SAME {
                corners.push(tool);
            }
        }
        let end_position = corners.pop().unwrap_or(start.translation.vector);
        let end = Pose::from_parts(Translation3::from(end_position), start.rotation);
        let path = if corners.is_empty() {
            Path::Line
        } else {
            Path::Polyline { via: corners }
        };
        let motion = Motion::Cartesian(CartesianMotion {
            start,
            end,
            path,
            orientation: OrientationRule::Keep,
        });
        self.emit(state, out, step, motion, None);
        Ok(())
    }

    /// Through `points` projected onto the plane parallel to the surface through the held
    /// object's centre: the object slides on the surface without leaving or entering it.
    fn wipe(
        &self,
        state: &mut HandState,
        out: &mut Vec<Segment>,
        surface: SurfaceId,
        points: Vec<Vec3>,
    ) -> Result<()> {
        let start = self.pose(state)?;
        let holding = match state.holding {
            Some(
                h @ Holding {
                    what: Grasped::Object(_),
                    ..
                },
            ) => h,
            _ => return Err(self.holding_error("an object", state)),
        };
        let normal = self.program.scene.surfaces[surface.0].normal.into_inner();
        let centre = (start * holding.tool_from_object).translation.vector;
        let projected = points
            .into_iter()
            .map(|p| p - normal * normal.dot(&(p - centre)))
            .collect();
        self.carry(state, out, "wipe", projected)
    }

    /// Straight to `short` before the landing pose (`Task::after`), then the guarded descent.
    #[allow(clippy::too_many_arguments)]
    fn guarded_place(
        &self,
        state: &mut HandState,
        out: &mut Vec<Segment>,
        descent: Unit<Vec3>,
        short: f64,
        step: f64,
        max_steps: u32,
        stop: StopCondition,
    ) -> Result<()> {
        let start = self.pose(state)?;
        let holding = match state.holding {
            Some(
                h @ Holding {
                    what: Grasped::Object(_),
                    ..
                },
            ) => h,
            _ => return Err(self.holding_error("an object", state)),
        };
        let world_from_object = world_from_held(self.program, holding.what, &self.task.after);
        let landing = world_from_object * holding.tool_from_object.inverse();
        let d = descent.into_inner();
        let travel = d.dot(&(landing.translation.vector - start.translation.vector));
        if travel < short {
            return Err(Kind::GuardedTooShort {
                descent: travel,
                short,
            });
        }
        let count = ((short / step) - 1e-9).ceil().max(1.0) as usize;
        if count > max_steps as usize {
            return Err(Kind::TooManySteps {
                steps: count,
                step,
                max_steps,
            });
        }
        let above = translated(&landing, &(-d * short));
        self.emit(state, out, "place-short", line(start, above), None);
        let mut steps: Vec<Pose> = (1..count)
            .map(|k| translated(&above, &(d * (k as f64 * step))))
            .collect();
        steps.push(landing);
        let motion = Motion::Guarded(GuardedMotion {
            start: above,
            direction: descent,
            step,
            steps,
            max_steps,
            max_travel: max_steps as f64 * step,
            stop,
        });
        self.emit(state, out, "guarded", motion, None);
        Ok(())
    }

    /// Along the held drawer handle's rail, by the change of the fixture's state.
    fn slide(&self, state: &mut HandState, out: &mut Vec<Segment>) -> Result<()> {
        let start = self.pose(state)?;
        let (id, axis) = match state.holding.map(|h| h.what) {
            Some(Grasped::Handle(id)) => match self.program.scene.articulated[id.0].joint {
                FixtureJoint::Prismatic { axis, .. } => (id, axis),
                FixtureJoint::Revolute { .. } => {
                    return Err(self.holding_error("a drawer (prismatic) handle", state))
                }
            },
            _ => return Err(self.holding_error("a drawer (prismatic) handle", state)),
        };
        let change = self.task.after.articulated[id.0] - self.task.before.articulated[id.0];
        let end = translated(&start, &(axis.into_inner() * change));
        self.emit(state, out, "slide", line(start, end), None);
        Ok(())
    }

    // --- emitting -----------------------------------------------------------------------------

    fn emit(
        &self,
        state: &mut HandState,
        out: &mut Vec<Segment>,
        step: &str,
        motion: Motion,
        touching: Option<Grasped>,
    ) {
        let end = motion.end();
        out.push(Segment {
            origin: self.task.origin,
            task_kind: self.task.kind.clone(),
            step: step.to_string(),
            motion,
            rest_at_start: false,
            rest_at_end: false,
            holding: state.holding,
            touching: touching.or(state.released.take()),
        });
        state.pose = Some(end);
    }
}
