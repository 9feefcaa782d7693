//! Benchmark of the contact-state math: time per call of `ContactSet::new`,
//! `translation_index` + `rotation_index`, and `contact_state` (both indices, translation split
//! computed once), for the contact sets the checker meets in every task; plus the LP-only
//! method for comparison.
//!
//! Run: `cargo run --release --example bench_contact`. Prints a Markdown table (µs per call,
//! the median of 7 runs of a fixed number of calls each).
//!
//! Wall-clock figures on a shared machine move with its load, so there is also a mode for a
//! load-independent count: `bench_contact repeat SET N` runs `ContactSet::new` +
//! `contact_state` N times on set number SET and prints nothing; under
//! `valgrind --tool=callgrind`, (Ir(N) − Ir(0)) / N is the instruction count per call.

use lfoc::contact::shapes::{
    against_plane, door_on_hinge, drawer_in_rails, peg_in_hole, resting_contacts, BoxShape,
    CylinderShape, Drawer, Hinge, Peg, Plane, Solid, Support,
};
use lfoc::contact::{
    contact_state, contact_state_with, rotation_index, translation_index, ConeMethod, Contact,
    ContactSet, SemanticConstraint,
};
use lfoc::geometry::{Unit, Vec3};
use std::hint::black_box;
use std::time::Instant;

fn cube(corner: Vec3) -> Solid {
    Solid::Box(BoxShape {
        size: Vec3::new(0.2, 0.2, 0.2),
        centre: corner + Vec3::new(0.1, 0.1, 0.1),
        yaw: 0.0,
    })
}

fn wall(normal: Vec3) -> Plane {
    Plane {
        point: Vec3::zeros(),
        normal: Unit::new_normalize(normal),
    }
}

fn sets() -> Vec<(&'static str, Vec<Contact>, Vec<SemanticConstraint>)> {
    let floor = Plane::horizontal(0.0);
    let table_box = Solid::Box(BoxShape {
        size: Vec3::new(0.06, 0.04, 0.10),
        centre: Vec3::new(0.0, -0.1, 0.05),
        yaw: 0.3,
    });
    let cup = Solid::Cylinder(CylinderShape {
        radius: 0.04,
        height: 0.1,
        centre: Vec3::new(0.2, 0.0, 0.05),
    });
    let c = cube(Vec3::zeros());
    let corner2: Vec<Contact> = [floor, wall(Vec3::x())]
        .iter()
        .flat_map(|p| against_plane(&c, p).unwrap())
        .collect();
    let corner3: Vec<Contact> = [floor, wall(Vec3::x()), wall(Vec3::y())]
        .iter()
        .flat_map(|p| against_plane(&c, p).unwrap())
        .collect();
    let drawer = |opening| Drawer {
        body: BoxShape {
            size: Vec3::new(0.4, 0.3, 0.12),
            centre: Vec3::new(0.5, 0.0, 0.6),
            yaw: 0.4,
        },
        travel: 0.3,
        opening,
    };
    let hinge = Hinge {
        origin: Vec3::new(1.0, 0.5, 0.3),
        axis: Vec3::z_axis(),
        pin_radius: 0.005,
        pin_length: 1.2,
    };
    let peg = Peg {
        mouth: Vec3::new(0.3, -0.2, 0.1),
        axis: -Vec3::z_axis(),
        radius: 0.01,
        hole_radius: 0.0102,
        depth: 0.04,
        bottomed: false,
    };
    let upright = vec![SemanticConstraint::KeepUpright { up: Vec3::z_axis() }];
    vec![
        ("free object (3d-s)", vec![], vec![]),
        ("carried upright (3d-s + semantic)", vec![], upright),
        (
            "box on table (3d-a, 4)",
            resting_contacts(&table_box, &Support::Plane(floor)).unwrap(),
            vec![],
        ),
        (
            "cup on table (3d-a, 12)",
            resting_contacts(&cup, &Support::Plane(floor)).unwrap(),
            vec![],
        ),
        ("floor-wall corner (3d-b, 8)", corner2, vec![]),
        ("room corner (3d-c, 12)", corner3, vec![]),
        ("peg in hole (1d-s, 8)", peg_in_hole(&peg).unwrap(), vec![]),
        (
            "drawer on rails (1d-s, 16)",
            drawer_in_rails(&drawer(0.1)).unwrap(),
            vec![],
        ),
        (
            "drawer shut (1d-a, 20)",
            drawer_in_rails(&drawer(0.0)).unwrap(),
            vec![],
        ),
        (
            "door on hinge (0d, 10)",
            door_on_hinge(&hinge).unwrap(),
            vec![],
        ),
    ]
}

/// Median over 7 runs of the mean time per call (µs) of `f` over `calls` calls.
fn time_us(calls: u32, mut f: impl FnMut()) -> f64 {
    let mut runs: Vec<f64> = (0..7)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..calls {
                f();
            }
            start.elapsed().as_secs_f64() * 1e6 / calls as f64
        })
        .collect();
    runs.sort_by(f64::total_cmp);
    runs[3]
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("repeat") {
        let (Some(set), Some(n)) = (args.get(1), args.get(2)) else {
            eprintln!("usage: bench_contact repeat SET N");
            std::process::exit(2);
        };
        let (Ok(set), Ok(n)) = (set.parse::<usize>(), n.parse::<u32>()) else {
            eprintln!("usage: bench_contact repeat SET N (numbers)");
            std::process::exit(2);
        };
        let all = sets();
        let Some((_, contacts, semantic)) = all.get(set) else {
            eprintln!("there are {} sets", all.len());
            std::process::exit(2);
        };
        for _ in 0..n {
            let set = ContactSet::with_semantic(black_box(contacts), semantic).unwrap();
            black_box(contact_state(&set).unwrap());
        }
        return;
    }
    println!("| contact set | class, rotation | new (µs) | translation + rotation index (µs) | contact_state (µs) | new + contact_state (µs) | LP only (µs) |");
    println!("|---|---|---:|---:|---:|---:|---:|");
    for (name, contacts, semantic) in sets() {
        let set = ContactSet::with_semantic(&contacts, &semantic).unwrap();
        let state = contact_state(&set).unwrap();
        assert_eq!(state, contact_state_with(&set, ConeMethod::Lp).unwrap());
        let new = time_us(20_000, || {
            black_box(ContactSet::with_semantic(black_box(&contacts), &semantic).unwrap());
        });
        let both = time_us(20_000, || {
            black_box(translation_index(black_box(&set)).unwrap());
            black_box(rotation_index(black_box(&set)).unwrap());
        });
        let once = time_us(20_000, || {
            black_box(contact_state(black_box(&set)).unwrap());
        });
        let total = time_us(20_000, || {
            let set = ContactSet::with_semantic(black_box(&contacts), &semantic).unwrap();
            black_box(contact_state(&set).unwrap());
        });
        let lp = time_us(20, || {
            black_box(contact_state_with(black_box(&set), ConeMethod::Lp).unwrap());
        });
        println!(
            "| {name} | {} {} | {new:.2} | {both:.2} | {once:.2} | {total:.2} | {lp:.0} |",
            state.class(),
            state.rotation
        );
    }
}
