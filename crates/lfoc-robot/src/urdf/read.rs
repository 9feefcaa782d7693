//! The conversion of `urdf_rs`'s parsed elements into our own types, checking each number.

use std::path::Path;

use super::{Joint, JointType, Limit, Link, SearchPath, UrdfError};
use crate::{Collision, Shape};
use lfoc_core::geometry::{self, Pose, Unit, Vec3};
use lfoc_core::world::World;

pub(super) struct Ctx<'a> {
    pub(super) file: &'a Path,
    pub(super) world: &'a dyn World,
    pub(super) search: &'a SearchPath,
}

impl Ctx<'_> {
    fn finite(&self, element: &str, what: &str, values: &[f64]) -> Result<(), UrdfError> {
        match values.iter().find(|v| !v.is_finite()) {
            Some(&value) => Err(UrdfError::NonFinite {
                file: self.file.to_owned(),
                element: element.to_owned(),
                what: what.to_owned(),
                value,
            }),
            None => Ok(()),
        }
    }

    fn positive(&self, element: &str, what: &str, values: &[f64]) -> Result<(), UrdfError> {
        self.finite(element, what, values)?;
        match values.iter().find(|v| **v <= 0.0) {
            Some(&value) => Err(UrdfError::NonPositive {
                file: self.file.to_owned(),
                element: element.to_owned(),
                what: what.to_owned(),
                value,
            }),
            None => Ok(()),
        }
    }

    fn origin(&self, element: &str, origin: &urdf_rs::Pose) -> Result<Pose, UrdfError> {
        self.finite(element, "<origin xyz>", &origin.xyz.0)?;
        self.finite(element, "<origin rpy>", &origin.rpy.0)?;
        let [x, y, z] = origin.xyz.0;
        let [r, p, yaw] = origin.rpy.0;
        Ok(geometry::pose(Vec3::new(x, y, z), geometry::rpy(r, p, yaw)))
    }

    pub(super) fn link(&self, link: &urdf_rs::Link) -> Result<Link, UrdfError> {
        let mut collisions = Vec::with_capacity(link.collision.len());
        for (i, c) in link.collision.iter().enumerate() {
            let element = format!("link \"{}\" <collision> {}", link.name, i + 1);
            let body_from_shape = self.origin(&element, &c.origin)?;
            let capsule_hint = c.name.as_deref() == Some("capsule");
            let shape = match &c.geometry {
                urdf_rs::Geometry::Box { size } => {
                    self.positive(&element, "<box size>", &size.0)?;
                    Shape::Box { size: size.0 }
                }
                urdf_rs::Geometry::Cylinder { radius, length } => {
                    self.positive(&element, "<cylinder radius length>", &[*radius, *length])?;
                    if capsule_hint {
                        Shape::Capsule {
                            radius: *radius,
                            length: *length,
                        }
                    } else {
                        Shape::Cylinder {
                            radius: *radius,
                            length: *length,
                        }
                    }
                }
                urdf_rs::Geometry::Capsule { radius, length } => {
                    self.positive(&element, "<capsule radius length>", &[*radius, *length])?;
                    Shape::Capsule {
                        radius: *radius,
                        length: *length,
                    }
                }
                urdf_rs::Geometry::Sphere { radius } => {
                    self.positive(&element, "<sphere radius>", &[*radius])?;
                    Shape::Sphere { radius: *radius }
                }
                urdf_rs::Geometry::Mesh { filename, scale } => {
                    let scale = scale.as_ref().map(|s| s.0).unwrap_or([1.0; 3]);
                    self.finite(&element, "<mesh scale>", &scale)?;
                    Shape::Mesh {
                        uri: filename.clone(),
                        path: crate::package::resolve(self.world, self.search, self.file, filename)
                            .path,
                        scale,
                    }
                }
            };
            collisions.push(Collision {
                body_from_shape,
                shape,
            });
        }
        Ok(Link {
            name: link.name.clone(),
            collisions,
        })
    }

    pub(super) fn joint(&self, joint: &urdf_rs::Joint) -> Result<Joint, UrdfError> {
        let element = format!("joint \"{}\"", joint.name);
        let kind = match joint.joint_type {
            urdf_rs::JointType::Fixed => JointType::Fixed,
            urdf_rs::JointType::Revolute => JointType::Revolute,
            urdf_rs::JointType::Continuous => JointType::Continuous,
            urdf_rs::JointType::Prismatic => JointType::Prismatic,
            urdf_rs::JointType::Floating => JointType::Floating,
            urdf_rs::JointType::Planar => JointType::Planar,
            urdf_rs::JointType::Spherical => JointType::Spherical,
        };
        let parent_from_joint = self.origin(&element, &joint.origin)?;
        self.finite(&element, "<axis xyz>", &joint.axis.xyz.0)?;
        let [ax, ay, az] = joint.axis.xyz.0;
        let axis = Vec3::new(ax, ay, az);
        let axis = if kind == JointType::Fixed {
            Unit::try_new(axis, 1e-12).unwrap_or_else(Vec3::x_axis)
        } else {
            Unit::try_new(axis, 1e-12).ok_or_else(|| UrdfError::ZeroAxis {
                file: self.file.to_owned(),
                joint: joint.name.clone(),
            })?
        };
        let l = &joint.limit;
        self.finite(
            &element,
            "<limit lower upper effort velocity>",
            &[l.lower, l.upper, l.effort, l.velocity],
        )?;
        // urdf-rs fills an absent <limit> with zeros; a present one must carry a velocity.
        let absent = l.lower == 0.0 && l.upper == 0.0 && l.effort == 0.0 && l.velocity == 0.0;
        let limit = (!absent).then_some(Limit {
            lower: l.lower,
            upper: l.upper,
            velocity: l.velocity,
            effort: l.effort,
        });
        Ok(Joint {
            name: joint.name.clone(),
            kind,
            parent: joint.parent.link.clone(),
            child: joint.child.link.clone(),
            parent_from_joint,
            axis,
            limit,
            mimic: joint.mimic.as_ref().map(|m| m.joint.clone()),
        })
    }
}
