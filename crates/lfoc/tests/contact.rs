//! The contact-state math against concrete contact sets: every translation class, rotation
//! indices, feasibility queries, gravity, semantic constraints, shapes and degenerate input.
//! The class cases are a table (data); each asserts the class, its (m, d, c) and, where it is
//! known from first principles, the rotation index.

use lfoc::contact::shapes::{
    against_plane, between_guides, door_on_hinge, drawer_in_rails, peg_in_hole, resting_contacts,
    support_gap, BoxShape, CylinderShape, Drawer, Hinge, Peg, Plane, Solid, Support,
    SUPPORT_GAP_WARNING_M,
};
use lfoc::contact::{
    contact_state, contact_state_with, rotation_index, translation_index, ConeMethod, Contact,
    ContactError, ContactSet, ContactState, Effect, RowSource, SemanticConstraint,
    TranslationClass, Twist,
};
use lfoc::geometry::{Unit, Vec3};

fn v(x: f64, y: f64, z: f64) -> Vec3 {
    Vec3::new(x, y, z)
}

fn plane(point: Vec3, normal: Vec3) -> Plane {
    Plane {
        point,
        normal: Unit::new_normalize(normal),
    }
}

/// A 20 cm cube whose lower-left-back corner is at `corner`.
fn cube_at(corner: Vec3) -> Solid {
    Solid::Box(BoxShape {
        size: v(0.2, 0.2, 0.2),
        centre: corner + v(0.1, 0.1, 0.1),
        yaw: 0.0,
    })
}

fn box_on_table() -> Vec<Contact> {
    let cube = Solid::Box(BoxShape {
        size: v(0.06, 0.04, 0.10),
        centre: v(0.0, -0.10, 0.05),
        yaw: 0.3,
    });
    resting_contacts(&cube, &Support::Plane(Plane::horizontal(0.0))).unwrap()
}

fn floor_wall_corner() -> Vec<Contact> {
    let cube = cube_at(v(0.0, 0.5, 0.0));
    let mut c = against_plane(&cube, &Plane::horizontal(0.0)).unwrap();
    c.extend(against_plane(&cube, &plane(v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0))).unwrap());
    c
}

fn room_corner() -> Vec<Contact> {
    let cube = cube_at(v(0.0, 0.0, 0.0));
    let mut c = floor_wall_corner_of(&cube);
    c.extend(against_plane(&cube, &plane(v(0.0, 0.0, 0.0), v(0.0, 1.0, 0.0))).unwrap());
    c
}

fn floor_wall_corner_of(cube: &Solid) -> Vec<Contact> {
    let mut c = against_plane(cube, &Plane::horizontal(0.0)).unwrap();
    c.extend(against_plane(cube, &plane(v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0))).unwrap());
    c
}

/// A plate 1 cm thick (in y) between guides at y = ±5 mm, held up by the hand.
fn plate_between_guides() -> Vec<Contact> {
    let plate = Solid::Box(BoxShape {
        size: v(0.2, 0.01, 0.2),
        centre: v(0.0, 0.0, 0.5),
        yaw: 0.0,
    });
    let a = plane(v(0.0, -0.005, 0.0), v(0.0, 1.0, 0.0));
    let b = plane(v(0.0, 0.005, 0.0), v(0.0, -1.0, 0.0));
    between_guides(&plate, &a, &b).unwrap()
}

/// A part 2 cm wide in a 2 cm slot along x, resting on the slot floor.
fn slot_part() -> (Solid, Vec<Contact>) {
    let part = Solid::Box(BoxShape {
        size: v(0.1, 0.02, 0.05),
        centre: v(0.0, 0.0, 0.025),
        yaw: 0.0,
    });
    let mut c = between_guides(
        &part,
        &plane(v(0.0, -0.01, 0.0), v(0.0, 1.0, 0.0)),
        &plane(v(0.0, 0.01, 0.0), v(0.0, -1.0, 0.0)),
    )
    .unwrap();
    c.extend(against_plane(&part, &Plane::horizontal(0.0)).unwrap());
    (part, c)
}

fn slot() -> Vec<Contact> {
    slot_part().1
}

fn slot_corner() -> Vec<Contact> {
    let (part, mut c) = slot_part();
    c.extend(against_plane(&part, &plane(v(-0.05, 0.0, 0.0), v(1.0, 0.0, 0.0))).unwrap());
    c
}

fn drawer(opening: f64) -> Drawer {
    Drawer {
        body: BoxShape {
            size: v(0.4, 0.3, 0.12),
            centre: v(0.5, 0.0, 0.6),
            yaw: 0.4,
        },
        travel: 0.3,
        opening,
    }
}

fn drawer_on_rails() -> Vec<Contact> {
    drawer_in_rails(&drawer(0.1)).unwrap()
}

fn drawer_shut() -> Vec<Contact> {
    drawer_in_rails(&drawer(0.0)).unwrap()
}

/// A part pressed into a 90° V-groove (along y) by a clamp from above, between end walls.
fn wedged_part() -> Vec<Contact> {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    vec![
        Contact::new(v(-0.02, -0.03, 0.02), v(s, 0.0, s)),
        Contact::new(v(-0.02, 0.03, 0.02), v(s, 0.0, s)),
        Contact::new(v(0.02, -0.03, 0.02), v(-s, 0.0, s)),
        Contact::new(v(0.02, 0.03, 0.02), v(-s, 0.0, s)),
        Contact::new(v(0.0, 0.0, 0.06), v(0.0, 0.0, -1.0)),
        Contact::new(v(0.0, -0.04, 0.03), v(0.0, 1.0, 0.0)),
        Contact::new(v(0.0, 0.04, 0.03), v(0.0, -1.0, 0.0)),
    ]
}

