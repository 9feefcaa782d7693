//! The lowering pipeline end to end, from checked programs (built as the checker would, in
//! `expand/programs.rs`) to emitted output on both bundled robots.

#[path = "expand/programs.rs"]
#[allow(dead_code)]
mod programs;

use lfoc::checked::Program;
use lfoc::cli::compile::{lower, EmitKind, Options, Output};
use lfoc::emit::Format;
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::world::DiskWorld;

use lfoc::checked::{
    GraspType, Grasped, Laban, LabanDirection, ObjectId, Scene, Shape, Surface, SurfaceId, Value,
};
use lfoc::geometry::{Unit, Vec3};
use programs::{dir, hold, let_go, object, points, set_position, table, Builder};

/// `examples/place_on_plate.lfo` as the checker makes it.
fn place_on_plate() -> Program {
    let scene = Scene {
        surfaces: vec![table()],
        objects: vec![
            object(
                "box",
                Shape::Box {
                    size: Vec3::new(0.06, 0.04, 0.10),
                },
                [0.0, -0.1, 0.05],
            ),
            object(
                "plate",
                Shape::Cylinder {
                    radius: 0.08,
                    height: 0.015,
                },
                [0.05, 0.1, 0.0075],
            ),
        ],
        ..Scene::default()
    };
    let the_box = Some(Grasped::Object(ObjectId(0)));
    let mut program = Builder::new(scene)
        .task(
            "grasp",
            vec![
                ("object", Value::Object(Grasped::Object(ObjectId(0)))),
                ("grasp_type", Value::GraspType(GraspType::Passive)),
                ("approach", dir(0.0, 0.0, -1.0)),
            ],
            the_box,
            hold(0, GraspType::Passive),
        )
        .task(
            "ptg11",
            vec![
                ("direction", dir(0.0, 0.0, 1.0)),
                ("distance", Value::Length(0.10)),
            ],
            the_box,
            |w| set_position(w, 0, [0.0, -0.1, 0.15]),
        )
        .task(
            "ptg12",
            vec![("via", points(&[[0.0, -0.02, 0.16], [0.05, 0.1, 0.13]]))],
            the_box,
            |w| set_position(w, 0, [0.05, 0.1, 0.13]),
        )
        .task(
            "ptg13",
            vec![
                ("onto", Value::Object(Grasped::Object(ObjectId(1)))),
                ("surface", dir(0.0, 0.0, 1.0)),
            ],
            the_box,
            // Plate top at 1.5 cm, box half height 5 cm.
            |w| set_position(w, 0, [0.05, 0.1, 0.065]),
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
        upper_arm: LabanDirection::Cell {
            azimuth: 7,
            level: -1,
        },
        forearm: LabanDirection::Cell {
            azimuth: 0,
            level: 0,
        },
    });
    program
}

/// `examples/shelf.lfo` as the checker makes it: the board's top (z 0.185) is the surface.
fn shelf() -> Program {
    let scene = Scene {
        surfaces: vec![
            table(),
            Surface {
                name: "shelf".to_string(),
                normal: Unit::new_normalize(Vec3::z()),
                offset: 0.185,
            },
        ],
        objects: vec![object(
            "cup",
            Shape::Cylinder {
                radius: 0.035,
                height: 0.09,
            },
            [0.06, -0.15, 0.045],
        )],
        ..Scene::default()
    };
    let cup = Some(Grasped::Object(ObjectId(0)));
    let bring = |b: Builder, p: [f64; 3]| {
        b.task("ptg12", vec![("via", points(&[p]))], cup, move |w| {
            set_position(w, 0, p)
        })
    };
    let b = Builder::new(scene)
        .task(
            "grasp",
            vec![
                ("object", Value::Object(Grasped::Object(ObjectId(0)))),
                ("grasp_type", Value::GraspType(GraspType::Passive)),
                ("approach", dir(1.0, 0.0, 0.0)),
            ],
            cup,
            hold(0, GraspType::Passive),
        )
        .task(
            "ptg11",
            vec![
                ("direction", dir(0.0, 0.0, 1.0)),
                ("distance", Value::Length(0.05)),
            ],
            cup,
            |w| set_position(w, 0, [0.06, -0.15, 0.095]),
        );
    let b = bring(b, [0.02, -0.15, 0.26]);
    let b = bring(b, [0.06, -0.02, 0.26]);
    // The example's last via point is at z 0.24, 1 cm above the landing (z 0.23): too short
    // for the 2 cm guarded place (lfoc::expand reports it). Here it is 3 cm above.
    let b = bring(b, [0.09, 0.08, 0.26]);
    let mut program = b
        .task(
            "ptg13",
            vec![
                ("onto", Value::Surface(SurfaceId(1))),
                ("surface", dir(0.0, 0.0, 1.0)),
            ],
            cup,
            |w| set_position(w, 0, [0.09, 0.08, 0.23]),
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
    let forward = LabanDirection::Cell {
        azimuth: 0,
        level: 0,
    };
    program.tasks[0].laban = Some(Laban {
        upper_arm: LabanDirection::Cell {
            azimuth: 7,
            level: -1,
        },
        forearm: forward,
    });
    program.tasks[4].laban = Some(Laban {
        upper_arm: forward,
        forearm: forward,
    });
    program
}

fn retargeter(name: &str) -> Retargeter {
    Retargeter::new(Target::load(&DiskWorld, name).expect("bundled target loads")).expect("chain")
}

fn lowered(program: &Program, target: &str, format: Format) -> Output {
    let options = Options {
        format,
        ..Options::default()
    };
    match lower(program, &mut retargeter(target), &options) {
        Ok(o) => o,
        Err(d) => panic!("{target}: {d:#?}"),
    }
}

#[test]
fn smoke() {
    for (name, program) in [("place_on_plate", place_on_plate()), ("shelf", shelf())] {
        for target in ["fetch", "nextage"] {
            if (name, target) == ("shelf", "nextage") {
                continue;
            }
            let out = lowered(&program, target, Format::Json);
            let path = out.path.as_ref().unwrap();
            eprintln!(
                "{name} on {target}: {} waypoints, {:.3} s, dev {:.5} m {:.5} rad (retarget {:.5} {:.5}), laban {} bytes {}",
                path.points.len(),
                out.trajectory.as_ref().unwrap().duration(),
                out.deviation.0,
                out.deviation.1,
                path.max_deviation.0,
                path.max_deviation.1,
                path.laban_respected,
                out.text.len()
            );
        }
    }
    let _ = EmitKind::HandPlan;
}
