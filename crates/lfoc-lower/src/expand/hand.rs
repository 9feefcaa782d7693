//! `HandSpec`: the little that expansion needs to know of a hand model. The models themselves
//! live in `stdlib/hands/<model>.toml` and are loaded elsewhere; whoever loads one builds this.

use lfoc_core::geometry::Vec3;

use lfoc_check::checked::GraspType;

/// Posture names of one hand model, per role, and one grasp-geometry number.
#[derive(Clone, Debug, PartialEq)]
pub struct HandSpec {
    /// Hand model name; must equal the program's `hand` declaration.
    pub model: String,
    /// The open preshape, before a grasp and after a release.
    pub open: String,
    /// Enveloping power grasp (passive force closure).
    pub power: String,
    /// Fingertip precision grasp (active force closure).
    pub precision: String,
    /// Hook / platform grasp (lazy closure).
    pub hook: String,
    /// How far past the face it meets the tool origin of a precision grasp lies (m): where the
    /// fingertips pinch. See `grasp_frame`.
    pub precision_depth: f64,
    /// The hand's collision shapes in the tool frame, as points swept by a radius (m): box
    /// corners, capsule ends, rim points of cylinders. Expansion keeps it above the support of
    /// what a side grasp holds (`grasp_frame::clearance_lift`); empty, nothing is kept.
    pub envelope: Vec<(Vec3, f64)>,
    /// Per grasp posture (by name): the same points over the closing from the open posture to
    /// it (`sweep`) and at it (`closed`). A grasp keeps the closing fingers above the support of
    /// what it holds (`grasp_frame::clearance_lift`); a posture without an entry uses
    /// `envelope` for both.
    pub sweeps: std::collections::BTreeMap<String, Sweep>,
}

/// Points of the hand (tool frame, m) with the radius (m) that sweeps each.
pub type Points = [(Vec3, f64)];

/// The hand's points (tool frame, with radii) while it closes to one posture, and at it.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Sweep {
    pub sweep: Vec<(Vec3, f64)>,
    pub closed: Vec<(Vec3, f64)>,
}

impl HandSpec {
    /// A hand whose postures are named `open`, `power`, `precision`, `hook`, with a 1.5 cm
    /// precision depth.
    pub fn with_standard_names(model: impl Into<String>) -> HandSpec {
        HandSpec {
            model: model.into(),
            open: "open".to_string(),
            power: "power".to_string(),
            precision: "precision".to_string(),
            hook: "hook".to_string(),
            precision_depth: 0.015,
            envelope: Vec::new(),
            sweeps: Default::default(),
        }
    }

    /// The posture the hand closes to for a grasp type (lfo_theory.md §5: passive → power,
    /// active → precision, lazy → hook).
    pub fn posture_for(&self, grasp_type: GraspType) -> &str {
        match grasp_type {
            GraspType::Passive => &self.power,
            GraspType::Active => &self.precision,
            GraspType::Lazy => &self.hook,
        }
    }

    /// The open hand's points, those the hand sweeps closing for `grasp_type`, and those of
    /// its closed posture.
    pub fn sweep_for(&self, grasp_type: GraspType) -> (&Points, &Points, &Points) {
        match self.sweeps.get(self.posture_for(grasp_type)) {
            Some(s) => (&self.envelope, &s.sweep, &s.closed),
            None => (&self.envelope, &self.envelope, &self.envelope),
        }
    }
}
