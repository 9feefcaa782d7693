//! Checked programs for the expansion tests, built the way the checker would produce them: each
//! task's `before`/`after` states chain, and each effect is what the checker computes for it.

use std::collections::BTreeMap;

use lfoc::checked::{
    Articulated, ArticulatedId, FixtureJoint, GraspType, Grasped, Hand, Laban, Laterality, Object,
    ObjectId, Program, Scene, Shape, Support, Surface, SurfaceId, Task, TaskOrigin, Value,
    WorldState,
};
use lfoc::geometry::{pose, Pose, Quat, Unit, Vec3};
use lfoc::laban::{Azimuth, LabanDirection, Level};
use lfoc::span::Span;

pub const HAND: &str = "shadow_lite";

// ---------------------------------------------------------------------------------------------
// Building checked programs.

/// Builds a `checked::Program` task by task, applying each task's effect to the world state the
/// way the checker does, so that `before`/`after` chain.
pub struct Builder {
    program: Program,
    world: WorldState,
}

impl Builder {
    pub fn new(scene: Scene) -> Builder {
        let world = WorldState {
            objects: scene.objects.iter().map(|o| o.world_from_object).collect(),
            articulated: scene.articulated.iter().map(|a| a.state).collect(),
            held: None,
        };
        Builder {
            program: Program {
                scene,
                hand: Hand {
                    laterality: Laterality::Right,
                    model: HAND.to_string(),
                },
                tasks: Vec::new(),
            },
            world,
        }
    }

    pub fn task<K: Into<String>>(
        mut self,
        kind: &str,
        params: Vec<(K, Value)>,
        target: Option<Grasped>,
        effect: impl FnOnce(&mut WorldState),
    ) -> Builder {
        let before = self.world.clone();
        effect(&mut self.world);
        let index = self.program.tasks.len();
        self.program.tasks.push(Task {
            kind: kind.to_string(),
            spelling: kind.to_string(),
            params: params
                .into_iter()
                .map(|(k, v)| (k.into(), v))
                .collect::<BTreeMap<_, _>>(),
            target,
            laban: None,
            start: None,
            end: None,
            before,
            after: self.world.clone(),
            origin: TaskOrigin {
                index,
                span: Span::new(100 + 40 * index, 130 + 40 * index),
                line: 7 + index,
            },
        });
        self
    }

    pub fn build(self) -> Program {
        self.program
    }
}

pub fn dir(x: f64, y: f64, z: f64) -> Value {
    Value::Direction(Unit::new_normalize(Vec3::new(x, y, z)))
}

pub fn points(ps: &[[f64; 3]]) -> Value {
    Value::Points(ps.iter().map(|p| Vec3::new(p[0], p[1], p[2])).collect())
}

pub fn at(x: f64, y: f64, z: f64) -> Pose {
    pose(Vec3::new(x, y, z), Quat::identity())
}

pub fn set_position(w: &mut WorldState, id: usize, p: [f64; 3]) {
    w.objects[id].translation.vector = Vec3::new(p[0], p[1], p[2]);
}

pub fn hold(id: usize, grasp_type: GraspType) -> impl FnOnce(&mut WorldState) {
    move |w| w.held = Some((Grasped::Object(ObjectId(id)), grasp_type))
}

pub fn let_go(w: &mut WorldState) {
    w.held = None;
}

pub fn object(name: &str, shape: Shape, p: [f64; 3]) -> Object {
    Object {
        name: name.to_string(),
        shape,
        world_from_object: at(p[0], p[1], p[2]),
        support: Some(Support::Surface(SurfaceId(0))),
        upright: Unit::new_normalize(Vec3::z()),
    }
}

pub fn table() -> Surface {
    Surface {
        name: "table".to_string(),
        normal: Unit::new_normalize(Vec3::z()),
        offset: 0.0,
    }
}

pub const BOX: usize = 0;
pub const PLATE: usize = 1;

/// place_on_plate: grasp the box from above, pick it up 10 cm, bring it through two points,
/// place it on the plate, release upward.
pub fn place_on_plate() -> Program {
    let scene = Scene {
        surfaces: vec![table()],
        objects: vec![
            object(
                "box",
                Shape::Box {
                    size: Vec3::new(0.06, 0.04, 0.10),
                },
                [0.0, -0.10, 0.05],
            ),
            object(
                "plate",
                Shape::Cylinder {
                    radius: 0.10,
                    height: 0.015,
                },
                [0.05, 0.20, 0.0075],
            ),
        ],
        ..Scene::default()
    };
    let the_box = Some(Grasped::Object(ObjectId(BOX)));
    let mut program = Builder::new(scene)
        .task(
            "grasp",
            vec![
                ("object", Value::Object(Grasped::Object(ObjectId(BOX)))),
                ("grasp_type", Value::GraspType(GraspType::Passive)),
                ("approach", dir(0.0, 0.0, -1.0)),
            ],
            the_box,
            hold(BOX, GraspType::Passive),
        )
        .task(
            "ptg11",
            vec![
                ("direction", dir(0.0, 0.0, 1.0)),
                ("distance", Value::Length(0.10)),
            ],
            the_box,
            |w| set_position(w, BOX, [0.0, -0.10, 0.15]),
        )
        .task(
            "ptg12",
            vec![("points", points(&[[0.0, 0.05, 0.20], [0.05, 0.20, 0.18]]))],
            the_box,
            |w| set_position(w, BOX, [0.05, 0.20, 0.18]),
        )
        .task(
            "ptg13",
            vec![
                ("surface", Value::Object(Grasped::Object(ObjectId(PLATE)))),
                ("axis", dir(0.0, 0.0, 1.0)),
            ],
            the_box,
            // Plate top at 1.5 cm, box half height 5 cm.
            |w| set_position(w, BOX, [0.05, 0.20, 0.065]),
        )
        .task(
            "release",
            vec![("depart", dir(0.0, 0.0, 1.0))],
            the_box,
            let_go,
        )
        .build();
    program.tasks[2].spelling = "stg12".to_string();
    program.tasks[0].laban = Some(Laban {
        upper_arm: LabanDirection::Cell(Azimuth::Forward, Level::Low),
        forearm: LabanDirection::Cell(Azimuth::Forward, Level::Normal),
    });
    program.tasks[0].start = Some(Vec3::new(0.0, -0.3, 0.3));
    program
}

