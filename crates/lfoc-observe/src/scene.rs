//! The scene of a demonstration, as an lfoc scene block (`scene.lfo`) or as an `lfoc.scene/1`
//! JSON document (`scene.json`, read into its scene block). Observation copies the
//! block into the program it writes, verbatim, and reads from it only what recognition and
//! parameter extraction need: every item's name and kind, its `at` position (an object's
//! centre), the `handle` position of drawers and doors (the point a hand grasps), a drawer's
//! remaining travel (`travel` minus `open`), plus the hand model of an optional
//! `hand LATERALITY MODEL;` line.
//!
//! The file is read by the front end's parser (`syntax::parse`), so observation understands a
//! scene exactly as `lfoc check` will: a scene the parser rejects is reported with the parser's
//! own diagnostics (spans into `scene.lfo`), and nothing is observed.

use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::Vec3;
use lfoc_core::span::Span;
use lfoc_syntax::library::Library;
use lfoc_syntax::{self as syntax, ast};

/// The hand model written when `scene.lfo` has no `hand` line.
pub const DEFAULT_HAND_MODEL: &str = "shadow_lite";

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ItemKind {
    Surface,
    Object,
    Fixture,
    Drawer,
    Door,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SceneItem {
    pub name: String,
    pub kind: ItemKind,
    /// The position after `at` (world, m), if the item has one (surfaces have none).
    pub position: Option<Vec3>,
    /// The `handle` position of a drawer or door (world, m).
    pub handle: Option<Vec3>,
    /// How much further a drawer can open (m): its `travel` minus its `open`.
    pub travel: Option<f64>,
    /// The height of the item's top (world z, m): a horizontal plane's offset, a solid's centre
    /// plus half its height. `None` for a plane that is not horizontal.
    pub top: Option<f64>,
    /// Half the solid's extent along z (m); `None` for a surface.
    pub half_height: Option<f64>,
    /// Half the solid's footprint along x and y (m, the circumscribed square of a yawed box);
    /// `None` for a surface (a plane has no edges).
    pub footprint: Option<(f64, f64)>,
}

impl SceneItem {
    /// Where a hand grasps the item: its handle if it has one, else its position.
    pub fn grasp_point(&self) -> Option<Vec3> {
        self.handle.or(self.position)
    }

    /// Whether a point's x, y lie over the item's top (always, for a plane).
    pub fn covers_xy(&self, p: Vec3) -> bool {
        match (self.footprint, self.position) {
            (Some((hx, hy)), Some(c)) => {
                (p.x - c.x).abs() <= hx + 1e-9 && (p.y - c.y).abs() <= hy + 1e-9
            }
            _ => true,
        }
    }

    /// Objects, drawers and doors can be grasped; surfaces and fixtures cannot.
    pub fn graspable(&self) -> bool {
        matches!(
            self.kind,
            ItemKind::Object | ItemKind::Drawer | ItemKind::Door
        )
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct SceneIndex {
    /// `scene.lfo` from its start through the `}` that closes the scene block.
    pub block_text: String,
    pub hand_model: String,
    pub items: Vec<SceneItem>,
}

impl SceneIndex {
    /// Parse `scene.lfo`, or `scene.json` (an `lfoc.scene/1` document, docs/scene.md, read
    /// into its scene block first; its diagnostics point into the JSON). Every parse error is
    /// returned (warnings are left to `lfoc check`).
    pub fn parse(text: &str) -> Result<SceneIndex, Vec<Diagnostic>> {
        if syntax::scene_json::looks_like_json(text) {
            let (_, lfo) = syntax::scene_json::SceneDoc::json_to_lfo(text)?;
            return SceneIndex::parse_lfo(&lfo);
        }
        SceneIndex::parse_lfo(text)
    }

    fn parse_lfo(text: &str) -> Result<SceneIndex, Vec<Diagnostic>> {
        let library = Library::standard();
        let (program, diagnostics) = syntax::parse(text, &library);
        let errors: Vec<Diagnostic> = diagnostics.into_iter().filter(|d| d.is_error()).collect();
        if !errors.is_empty() {
            return Err(errors);
        }
        let Some(scene) = program.scene else {
            return Err(vec![Diagnostic::error(
                "lfoc::observe::scene",
                "scene.lfo has no `scene { … }` block",
            )
            .with_label(Span::new(0, text.len().min(1)), "expected a scene block")
            .with_help(
                "write the demonstration's scene as in examples/place_on_plate.lfo",
            )]);
        };
        let items = scene.items.iter().map(item).collect();
        let hand_model = program
            .hand
            .map_or(DEFAULT_HAND_MODEL.to_owned(), |h| h.model.name);
        Ok(SceneIndex {
            block_text: text[..scene.span.end.min(text.len())].to_owned(),
            hand_model,
            items,
        })
    }

    pub fn item(&self, name: &str) -> Option<&SceneItem> {
        self.items.iter().find(|i| i.name == name)
    }

    pub fn names(&self) -> Vec<String> {
        self.items.iter().map(|i| i.name.clone()).collect()
    }
}

/// Half the footprint of a shape along x and y (m); a yawed shape by its circumscribed square.
fn footprint(shape: &ast::ShapeKind, yawed: bool) -> (f64, f64) {
    let (hx, hy) = match shape {
        ast::ShapeKind::Box { size } => (size[0].si() / 2.0, size[1].si() / 2.0),
        ast::ShapeKind::Cylinder { radius, .. } => (radius.si(), radius.si()),
        ast::ShapeKind::Superquadric { semi_axes, .. } => (semi_axes[0].si(), semi_axes[1].si()),
    };
    if yawed {
        let r = hx.hypot(hy);
        (r, r)
    } else {
        (hx, hy)
    }
}

fn item(i: &ast::SceneItem) -> SceneItem {
    let solid = |shape: &ast::Shape, at: &ast::Vector, yawed: bool| {
        let half = shape.kind.half_height();
        (
            Some(at.si().z + half),
            Some(half),
            Some(footprint(&shape.kind, yawed)),
        )
    };
    let (top, half_height, footprint) = match &i.kind {
        ast::SceneItemKind::Surface(s) => {
            let n = s.normal.world();
            let horizontal = n.z > 1.0 - 1e-9;
            (horizontal.then(|| s.offset.si()), None, None)
        }
        ast::SceneItemKind::Object(o) => solid(&o.shape, &o.at, o.yaw.is_some()),
        ast::SceneItemKind::Fixture(f) => solid(&f.shape, &f.at, f.yaw.is_some()),
        ast::SceneItemKind::Drawer(d) => solid(&d.shape, &d.at, false),
        ast::SceneItemKind::Door(d) => solid(&d.shape, &d.at, false),
    };
    let (kind, position, handle, travel) = match &i.kind {
        ast::SceneItemKind::Surface(_) => (ItemKind::Surface, None, None, None),
        ast::SceneItemKind::Object(o) => (ItemKind::Object, Some(o.at.si()), None, None),
        ast::SceneItemKind::Fixture(f) => (ItemKind::Fixture, Some(f.at.si()), None, None),
        ast::SceneItemKind::Drawer(d) => {
            let open = d.open.as_ref().map_or(0.0, ast::Quantity::si);
            (
                ItemKind::Drawer,
                Some(d.at.si()),
                Some(d.handle.si()),
                Some(d.travel.si() - open),
            )
        }
        ast::SceneItemKind::Door(d) => (ItemKind::Door, Some(d.at.si()), Some(d.handle.si()), None),
    };
    SceneItem {
        name: i.name.name.clone(),
        kind,
        position,
        handle,
        travel,
        top,
        half_height,
        footprint,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = "// demo\nscene {\n  table = surface plane +z 0 m;\n  // at (9, 9, 9)\n  box = object box(6 cm, 4 cm, 10 cm) at (0, -0.1, 0.05) on table;\n  drawer = drawer box(14 cm, 30 cm, 8 cm) at (8, 0, 4) cm rails -x travel 10 cm handle (0, 0, 0.05);\n}\nhand left parallel_gripper;\n";

    #[test]
    fn indexes_items_and_hand_model() {
        let s = SceneIndex::parse(SCENE).unwrap();
        assert_eq!(s.names(), ["table", "box", "drawer"]);
        assert_eq!(s.items[0].kind, ItemKind::Surface);
        assert_eq!(s.items[1].position, Some(Vec3::new(0.0, -0.1, 0.05)));
        let d = &s.items[2];
        assert!((d.position.unwrap() - Vec3::new(0.08, 0.0, 0.04)).norm() < 1e-12);
        assert_eq!(d.grasp_point(), Some(Vec3::new(0.0, 0.0, 0.05)));
        assert!((d.travel.unwrap() - 0.1).abs() < 1e-12);
        assert_eq!(s.items[1].travel, None);
        assert_eq!(s.hand_model, "parallel_gripper");
        assert!(s.block_text.ends_with('}'));
    }

    #[test]
    fn missing_block_is_reported() {
        let e = SceneIndex::parse("").unwrap_err();
        assert_eq!(e[0].code, "lfoc::observe::scene");
    }

    #[test]
    fn a_scene_the_parser_rejects_gives_its_diagnostics() {
        let e = SceneIndex::parse("scene {\n  box = object box(6 cm, 4 cm) at (0, 0, 0);\n}\n")
            .unwrap_err();
        assert!(!e.is_empty());
        assert!(
            e.iter().all(|d| d.is_error() && d.primary_span().is_some()),
            "{e:?}"
        );
    }

    #[test]
    fn an_open_drawer_has_less_travel_left() {
        let s = SceneIndex::parse(
            "scene {\n  d = drawer box(14 cm, 30 cm, 8 cm) at (0.08, 0, 0.04) rails -x travel 10 cm open 4 cm handle (0, 0, 0.05);\n}\n",
        )
        .unwrap();
        assert!((s.items[0].travel.unwrap() - 0.06).abs() < 1e-12);
    }
}
