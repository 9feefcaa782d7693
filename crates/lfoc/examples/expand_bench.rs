//! Benchmark of skill expansion: `cargo run --release -p lfoc --example expand_bench`.
//!
//! Builds checked programs of 5 tasks (the place-on-plate shape: grasp, ptg11, ptg12, ptg13,
//! release) and of 200 tasks (40 such cycles shuttling a box between two spots), then reports
//! the median wall time of loading the embedded skill library, of `expand`, and of printing the
//! plan, over many runs.

use std::collections::BTreeMap;
use std::time::Instant;

use lfoc::checked::{
    GraspType, Grasped, Hand, Laterality, Object, ObjectId, Program, Scene, Shape, Support,
    Surface, SurfaceId, Task, TaskOrigin, Value, WorldState,
};
use lfoc::expand::{expand, HandSpec, SkillLibrary};
use lfoc::geometry::{pose, Quat, Unit, Vec3};
use lfoc::span::Span;

fn program(cycles: usize) -> Program {
    let scene = Scene {
        surfaces: vec![Surface {
            name: "table".into(),
            normal: Unit::new_normalize(Vec3::z()),
            offset: 0.0,
        }],
        objects: vec![Object {
            name: "box".into(),
            shape: Shape::Box {
                size: Vec3::new(0.06, 0.04, 0.10),
            },
            world_from_object: pose(Vec3::new(0.0, -0.10, 0.05), Quat::identity()),
            support: Some(Support::Surface(SurfaceId(0))),
            upright: Unit::new_normalize(Vec3::z()),
        }],
        ..Scene::default()
    };
    let mut world = WorldState {
        objects: vec![scene.objects[0].world_from_object],
        articulated: vec![],
        held: None,
    };
    let the_box = Grasped::Object(ObjectId(0));
    let dir = |v: Vec3| Value::Direction(Unit::new_normalize(v));
    let mut tasks = Vec::new();
    let mut push = |kind: &str, params: Vec<(&str, Value)>, effect: &dyn Fn(&mut WorldState)| {
        let before = world.clone();
        effect(&mut world);
        let index = tasks.len();
        tasks.push(Task {
            kind: kind.into(),
            spelling: kind.into(),
            params: params
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect::<BTreeMap<_, _>>(),
            target: Some(the_box),
            laban: None,
            start: None,
            end: None,
            before,
            after: world.clone(),
            origin: TaskOrigin {
                index,
                span: Span::new(index * 20, index * 20 + 10),
                line: index + 1,
            },
        });
    };
    let spots = [Vec3::new(0.0, -0.10, 0.05), Vec3::new(0.05, 0.20, 0.05)];
    for c in 0..cycles {
        let (from, to) = (spots[c % 2], spots[(c + 1) % 2]);
        let lift = Vec3::new(0.0, 0.0, 0.10);
        let place = |p: Vec3| move |w: &mut WorldState| w.objects[0].translation.vector = p;
        push(
            "grasp",
            vec![
                ("grasp_type", Value::GraspType(GraspType::Passive)),
                ("approach", dir(-Vec3::z())),
            ],
            &|w| w.held = Some((the_box, GraspType::Passive)),
        );
        push(
            "ptg11",
            vec![
                ("direction", dir(Vec3::z())),
                ("distance", Value::Length(0.10)),
            ],
            &place(from + lift),
        );
        let mid = (from + to) / 2.0 + Vec3::new(0.0, 0.0, 0.15);
        push(
            "ptg12",
            vec![("points", Value::Points(vec![mid, to + lift]))],
            &place(to + lift),
        );
        push("ptg13", vec![], &place(to));
        push("release", vec![("depart", dir(Vec3::z()))], &|w| {
            w.held = None
        });
    }
    Program {
        scene,
        hand: Hand {
            laterality: Laterality::Right,
            model: "shadow_lite".into(),
        },
        tasks,
    }
}

/// Median of `runs` timings of `f`, in microseconds.
fn median_us(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[runs / 2]
}

fn main() {
    let hand = HandSpec::with_standard_names("shadow_lite");
    let load = median_us(2000, || {
        std::hint::black_box(SkillLibrary::standard().unwrap());
    });
    println!("load stdlib/skills.toml: median {load:.1} µs (2000 runs)");
    let skills = SkillLibrary::standard().unwrap();
    for cycles in [1, 40] {
        let program = program(cycles);
        let plan = expand(&program, &skills, &hand).unwrap();
        let runs = if cycles == 1 { 20000 } else { 2000 };
        let e = median_us(runs, || {
            std::hint::black_box(expand(&program, &skills, &hand).unwrap());
        });
        let p = median_us(runs, || {
            std::hint::black_box(plan.to_text());
        });
        println!(
            "{} tasks → {} segments: expand median {e:.1} µs, print median {p:.1} µs ({runs} runs)",
            program.tasks.len(),
            plan.segments.len()
        );
    }
}