pub const CUP: usize = 0;

/// shelf: a cup on the upper board, grasped from the front (+x), lifted, carried around the
/// board's front edge in three stg12 steps, placed on the lower board, released backward.
pub fn shelf() -> Program {
    let board = |name: &str, top: f64| Surface {
        name: name.to_string(),
        normal: Unit::new_normalize(Vec3::z()),
        offset: top,
    };
    let scene = Scene {
        surfaces: vec![board("upper", 0.41), board("lower", 0.11)],
        objects: vec![object(
            "cup",
            Shape::Cylinder {
                radius: 0.04,
                height: 0.10,
            },
            [0.45, 0.0, 0.46],
        )],
        ..Scene::default()
    };
    let cup = Some(Grasped::Object(ObjectId(CUP)));
    let stg12 = |p: [f64; 3]| {
        move |b: Builder| {
            b.task("ptg12", vec![("points", points(&[p]))], cup, move |w| {
                set_position(w, CUP, p)
            })
        }
    };
    let b = Builder::new(scene)
        .task(
            "grasp",
            vec![
                ("object", Value::Object(Grasped::Object(ObjectId(CUP)))),
                ("grasp_type", Value::GraspType(GraspType::Passive)),
                ("approach", dir(1.0, 0.0, 0.0)),
            ],
            cup,
            hold(CUP, GraspType::Passive),
        )
        .task(
            "ptg11",
            vec![
                ("direction", dir(0.0, 0.0, 1.0)),
                ("distance", Value::Length(0.03)),
            ],
            cup,
            |w| set_position(w, CUP, [0.45, 0.0, 0.49]),
        );
    let b = stg12([0.25, 0.0, 0.49])(b);
    let b = stg12([0.25, 0.0, 0.19])(b);
    let b = stg12([0.45, 0.0, 0.19])(b);
    let mut program = b
        .task(
            "ptg13",
            vec![("surface", Value::Surface(SurfaceId(1)))],
            cup,
            |w| set_position(w, CUP, [0.45, 0.0, 0.16]),
        )
        .task(
            "release",
            vec![("depart", dir(-1.0, 0.0, 0.0))],
            cup,
            let_go,
        )
        .build();
    for t in &mut program.tasks {
        if t.kind == "ptg12" {
            t.spelling = "stg12".to_string();
        }
    }
    program
}

pub fn drawer_and_door() -> Scene {
    Scene {
        surfaces: vec![table()],
        objects: vec![object(
            "sponge",
            Shape::Box {
                size: Vec3::new(0.08, 0.05, 0.03),
            },
            [0.3, 0.0, 0.015],
        )],
        articulated: vec![
            Articulated {
                name: "drawer".to_string(),
                size: Vec3::new(0.4, 0.4, 0.15),
                world_from_body: at(0.8, 0.0, 0.5),
                joint: FixtureJoint::Prismatic {
                    axis: Unit::new_normalize(-Vec3::x()),
                    travel: 0.3,
                },
                state: 0.0,
                handle: Vec3::new(0.58, 0.0, 0.5),
            },
            Articulated {
                name: "door".to_string(),
                size: Vec3::new(0.02, 0.5, 0.8),
                world_from_body: at(0.8, 0.5, 0.9),
                joint: FixtureJoint::Revolute {
                    axis: Unit::new_normalize(Vec3::z()),
                    origin: Vec3::new(0.8, 0.75, 0.9),
                    lower: 0.0,
                    upper: 1.6,
                },
                state: 0.0,
                handle: Vec3::new(0.78, 0.3, 0.9),
            },
        ],
        ..Scene::default()
    }
}

pub fn handle(id: usize) -> Option<Grasped> {
    Some(Grasped::Handle(ArticulatedId(id)))
}

pub fn grasp_handle(b: Builder, id: usize) -> Builder {
    b.task(
        "grasp",
        vec![
            ("grasp_type", Value::GraspType(GraspType::Lazy)),
            ("approach", dir(1.0, 0.0, 0.0)),
        ],
        handle(id),
        move |w| w.held = Some((Grasped::Handle(ArticulatedId(id)), GraspType::Lazy)),
    )
}