fn free_object() -> Vec<Contact> {
    Vec::new()
}

fn hinge() -> Hinge {
    Hinge {
        origin: v(1.0, 0.5, 0.3),
        axis: Vec3::z_axis(),
        pin_radius: 0.005,
        pin_length: 1.2,
    }
}

fn peg(bottomed: bool) -> Peg {
    Peg {
        mouth: v(0.3, -0.2, 0.1),
        axis: Unit::new_normalize(v(0.0, 0.0, -1.0)),
        radius: 0.01,
        hole_radius: 0.0102,
        depth: 0.04,
        bottomed,
    }
}

struct Case {
    name: &'static str,
    contacts: fn() -> Vec<Contact>,
    class: &'static str,
    index: (u8, u8, u8),
    rotation: Option<(u8, u8, u8)>,
}

const CASES: &[Case] = &[
    Case {
        name: "free object",
        contacts: free_object,
        class: "3d-s",
        index: (3, 0, 0),
        rotation: Some((3, 0, 0)),
    },
    Case {
        name: "box on table",
        contacts: box_on_table,
        class: "3d-a",
        index: (2, 1, 0),
        rotation: Some((1, 2, 0)),
    },
    Case {
        name: "box in a floor-wall corner",
        contacts: floor_wall_corner,
        class: "3d-b",
        index: (1, 2, 0),
        rotation: None,
    },
    Case {
        name: "box in a room corner",
        contacts: room_corner,
        class: "3d-c",
        index: (0, 3, 0),
        rotation: Some((0, 3, 0)),
    },
    Case {
        name: "plate between two guides",
        contacts: plate_between_guides,
        class: "2d-s",
        index: (2, 0, 1),
        rotation: None,
    },
    Case {
        name: "part in a slot",
        contacts: slot,
        class: "2d-a",
        index: (1, 1, 1),
        rotation: None,
    },
    Case {
        name: "part in a slot corner",
        contacts: slot_corner,
        class: "2d-b",
        index: (0, 2, 1),
        rotation: None,
    },
    Case {
        name: "drawer on rails",
        contacts: drawer_on_rails,
        class: "1d-s",
        index: (1, 0, 2),
        rotation: Some((0, 0, 3)),
    },
    Case {
        name: "drawer shut",
        contacts: drawer_shut,
        class: "1d-a",
        index: (0, 1, 2),
        rotation: Some((0, 0, 3)),
    },
    Case {
        name: "wedged part",
        contacts: wedged_part,
        class: "0d",
        index: (0, 0, 3),
        rotation: None,
    },
    Case {
        name: "peg in a hole",
        contacts: || peg_in_hole(&peg(false)).unwrap(),
        class: "1d-s",
        index: (1, 0, 2),
        rotation: Some((1, 0, 2)),
    },
    Case {
        name: "peg bottomed in its hole",
        contacts: || peg_in_hole(&peg(true)).unwrap(),
        class: "1d-a",
        index: (0, 1, 2),
        rotation: Some((1, 0, 2)),
    },
    Case {
        name: "door on a hinge",
        contacts: || door_on_hinge(&hinge()).unwrap(),
        class: "0d",
        index: (0, 0, 3),
        rotation: Some((1, 0, 2)),
    },
    Case {
        name: "drawer fully out",
        contacts: || drawer_in_rails(&drawer(0.3)).unwrap(),
        class: "1d-a",
        index: (0, 1, 2),
        rotation: Some((0, 0, 3)),
    },
];

fn state(contacts: &[Contact]) -> ContactState {
    contact_state(&ContactSet::new(contacts).unwrap()).unwrap()
}

#[test]
fn every_translation_class_from_concrete_contacts() {
    let mut seen = std::collections::BTreeSet::new();
    for case in CASES {
        let set = ContactSet::new(&(case.contacts)()).unwrap();
        let t = translation_index(&set).unwrap();
        assert_eq!((t.m, t.d, t.c), case.index, "{}", case.name);
        assert_eq!(t.class().to_string(), case.class, "{}", case.name);
        assert_eq!(case.class.parse::<TranslationClass>().unwrap(), t.class());
        seen.insert(t.class());
        if let Some(expected) = case.rotation {
            let r = rotation_index(&set).unwrap();
            assert_eq!((r.r_m, r.r_d, r.r_c), expected, "{}: rotation", case.name);
        }
    }
    assert_eq!(seen.len(), 10, "all ten classes are exercised");
}

#[test]
fn the_lp_and_the_active_set_agree_on_every_case() {
    for case in CASES {
        let set = ContactSet::new(&(case.contacts)()).unwrap();
        let exact = contact_state_with(&set, ConeMethod::ActiveSet).unwrap();
        let lp = contact_state_with(&set, ConeMethod::Lp).unwrap();
        assert_eq!(exact, lp, "{}", case.name);
    }
}

