//! `import::scene`: the geometry the importers read from a scene (`--scene`): each item's
//! kind, centre, half extents and support, in the world frame, metres and radians. Boxes with
//! a yaw that is not a multiple of 90° are bounded by their circumscribed square.

use lfoc_core::geometry::Vec3;
use lfoc_syntax::ast::{self, SceneItemKind, ShapeKind};

#[derive(Clone, Debug, PartialEq)]
pub enum ItemKind {
    /// A support plane `{p : normal · p = offset}`.
    Surface {
        normal: Vec3,
        offset: f64,
    },
    Object,
    Fixture,
    Drawer {
        rails: Vec3,
        travel: f64,
        open: f64,
    },
    Door {
        hinge_axis: Vec3,
        hinge_at: Vec3,
        range: (f64, f64),
        open: f64,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    pub name: String,
    pub kind: ItemKind,
    /// World-frame centre (unused for surfaces).
    pub center: Vec3,
    /// Half extents along world x, y, z (zero for surfaces).
    pub half: Vec3,
    pub on: Option<String>,
}

impl Item {
    /// The z of the item's top face (a horizontal plane's height; `None` for a plane that is
    /// not horizontal).
    pub fn top(&self) -> Option<f64> {
        match &self.kind {
            ItemKind::Surface { normal, offset } => {
                (normal.z > 1.0 - 1e-9).then_some(*offset / normal.z)
            }
            _ => Some(self.center.z + self.half.z),
        }
    }

    pub fn bottom(&self) -> f64 {
        self.center.z - self.half.z
    }

    /// Whether the xy footprints of two solid items overlap.
    pub fn overlaps_xy(&self, other: &Item) -> bool {
        let d = self.center - other.center;
        d.x.abs() < self.half.x + other.half.x && d.y.abs() < self.half.y + other.half.y
    }

    pub fn is_solid(&self) -> bool {
        !matches!(self.kind, ItemKind::Surface { .. })
    }

    /// The normal of the face an object rests on when it stands on this item.
    pub fn support_normal(&self) -> Vec3 {
        match &self.kind {
            ItemKind::Surface { normal, .. } => normal.normalize(),
            _ => Vec3::z(),
        }
    }
}

/// The items of a scene, in scene order.
pub fn items(scene: &ast::Scene) -> Vec<Item> {
    scene.items.iter().map(item).collect()
}

fn item(it: &ast::SceneItem) -> Item {
    let name = it.name.name.clone();
    let solid = |shape: &ast::Shape, at: &ast::Vector, yaw: Option<&ast::Quantity>| {
        let mut half = half_extents(&shape.kind);
        let turned = yaw.is_some_and(|q| {
            let quarter = q.si() / std::f64::consts::FRAC_PI_2;
            (quarter - quarter.round()).abs() > 1e-9 || quarter.round() as i64 % 2 != 0
        });
        if turned {
            let r = half.x.hypot(half.y);
            half.x = r;
            half.y = r;
        }
        (at.si(), half)
    };
    match &it.kind {
        SceneItemKind::Surface(s) => Item {
            name,
            kind: ItemKind::Surface {
                normal: s.normal.world(),
                offset: s.offset.si(),
            },
            center: Vec3::zeros(),
            half: Vec3::zeros(),
            on: None,
        },
        SceneItemKind::Object(o) => {
            let (center, half) = solid(&o.shape, &o.at, o.yaw.as_ref());
            Item {
                name,
                kind: ItemKind::Object,
                center,
                half,
                on: o.on.as_ref().map(|i| i.name.clone()),
            }
        }
        SceneItemKind::Fixture(f) => {
            let (center, half) = solid(&f.shape, &f.at, f.yaw.as_ref());
            Item {
                name,
                kind: ItemKind::Fixture,
                center,
                half,
                on: f.on.as_ref().map(|i| i.name.clone()),
            }
        }
        SceneItemKind::Drawer(d) => {
            let (center, half) = solid(&d.shape, &d.at, None);
            Item {
                name,
                kind: ItemKind::Drawer {
                    rails: d.rails.world(),
                    travel: d.travel.si(),
                    open: d.open.as_ref().map_or(0.0, ast::Quantity::si),
                },
                center,
                half,
                on: None,
            }
        }
        SceneItemKind::Door(d) => {
            let (center, half) = solid(&d.shape, &d.at, None);
            Item {
                name,
                kind: ItemKind::Door {
                    hinge_axis: d.hinge_axis.world(),
                    hinge_at: d.hinge_at.si(),
                    range: (d.range_min.si(), d.range_max.si()),
                    open: d.open.as_ref().map_or(d.range_min.si(), ast::Quantity::si),
                },
                center,
                half,
                on: None,
            }
        }
    }
}

fn half_extents(shape: &ShapeKind) -> Vec3 {
    match shape {
        ShapeKind::Box { size } => Vec3::new(size[0].si(), size[1].si(), size[2].si()) / 2.0,
        ShapeKind::Cylinder { radius, height } => {
            Vec3::new(radius.si(), radius.si(), height.si() / 2.0)
        }
        ShapeKind::Superquadric { semi_axes, .. } => {
            Vec3::new(semi_axes[0].si(), semi_axes[1].si(), semi_axes[2].si())
        }
    }
}

/// The scene item a plan's name refers to: the item of that name, or, for `X_handle`, the
/// drawer or door `X` (ChatGPT plans grasp `<drawer_handle>`, lfoc grasps the drawer).
pub fn resolve<'a>(items: &'a [Item], name: &str) -> Option<&'a Item> {
    items.iter().find(|i| i.name == name).or_else(|| {
        let owner = name.strip_suffix("_handle")?;
        items.iter().find(|i| {
            i.name == owner && matches!(i.kind, ItemKind::Drawer { .. } | ItemKind::Door { .. })
        })
    })
}
