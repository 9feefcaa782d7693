//! Reading a primitive's arguments: constants, the task's parameters or the reference's
//! defaults, converted and checked.

use lfoc_check::checked::{GraspType, Grasped, SurfaceId, Value};
use lfoc_core::geometry::{is_finite3, Pose, Unit, Vec3};

use super::{HandState, Result, Step};
use crate::expand::error::ExpandErrorKind as Kind;
use crate::expand::skills::{Arg, GraspTypeName, ParamRef};

impl Step<'_> {
    pub(super) fn name(&self) -> &'static str {
        self.primitive.name()
    }

    pub(super) fn pose(&self, state: &HandState) -> Result<Pose> {
        state.pose.ok_or(Kind::NoHandPose {
            primitive: self.name(),
        })
    }

    pub(super) fn holding_error(&self, needs: &'static str, state: &HandState) -> Kind {
        Kind::Holding {
            primitive: self.name(),
            needs,
            holds: match state.holding.map(|h| h.what) {
                None => "nothing",
                Some(Grasped::Object(_)) => "an object",
                Some(Grasped::Handle(_)) => "a handle",
            },
        }
    }

    /// A constant, the task's parameter, or the reference's default, converted by `read`.
    pub(super) fn resolve<T, U>(
        &self,
        arg: &Arg<T>,
        expected: &'static str,
        constant: impl Fn(&T) -> U,
        read: impl Fn(&Value) -> Option<U>,
    ) -> Result<U> {
        let ParamRef { param, default } = match arg {
            Arg::Const(c) => return Ok(constant(c)),
            Arg::Param(p) => p,
        };
        match (self.task.params.get(param), default) {
            (Some(value), _) => read(value).ok_or_else(|| Kind::ParameterType {
                primitive: self.name(),
                param: param.clone(),
                expected,
                found: value_kind(value),
            }),
            (None, Some(d)) => Ok(constant(d)),
            (None, None) => Err(Kind::MissingParameter {
                primitive: self.name(),
                param: param.clone(),
            }),
        }
    }

    pub(super) fn direction(&self, arg: &Arg<[f64; 3]>, field: &'static str) -> Result<Unit<Vec3>> {
        let v = self.resolve(arg, "a direction", to_vec, |v| match v {
            Value::Direction(d) => Some(d.into_inner()),
            _ => None,
        })?;
        let norm = v.norm();
        if is_finite3(&v) && norm > 1e-9 {
            Ok(Unit::new_normalize(v))
        } else {
            Err(Kind::ZeroDirection {
                primitive: self.name(),
                field,
                norm,
            })
        }
    }

    pub(super) fn length(&self, arg: &Arg<f64>) -> Result<f64> {
        self.resolve(
            arg,
            "a length",
            |c| *c,
            |v| match v {
                Value::Length(x) => Some(*x),
                _ => None,
            },
        )
    }

    pub(super) fn angle(&self, arg: &Arg<f64>) -> Result<f64> {
        self.resolve(
            arg,
            "an angle",
            |c| *c,
            |v| match v {
                Value::Angle(x) => Some(*x),
                _ => None,
            },
        )
    }

    pub(super) fn position(&self, arg: &Arg<[f64; 3]>) -> Result<Vec3> {
        self.resolve(arg, "a position", to_vec, |v| match v {
            Value::Position(p) => Some(*p),
            _ => None,
        })
    }

    pub(super) fn points(&self, arg: &Arg<Vec<[f64; 3]>>) -> Result<Vec<Vec3>> {
        self.resolve(
            arg,
            "a list of points",
            |c| c.iter().map(to_vec).collect(),
            |v| match v {
                Value::Points(p) => Some(p.clone()),
                _ => None,
            },
        )
    }

    pub(super) fn grasp_type(&self, arg: &Arg<GraspTypeName>) -> Result<GraspType> {
        let constant = |c: &GraspTypeName| match c {
            GraspTypeName::Passive => GraspType::Passive,
            GraspTypeName::Active => GraspType::Active,
            GraspTypeName::Lazy => GraspType::Lazy,
        };
        self.resolve(arg, "a grasp type", constant, |v| match v {
            Value::GraspType(g) => Some(*g),
            _ => None,
        })
    }

    /// A surface has no constant form: it is always the task's parameter.
    pub(super) fn surface(&self, reference: &ParamRef<()>) -> Result<SurfaceId> {
        let param = &reference.param;
        match self.task.params.get(param) {
            Some(Value::Surface(s)) => Ok(*s),
            Some(other) => Err(Kind::ParameterType {
                primitive: self.name(),
                param: param.clone(),
                expected: "a surface",
                found: value_kind(other),
            }),
            None => Err(Kind::MissingParameter {
                primitive: self.name(),
                param: param.clone(),
            }),
        }
    }
}

pub(super) fn to_vec(c: &[f64; 3]) -> Vec3 {
    Vec3::new(c[0], c[1], c[2])
}

fn value_kind(value: &Value) -> &'static str {
    match value {
        Value::Object(_) => "an object",
        Value::Surface(_) => "a surface",
        Value::Fixture(_) => "a fixture",
        Value::Direction(_) => "a direction",
        Value::Length(_) => "a length",
        Value::Angle(_) => "an angle",
        Value::Scalar(_) => "a number",
        Value::Position(_) => "a position",
        Value::Points(_) => "a list of points",
        Value::GraspType(_) => "a grasp type",
        Value::Word(_) => "a word",
    }
}