#[test]
fn the_lp_and_the_active_set_agree_on_generated_sets() {
    // A deterministic generator (LCG) of contact sets mixing random normals with opposed
    // pairs, so both implicit and non-implicit rows occur.
    let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let mut classes = std::collections::BTreeSet::new();
    for _ in 0..150 {
        let k = 1 + ((next() + 1.0) * 3.0) as usize;
        let mut contacts = Vec::new();
        for _ in 0..k {
            let p = v(next(), next(), next()) * 0.2;
            let n = v(next(), next(), next());
            contacts.push(Contact::new(p, n));
            if next() > 0.3 {
                contacts.push(Contact::new(p + n * 0.05, -n));
            }
        }
        let set = ContactSet::new(&contacts).unwrap();
        let exact = contact_state_with(&set, ConeMethod::ActiveSet).unwrap();
        let lp = contact_state_with(&set, ConeMethod::Lp).unwrap();
        assert_eq!(exact, lp, "{contacts:?}");
        classes.insert(exact.class());
    }
    assert!(
        classes.len() >= 5,
        "the generator covers several classes: {classes:?}"
    );
}

#[test]
#[allow(clippy::disallowed_methods)] // a comparison test reads the shared reference directly
fn the_class_table_matches_the_reference() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/reference/lfo_theory.md"
    );
    let Ok(text) = std::fs::read_to_string(path) else {
        eprintln!("skipped: {path} is not available");
        return;
    };
    let mut checked = 0;
    for line in text.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if cells.len() < 5 {
            continue;
        }
        let Ok(class) = cells[1].parse::<TranslationClass>() else {
            continue;
        };
        let numbers: Vec<u8> = cells[2..5].iter().filter_map(|c| c.parse().ok()).collect();
        if numbers.len() != 3 {
            continue;
        }
        let index = class.index();
        assert_eq!(
            (index.m, index.d, index.c),
            (numbers[0], numbers[1], numbers[2]),
            "{class}"
        );
        checked += 1;
    }
    assert_eq!(checked, 10);
}

#[test]
fn picking_up_is_feasible_and_detaches_pushing_down_names_the_contacts() {
    let set = ContactSet::new(&box_on_table()).unwrap();
    let up = v(0.0, 0.0, 0.1);
    assert!(set.is_feasible(&up) && set.detaches(&up) && !set.keeps(&up));
    let report = set.translation_report(&up).unwrap();
    assert_eq!(report.rows.len(), 4);
    assert!(report
        .rows
        .iter()
        .all(|r| r.effect == Effect::Breaks && (r.rate - 0.1).abs() < 1e-12));

    let into = v(0.1, 0.0, -0.98);
    assert!(!set.is_feasible(&into) && !set.detaches(&into));
    let report = set.translation_report(&into).unwrap();
    let violated: Vec<_> = report.with_effect(Effect::Violates).collect();
    assert_eq!(violated.len(), 4);
    let worst = report.worst_violation().unwrap();
    assert_eq!(worst.source, RowSource::Contact(0));
    assert!((worst.rate + 0.98).abs() < 1e-12);
    let normal = set.contacts()[0].normal;
    assert!((normal.z - 1.0).abs() < 1e-12);
    // The help line: the projection (sideways) keeps the contacts, so the suggestion is up.
    let suggestion = set.nearest_detaching(&into).unwrap();
    assert!((suggestion.into_inner() - Vec3::z()).norm() < 1e-9);
    assert_eq!(
        set.nearest_detaching_axis(&into).unwrap().into_inner(),
        Vec3::z()
    );

    let slide = v(0.05, 0.02, 0.0);
    assert!(set.is_feasible(&slide) && set.keeps(&slide) && !set.detaches(&slide));
}

#[test]
fn a_push_into_the_wall_of_a_corner_names_only_the_wall() {
    let set = ContactSet::new(&floor_wall_corner()).unwrap();
    let report = set.translation_report(&v(-0.1, 0.0, 0.1)).unwrap();
    let violated: Vec<_> = report
        .with_effect(Effect::Violates)
        .map(|r| r.source)
        .collect();
    let broken: Vec<_> = report
        .with_effect(Effect::Breaks)
        .map(|r| r.source)
        .collect();
    assert_eq!(violated, (4..8).map(RowSource::Contact).collect::<Vec<_>>());
    assert_eq!(broken, (0..4).map(RowSource::Contact).collect::<Vec<_>>());
    // The nearest allowed motion is straight up, off the floor and along the wall.
    let near = set.nearest_detaching(&v(-0.1, 0.0, 0.1)).unwrap();
    assert!((near.into_inner() - Vec3::z()).norm() < 1e-9);
    assert!(set.is_feasible(&v(0.1, 0.3, 0.1)));
    // Sliding along the corner keeps both contacts; the suggestion lifts both, off the diagonal.
    let lift = set.nearest_detaching(&v(0.0, 1.0, 0.0)).unwrap();
    assert!(
        (lift.into_inner() - v(1.0, 0.0, 1.0).normalize()).norm() < 1e-9,
        "{lift:?}"
    );
}

#[test]
fn no_detaching_suggestion_where_nothing_detaches() {
    for contacts in [plate_between_guides(), drawer_on_rails(), wedged_part()] {
        let set = ContactSet::new(&contacts).unwrap();
        assert_eq!(set.nearest_detaching(&v(0.0, 0.0, 1.0)), None);
    }
}

