//! Scene estimates (`--scene FILE`): execution-time object poses that replace the
//! demonstration's in the parsed program before checking (docs/output.md, "Scene estimates").

use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::{Quat, Vec3};
use lfoc_syntax::ast;

/// Quaternions in a scene file must have a norm within this of 1.
const UNIT_TOLERANCE: f64 = 1e-6;
/// Tilt (rad) of an estimated object orientation from a pure yaw that a scene file may carry:
/// the language places objects by position and yaw, so a tilted estimate cannot be represented.
const MAX_TILT: f64 = 0.017_453_292_519_943_295;

/// Execution-time object poses by object name (world frame).
#[derive(Clone, Debug, PartialEq)]
pub struct SceneEstimates {
    /// Name → (position, orientation if given), in name order.
    pub objects: std::collections::BTreeMap<String, (Vec3, Option<Quat>)>,
    /// File name, for messages.
    pub file: String,
}

impl SceneEstimates {
    /// Parse and validate a scene file's text (finite numbers, unit quaternions).
    pub fn parse(text: &str, file: &str) -> Result<SceneEstimates, Diagnostic> {
        let bad = |message: String| {
            Diagnostic::error("lfoc::scene::invalid", format!("{file}: {message}"))
                .with_help("docs/output.md, \"Scene estimates\", shows the format")
        };
        let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
            bad(format!(
                "not valid JSON ({e}); JSON has no NaN or infinity, so every number must be finite"
            ))
        })?;
        match value.get("format").and_then(|f| f.as_str()) {
            Some("lfoc.scene/1") => {}
            Some(other) => {
                return Err(bad(format!(
                    "format is \"{other}\", expected \"lfoc.scene/1\""
                )))
            }
            None => return Err(bad("missing \"format\": \"lfoc.scene/1\"".to_string())),
        }
        let Some(objects) = value.get("objects").and_then(|o| o.as_object()) else {
            return Err(bad(
                "missing \"objects\": an object of name → pose".to_string()
            ));
        };
        let mut out = std::collections::BTreeMap::new();
        for (name, entry) in objects {
            let numbers = |key: &str, n: usize| -> Result<Option<Vec<f64>>, Diagnostic> {
                let Some(v) = entry.get(key) else {
                    return Ok(None);
                };
                let items = v.as_array().filter(|a| a.len() == n).ok_or_else(|| {
                    bad(format!(
                        "objects.{name}.{key} must be an array of {n} numbers"
                    ))
                })?;
                let mut values = Vec::with_capacity(n);
                for (i, item) in items.iter().enumerate() {
                    match item.as_f64() {
                        Some(x) if x.is_finite() => values.push(x),
                        _ => {
                            return Err(bad(format!(
                                "objects.{name}.{key}[{i}] is {item}, not a finite number"
                            )))
                        }
                    }
                }
                Ok(Some(values))
            };
            let position = numbers("position", 3)?
                .ok_or_else(|| bad(format!("objects.{name} has no \"position\": [x, y, z] (m)")))?;
            let orientation = match numbers("orientation", 4)? {
                None => None,
                Some(q) => {
                    let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
                    if (norm - 1.0).abs() > UNIT_TOLERANCE {
                        return Err(bad(format!(
                            "objects.{name}.orientation [x, y, z, w] has norm {norm:.6}, not a unit quaternion (within {UNIT_TOLERANCE:e})"
                        )));
                    }
                    Some(Quat::from_quaternion(nalgebra::Quaternion::new(
                        q[3], q[0], q[1], q[2],
                    )))
                }
            };
            out.insert(
                name.clone(),
                (
                    Vec3::new(position[0], position[1], position[2]),
                    orientation,
                ),
            );
        }
        Ok(SceneEstimates {
            objects: out,
            file: file.to_string(),
        })
    }

    /// Replace the poses of the named objects in a parsed program. Every name must be an object
    /// of the program's scene, and an orientation must be a turn about the world z axis (the
    /// language places objects by position and yaw).
    pub fn apply(&self, program: &mut ast::Program) -> Result<(), Diagnostic> {
        let Some(scene) = program.scene.as_mut() else {
            return Err(Diagnostic::error(
                "lfoc::scene::unknown-object",
                format!("{}: the program has no scene block to estimate", self.file),
            ));
        };
        for (name, (position, orientation)) in &self.objects {
            let known: Vec<String> = scene_objects(&program_names(&scene.items));
            let item = scene.items.iter_mut().find(|i| i.name.name == *name);
            let Some(item) = item else {
                return Err(Diagnostic::error(
                    "lfoc::scene::unknown-object",
                    format!("{}: the scene has no object `{name}`", self.file),
                )
                .with_help(format!("objects of the program: {}", known.join(", "))));
            };
            let ast::SceneItemKind::Object(object) = &mut item.kind else {
                return Err(Diagnostic::error(
                    "lfoc::scene::unknown-object",
                    format!("{}: `{name}` is not an object (only objects move between demonstration and execution)", self.file),
                )
                .with_label(item.name.span, "declared here"));
            };
            for (c, v) in object.at.components.iter_mut().zip(position.iter()) {
                c.value = *v;
            }
            object.at.unit = None;
            if let Some(q) = orientation {
                let up = q * Vec3::z();
                let tilt = up.z.clamp(-1.0, 1.0).acos();
                if tilt > MAX_TILT {
                    return Err(Diagnostic::error(
                        "lfoc::scene::tilted",
                        format!(
                            "{}: the estimate of `{name}` tilts it by {:.2}° from upright; objects are placed by position and yaw only",
                            self.file,
                            tilt.to_degrees()
                        ),
                    )
                    .with_label(item.name.span, "declared here"));
                }
                let forward = q * Vec3::x();
                let yaw = forward.y.atan2(forward.x);
                object.yaw = Some(ast::Quantity {
                    value: yaw,
                    unit: Some(ast::Unit::Rad),
                    span: object.at.span,
                });
            }
        }
        Ok(())
    }
}

fn program_names(items: &[ast::SceneItem]) -> Vec<(&str, bool)> {
    items
        .iter()
        .map(|i| {
            (
                i.name.name.as_str(),
                matches!(i.kind, ast::SceneItemKind::Object(_)),
            )
        })
        .collect()
}

fn scene_objects(names: &[(&str, bool)]) -> Vec<String> {
    names
        .iter()
        .filter(|(_, o)| *o)
        .map(|(n, _)| format!("`{n}`"))
        .collect()
}