#[test]
fn maintaining_subspaces() {
    let table = ContactSet::new(&box_on_table()).unwrap();
    let basis = table.maintaining_translations();
    assert_eq!(basis.len(), 2);
    assert!(basis.iter().all(|b| b.z.abs() < 1e-9));

    let rails = ContactSet::new(&drawer_on_rails()).unwrap();
    let basis = rails.maintaining_translations();
    assert_eq!(basis.len(), 1);
    let axis = v(0.4_f64.cos(), 0.4_f64.sin(), 0.0);
    assert!((basis[0].dot(&axis).abs() - 1.0).abs() < 1e-9);

    let door = ContactSet::new(&door_on_hinge(&hinge()).unwrap()).unwrap();
    let twists = door.maintaining_twists();
    assert_eq!(twists.len(), 1);
    let s = twists[0];
    assert!(
        s.angular.normalize().cross(&Vec3::z()).norm() < 1e-9,
        "{s:?}"
    );
    // Points on the hinge line do not move.
    for height in [0.0, 0.7, 2.0] {
        let p = hinge().origin + Vec3::z() * height;
        assert!((s.linear + s.angular.cross(&p)).norm() < 1e-9 * s.angular.norm());
    }
}

#[test]
fn rotations_about_the_hinge_are_kept_others_violate() {
    let h = hinge();
    let door = ContactSet::new(&door_on_hinge(&h).unwrap()).unwrap();
    let swing = Twist::rotation_about(&h.axis, &h.origin, 0.3);
    assert!(door.report(&swing).unwrap().keeps());
    let tilt = Twist::rotation_about(&Vec3::x_axis(), &h.origin, 0.01);
    let report = door.report(&tilt).unwrap();
    assert!(!report.is_feasible());
    let off_axis = Twist::rotation_about(&h.axis, &(h.origin + v(0.2, 0.0, 0.0)), 0.3);
    assert!(!door.is_feasible_twist(&off_axis));

    let table = ContactSet::new(&box_on_table()).unwrap();
    let turn = Twist::rotation_about(&Vec3::z_axis(), &v(0.0, -0.1, 0.0), 0.5);
    assert!(table.report(&turn).unwrap().keeps());
    // Tipping about the x axis through the box's lowest edge lifts the other corners.
    let edge = table
        .contacts()
        .iter()
        .map(|c| c.point)
        .fold(v(0.0, 1.0, 0.0), |m, p| if p.y < m.y { p } else { m });
    let tip = Twist::rotation_about(&Vec3::x_axis(), &edge, 0.05);
    let r = table.report(&tip).unwrap();
    assert!(r.is_feasible() && r.detaches());
}

#[test]
fn gravity_is_resisted_by_a_table_not_by_a_wall() {
    let table = ContactSet::new(&box_on_table()).unwrap();
    assert!(table.gravity_resisted().unwrap());
    assert!(table.gravity_resisted_at(&v(0.0, -0.10, 0.05)).unwrap());
    // A centre of mass 10 cm beside the footprint: the forces could carry it, the moments not.
    assert!(!table.gravity_resisted_at(&v(0.10, -0.10, 0.05)).unwrap());

    let cube = cube_at(v(0.0, 0.0, 0.3));
    let wall =
        ContactSet::new(&against_plane(&cube, &plane(v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0))).unwrap())
            .unwrap();
    assert!(!wall.gravity_resisted().unwrap());
    assert!(!ContactSet::new(&[]).unwrap().gravity_resisted().unwrap());

    let ramp = Plane {
        point: v(0.0, 0.0, 0.0),
        normal: Unit::new_normalize(v(0.0, 10f64.to_radians().sin(), 10f64.to_radians().cos())),
    };
    let on_ramp =
        ContactSet::new(&against_plane(&cube_at(v(0.0, 0.0, 0.5)), &ramp).unwrap()).unwrap();
    assert!(
        !on_ramp.gravity_resisted().unwrap(),
        "friction-free: it slides"
    );

    let wedge = ContactSet::new(&wedged_part()).unwrap();
    assert!(wedge.gravity_resisted().unwrap());
    assert!(ContactSet::new(&drawer_on_rails())
        .unwrap()
        .gravity_resisted()
        .unwrap());
}

#[test]
fn keep_upright_is_a_rotation_constraint() {
    let upright = [SemanticConstraint::KeepUpright { up: Vec3::z_axis() }];
    let carried = ContactSet::with_semantic(&[], &upright).unwrap();
    let s = contact_state(&carried).unwrap();
    assert_eq!(s.class(), TranslationClass::D3s);
    assert_eq!((s.rotation.r_m, s.rotation.r_d, s.rotation.r_c), (1, 0, 2));
    assert!(carried.is_feasible(&v(0.3, -0.2, 0.5)));
    let spill = Twist::rotation_about(&Vec3::x_axis(), &v(0.0, 0.0, 0.2), 0.2);
    let report = carried.report(&spill).unwrap();
    assert_eq!(
        report.worst_violation().unwrap().source,
        RowSource::Semantic(0)
    );
    assert!(carried
        .report(&Twist::rotation_about(
            &Vec3::z_axis(),
            &v(1.0, 2.0, 0.0),
            1.0
        ))
        .unwrap()
        .keeps());
}

/// The state of a body held only by a joint given as a semantic constraint.
fn joint(constraint: SemanticConstraint) -> (ContactSet, ContactState) {
    let set = ContactSet::with_semantic(&[], &[constraint]).unwrap();
    let state = contact_state(&set).unwrap();
    (set, state)
}

fn split(s: &ContactState) -> ((u8, u8, u8), (u8, u8, u8)) {
    let (t, r) = (s.translation, s.rotation);
    ((t.m, t.d, t.c), (r.r_m, r.r_d, r.r_c))
}

#[test]
fn a_prismatic_joint_is_1d_between_its_stops_and_pulls_only_out_at_one() {
    let prismatic = |position| {
        joint(SemanticConstraint::Prismatic {
            axis: -Vec3::x_axis(),
            position,
            travel: 0.3,
        })
    };
    let (shut, state) = prismatic(0.0);
    assert_eq!(state.class(), TranslationClass::D1a);
    assert_eq!(split(&state).1, (0, 0, 3));
    assert!(shut.is_feasible(&-Vec3::x()) && shut.detaches(&-Vec3::x()));
    assert!(!shut.is_feasible(&Vec3::x()));
    let (half, state) = prismatic(0.1);
    assert_eq!(split(&state), ((1, 0, 2), (0, 0, 3)));
    assert!(half.keeps(&Vec3::x()) && half.keeps(&-Vec3::x()));
    assert!(!half.is_feasible(&Vec3::y()));
    assert_eq!(prismatic(0.3).1.class(), TranslationClass::D1a);
    assert!(prismatic(0.3).0.is_feasible(&Vec3::x()));
    // The same classes as the drawer's solids in their rails.
    let rails = |opening| crate::state(&drawer_in_rails(&drawer(opening)).unwrap());
    assert_eq!(rails(0.0).class(), prismatic(0.0).1.class());
    assert_eq!(rails(0.1).class(), prismatic(0.1).1.class());
}

#[test]
fn a_revolute_joint_keeps_only_the_hinge_twist() {
    let axis = Vec3::z_axis();
    let origin = v(0.8, 0.75, 0.9);
    let door = |angle| {
        joint(SemanticConstraint::Revolute {
            axis,
            origin,
            angle,
            lower: 0.0,
            upper: 1.6,
        })
    };
    let (half_open, state) = door(0.5);
    assert_eq!(split(&state), ((0, 0, 3), (1, 0, 2)));
    let swing = Twist::rotation_about(&axis, &origin, 0.1);
    assert!(half_open.report(&swing).unwrap().keeps());
    let off_hinge = Twist::rotation_about(&axis, &v(0.0, 0.0, 0.0), 0.1);
    assert!(!half_open.is_feasible_twist(&off_hinge));
    let (shut, state) = door(0.0);
    assert_eq!(split(&state).1, (0, 1, 2));
    assert!(shut.is_feasible_twist(&swing));
    assert!(!shut.is_feasible_twist(&Twist::rotation_about(&axis, &origin, -0.1)));
    assert_eq!(split(&door(1.6).1).1, (0, 1, 2));
}

#[test]
fn a_joint_outside_its_range_is_an_error_with_the_numbers() {
    let beyond = SemanticConstraint::Prismatic {
        axis: Vec3::x_axis(),
        position: 0.35,
        travel: 0.3,
    };
    let err = ContactSet::with_semantic(&[], &[beyond]).unwrap_err();
    assert_eq!(
        err,
        ContactError::JointOutOfRange {
            index: 0,
            position: 0.35,
            lower: 0.0,
            upper: 0.3
        }
    );
    assert!(err.to_string().contains("0.3500") && err.to_string().contains("[0.0000, 0.3000]"));
    let empty = SemanticConstraint::Revolute {
        axis: Vec3::z_axis(),
        origin: v(0.0, 0.0, 0.0),
        angle: 0.0,
        lower: 1.0,
        upper: -1.0,
    };
    assert!(matches!(
        ContactSet::with_semantic(&[], &[empty]),
        Err(ContactError::JointOutOfRange { .. })
    ));
}

#[test]
fn violated_by_lists_the_distinct_normals_pushed_into() {
    let table = ContactSet::new(&box_on_table()).unwrap();
    assert_eq!(table.violated_by(&v(0.0, 0.0, -0.2)), vec![Vec3::z()]);
    assert!(table.violated_by(&v(0.0, 0.0, 0.2)).is_empty());
    assert!(table.violated_by(&v(0.3, 0.0, 0.0)).is_empty());
    let corner = ContactSet::new(&room_corner()).unwrap();
    let mut into = corner.violated_by(&v(-1.0, -1.0, -1.0));
    into.sort_by(|a, b| a.as_slice().partial_cmp(b.as_slice()).unwrap());
    assert_eq!(into, vec![Vec3::z(), Vec3::y(), Vec3::x()]);
    assert_eq!(corner.distinct_normals().len(), 3);
    assert!(corner.violated_by(&v(f64::NAN, 0.0, 0.0)).is_empty());
}

#[test]
fn staying_on_the_surface_while_wiping_forbids_lifting() {
    let table = box_on_table();
    let wipe = [SemanticConstraint::StayOnSurface {
        point: v(0.0, 0.0, 0.0),
        normal: Vec3::z_axis(),
    }];
    let set = ContactSet::with_semantic(&table, &wipe).unwrap();
    assert_eq!(
        translation_index(&set).unwrap().class(),
        TranslationClass::D2s
    );
    let lift = set.translation_report(&v(0.0, 0.0, 0.01)).unwrap();
    assert_eq!(
        lift.worst_violation().unwrap().source,
        RowSource::Semantic(0)
    );
    assert!(set.keeps(&v(0.2, 0.1, 0.0)));
}

#[test]
fn degenerate_contacts_are_errors_with_their_numbers() {
    let good = Contact::new(v(0.0, 0.0, 0.0), v(0.0, 0.0, 1.0));
    let zero = Contact::new(v(0.1, 0.0, 0.0), v(0.0, 0.0, 0.0));
    assert_eq!(
        ContactSet::new(&[good, zero]),
        Err(ContactError::ZeroNormal {
            contact: 1,
            normal: [0.0; 3],
            length: 0.0
        })
    );
    let tiny = Contact {
        point: v(0.0, 0.0, 0.0),
        normal: Unit::new_unchecked(v(1e-12, 0.0, 0.0)),
    };
    assert!(
        matches!(ContactSet::new(&[tiny]), Err(ContactError::ZeroNormal { contact: 0, length, .. }) if length == 1e-12)
    );
    let nan = Contact::new(v(f64::NAN, 0.0, 0.0), v(0.0, 0.0, 1.0));
    assert!(matches!(
        ContactSet::new(&[good, good, nan]),
        Err(ContactError::NonFinitePoint { contact: 2, .. })
    ));
    let inf = Contact::new(v(0.0, 0.0, 0.0), v(f64::INFINITY, 0.0, 1.0));
    let err = ContactSet::new(&[inf]).unwrap_err();
    assert!(matches!(
        err,
        ContactError::NonFiniteNormal { contact: 0, .. }
    ));
    assert_eq!(
        err.to_string(),
        "contact 0: its normal (inf, 0.0000, 1.0000) is not finite"
    );
    let bad_up = [SemanticConstraint::KeepUpright {
        up: Unit::new_unchecked(Vec3::zeros()),
    }];
    assert!(matches!(
        ContactSet::with_semantic(&[], &bad_up),
        Err(ContactError::BadSemantic { index: 0, .. })
    ));
}

#[test]
fn duplicates_merge_and_noise_does_not_change_the_class() {
    let mut doubled = box_on_table();
    doubled.extend(box_on_table());
    let set = ContactSet::new(&doubled).unwrap();
    assert_eq!(set.merged_duplicates(), 4);
    assert_eq!(contact_state(&set).unwrap(), state(&box_on_table()));

    // A table tilted by 0.1 mrad under one corner is still a plane: 3d-a, not a wedge.
    let mut noisy = box_on_table();
    noisy[2].normal = Unit::new_normalize(v(1e-4, 0.0, 1.0));
    assert_eq!(state(&noisy).class(), TranslationClass::D3a);
    // Guides 0.1 mrad off parallel are still parallel: 2d-s, not a thin wedge.
    let mut guides = plate_between_guides();
    let last = guides.len() - 1;
    guides[last].normal = Unit::new_normalize(v(1e-4, -1.0, 0.0));
    assert_eq!(state(&guides).class(), TranslationClass::D2s);
    // But a real 0.1 rad wedge is a wedge.
    let wedge = [
        Contact::new(v(0.0, 0.0, 0.0), v(0.0, 0.0, 1.0)),
        Contact::new(v(0.0, 0.0, 0.0), v(0.1, 0.0, 1.0)),
    ];
    assert_eq!(state(&wedge).class(), TranslationClass::D3b);
}

#[test]
fn the_answer_does_not_depend_on_where_the_scene_is() {
    let far: Vec<Contact> = room_corner()
        .iter()
        .map(|c| Contact {
            point: c.point + v(1000.0, -2000.0, 50.0),
            ..*c
        })
        .collect();
    assert_eq!(state(&far), state(&room_corner()));
    let far_table: Vec<Contact> = box_on_table()
        .iter()
        .map(|c| Contact {
            point: c.point + v(500.0, 500.0, 0.0),
            ..*c
        })
        .collect();
    assert_eq!(state(&far_table), state(&box_on_table()));
}

#[test]
fn non_finite_displacements_are_reported_not_judged() {
    let set = ContactSet::new(&box_on_table()).unwrap();
    let nan = v(f64::NAN, 0.0, 1.0);
    assert!(matches!(
        set.translation_report(&nan),
        Err(ContactError::NonFiniteDisplacement { .. })
    ));
    assert!(!set.is_feasible(&nan) && !set.detaches(&nan) && !set.keeps(&nan));
    assert_eq!(set.nearest_feasible(&nan), None);
    // A zero displacement keeps everything.
    assert!(set.keeps(&Vec3::zeros()) && !set.detaches(&Vec3::zeros()));
}

#[test]
fn shapes_resting_on_tops_give_the_overlap_polygon() {
    let lower = BoxShape {
        size: v(0.2, 0.2, 0.1),
        centre: v(0.0, 0.0, 0.05),
        yaw: 0.0,
    };
    let upper = Solid::Box(BoxShape {
        size: v(0.2, 0.2, 0.1),
        centre: v(0.1, 0.1, 0.152),
        yaw: 0.0,
    });
    let contacts = resting_contacts(&upper, &Support::BoxTop(lower)).unwrap();
    assert_eq!(contacts.len(), 4);
    let (lo, hi) = contacts.iter().fold((f64::MAX, f64::MIN), |(lo, hi), c| {
        (lo.min(c.point.x), hi.max(c.point.x))
    });
    assert!((lo - 0.0).abs() < 1e-12 && (hi - 0.1).abs() < 1e-12);
    assert!(contacts
        .iter()
        .all(|c| (c.point.z - 0.1).abs() < 1e-12 && c.normal.z == 1.0));
    let gap = support_gap(&upper, &Support::BoxTop(lower)).unwrap();
    assert!((gap - 0.002).abs() < 1e-12 && gap > SUPPORT_GAP_WARNING_M);

    let cup = Solid::Cylinder(CylinderShape {
        radius: 0.04,
        height: 0.1,
        centre: v(0.3, 0.0, 0.047),
    });
    let table = Support::Plane(Plane::horizontal(0.0));
    let rim = resting_contacts(&cup, &table).unwrap();
    assert_eq!(rim.len(), 12);
    assert!(rim
        .iter()
        .all(|c| c.point.z.abs() < 1e-12
            && ((c.point - v(0.3, 0.0, 0.0)).norm() - 0.04).abs() < 1e-12));
    assert!((support_gap(&cup, &table).unwrap() + 0.003).abs() < 1e-12);
    assert_eq!(state(&rim).class(), TranslationClass::D3a);

    let on_drum = resting_contacts(
        &Solid::Box(BoxShape {
            size: v(0.3, 0.3, 0.05),
            centre: v(0.0, 0.0, 0.225),
            yaw: 0.2,
        }),
        &Support::CylinderTop(CylinderShape {
            radius: 0.1,
            height: 0.4,
            centre: v(0.0, 0.0, 0.0),
        }),
    )
    .unwrap();
    assert_eq!(
        on_drum.len(),
        12,
        "the drum's rim lies inside the box's footprint"
    );
    assert!(on_drum.iter().all(|c| (c.point.z - 0.2).abs() < 1e-12));
    assert!(ContactSet::new(&on_drum)
        .unwrap()
        .gravity_resisted_at(&v(0.0, 0.0, 0.225))
        .unwrap());

    let beside = Solid::Box(BoxShape {
        size: v(0.1, 0.1, 0.1),
        centre: v(1.0, 0.0, 0.15),
        yaw: 0.0,
    });
    assert!(matches!(
        resting_contacts(&beside, &Support::BoxTop(lower)),
        Err(ContactError::NoOverlap { .. })
    ));
}

#[test]
fn edges_and_lines_touch_planes_with_fewer_contacts() {
    let turned = Solid::Box(BoxShape {
        size: v(0.2, 0.2, 0.2),
        centre: v(0.3, 0.0, 0.1),
        yaw: std::f64::consts::FRAC_PI_4,
    });
    let wall = plane(v(0.3 - 0.1 * 2f64.sqrt(), 0.0, 0.0), v(1.0, 0.0, 0.0));
    let edge = against_plane(&turned, &wall).unwrap();
    assert_eq!(edge.len(), 2);
    assert!(edge
        .iter()
        .all(|c| (c.point.x - wall.point.x).abs() < 1e-12 && c.point.y.abs() < 1e-12));
    let can = Solid::Cylinder(CylinderShape {
        radius: 0.05,
        height: 0.2,
        centre: v(0.05, 0.0, 0.1),
    });
    let line = against_plane(&can, &plane(v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0))).unwrap();
    assert_eq!(line.len(), 2);
    assert!(
        (line[0].point - v(0.0, 0.0, 0.0)).norm() < 1e-12
            && (line[1].point - v(0.0, 0.0, 0.2)).norm() < 1e-12
    );
}

#[test]
fn shapes_that_do_not_fit_over_constrain() {
    let plate = Solid::Box(BoxShape {
        size: v(0.2, 0.03, 0.2),
        centre: v(0.0, 0.0, 0.5),
        yaw: 0.0,
    });
    let err = between_guides(
        &plate,
        &plane(v(0.0, -0.01, 0.0), v(0.0, 1.0, 0.0)),
        &plane(v(0.0, 0.01, 0.0), v(0.0, -1.0, 0.0)),
    )
    .unwrap_err();
    match err {
        ContactError::Interference { depth_m, .. } => assert!((depth_m - 0.005).abs() < 1e-12),
        other => panic!("{other:?}"),
    }
    let fat = Peg {
        radius: 0.012,
        ..peg(false)
    };
    assert!(
        matches!(peg_in_hole(&fat), Err(ContactError::Interference { depth_m, .. }) if (depth_m - 0.0018).abs() < 1e-12)
    );
    let loose = Peg {
        hole_radius: 0.02,
        ..peg(false)
    };
    assert!(
        peg_in_hole(&loose).unwrap().is_empty(),
        "a loose peg touches nothing"
    );
    assert_eq!(
        drawer_in_rails(&drawer(0.35)),
        Err(ContactError::BeyondRange {
            position: 0.35,
            range: 0.3
        })
    );
    let flat = Solid::Box(BoxShape {
        size: v(0.2, 0.0, 0.2),
        centre: v(0.0, 0.0, 0.0),
        yaw: 0.0,
    });
    assert_eq!(
        against_plane(&flat, &Plane::horizontal(0.0)),
        Err(ContactError::BadLength {
            what: "box size y",
            value: 0.0
        })
    );
}

#[test]
fn a_rotation_that_escapes_a_translational_constraint_counts_as_rotational_detaching() {
    // Two single-point guides 1 m apart along x: pure translation in y is blocked (2d-s), but
    // turning about z while sliding in y frees it. APO's formula would give r_c = −1 here.
    let guides = [
        Contact::new(v(0.0, 0.0, 0.0), v(0.0, 1.0, 0.0)),
        Contact::new(v(1.0, 0.01, 0.0), v(0.0, -1.0, 0.0)),
    ];
    let s = state(&guides);
    assert_eq!(s.class(), TranslationClass::D2s);
    assert_eq!((s.rotation.r_m, s.rotation.r_d, s.rotation.r_c), (2, 1, 0));
    let set = ContactSet::new(&guides).unwrap();
    let escape = Twist {
        angular: v(0.0, 0.0, -0.1),
        linear: v(0.0, 0.05, 0.0),
    };
    assert!(set.report(&escape).unwrap().detaches());
}

#[test]
fn messages_carry_the_numbers() {
    let plate = Solid::Box(BoxShape {
        size: v(0.2, 0.03, 0.2),
        centre: v(0.0, 0.0, 0.5),
        yaw: 0.0,
    });
    let err = between_guides(
        &plate,
        &plane(v(0.0, -0.01, 0.0), v(0.0, 1.0, 0.0)),
        &plane(v(0.0, 0.01, 0.0), v(0.0, -1.0, 0.0)),
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "object between guides: the object would have to sink 0.005000 m into a guide; the \
         contacts over-constrain it (it does not fit)"
    );
    let zero = ContactSet::new(&[Contact::new(v(0.0, 0.0, 0.0), Vec3::zeros())]).unwrap_err();
    assert_eq!(
        zero.to_string(),
        "contact 0: its normal (0.0000, 0.0000, 0.0000) has length 0.000e0; a contact needs the \
         environment's outward surface normal, a non-zero vector"
    );
    let lower = BoxShape {
        size: v(0.2, 0.2, 0.1),
        centre: v(0.0, 0.0, 0.05),
        yaw: 0.0,
    };
    let beside = Solid::Box(BoxShape {
        size: v(0.1, 0.1, 0.1),
        centre: v(1.0, 0.0, 0.15),
        yaw: 0.0,
    });
    assert_eq!(
        support_gap(&beside, &Support::BoxTop(lower))
            .unwrap_err()
            .to_string(),
        "the object's footprint (centre (1.0000, 0.0000) m) does not overlap its support's top \
         face (centre (0.0000, 0.0000) m); the overlap area is 0.000000 m²"
    );
}

#[test]
fn the_lp_and_the_active_set_agree_on_boxes_touching_any_faces() {
    // Every subset of the six faces of a yawed box touching a plane: 64 sets, all with the
    // structured (coplanar, opposed) rows where implicit equalities arise in 6-D.
    let body = BoxShape {
        size: v(0.3, 0.2, 0.1),
        centre: v(0.4, -0.3, 0.05),
        yaw: 0.7,
    };
    let (s, c) = 0.7_f64.sin_cos();
    let (ex, ey) = (v(c, s, 0.0), v(-s, c, 0.0));
    let faces = [
        (ex, 0.15),
        (-ex, 0.15),
        (ey, 0.1),
        (-ey, 0.1),
        (Vec3::z(), 0.05),
        (-Vec3::z(), 0.05),
    ];
    let mut classes = std::collections::BTreeSet::new();
    let mut rotations = std::collections::BTreeSet::new();
    for mask in 0u32..64 {
        let mut contacts = Vec::new();
        for (bit, (outward, half)) in faces.iter().enumerate() {
            if mask & (1 << bit) != 0 {
                // The environment's plane touches this face; its normal points into the box.
                let wall = plane(body.centre + outward * *half, -outward);
                contacts.extend(against_plane(&Solid::Box(body), &wall).unwrap());
            }
        }
        let set = ContactSet::new(&contacts).unwrap();
        let exact = contact_state_with(&set, ConeMethod::ActiveSet).unwrap();
        assert_eq!(
            exact,
            contact_state_with(&set, ConeMethod::Lp).unwrap(),
            "faces {mask:06b}"
        );
        // Each face pins what its normal pins: an opposed pair of faces constrains, one face
        // detaches; c = number of opposed pairs, d = number of lone faces.
        let pairs = (0..3).filter(|k| mask >> (2 * k) & 3 == 3).count() as u8;
        let lone = (0..3)
            .filter(|k| (mask >> (2 * k) & 3).count_ones() == 1)
            .count() as u8;
        assert_eq!(
            (exact.translation.d, exact.translation.c),
            (lone, pairs),
            "faces {mask:06b}"
        );
        let r = exact.rotation;
        match mask {
            0b10_0000 => assert_eq!((r.r_m, r.r_d, r.r_c), (1, 2, 0), "on the floor"),
            0b11_0000 => assert_eq!((r.r_m, r.r_d, r.r_c), (1, 0, 2), "floor and ceiling"),
            0b11_1111 => assert_eq!((r.r_m, r.r_d, r.r_c), (0, 0, 3), "enclosed"),
            _ => {}
        }
        classes.insert(exact.class());
        rotations.insert(r);
    }
    assert_eq!(classes.len(), 10);
    assert!(rotations.len() >= 3, "{rotations:?}");
}
