//! The contact module on concrete contact sets: every translation class, rotation indices, the
//! feasibility queries and degenerate input. Each case is a physical situation, its contacts
//! written out as (point, outward environment normal) in metres.

use lfoc::contact::{
    prismatic_rows, revolute_rows, upright_rows, Constraints, Contact, ContactError, RotationIndex,
    TranslationClass,
};
use lfoc::geometry::Vec3;

fn c(p: [f64; 3], n: [f64; 3]) -> Contact {
    Contact {
        point: Vec3::new(p[0], p[1], p[2]),
        normal: Vec3::new(n[0], n[1], n[2]),
    }
}

/// The four corners of a face of a 0.1 m cube centred at the origin, with the environment's
/// normal pointing into the cube.
fn face(normal: [f64; 3]) -> Vec<Contact> {
    let n = Vec3::new(normal[0], normal[1], normal[2]);
    let h = 0.05;
    let centre = -n * h;
    let (u, w) = if n.x.abs() > 0.5 {
        (Vec3::y(), Vec3::z())
    } else if n.y.abs() > 0.5 {
        (Vec3::x(), Vec3::z())
    } else {
        (Vec3::x(), Vec3::y())
    };
    [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]
        .iter()
        .map(|(a, b)| Contact {
            point: centre + u * (a * h) + w * (b * h),
            normal: n,
        })
        .collect()
}

fn faces(normals: &[[f64; 3]]) -> Vec<Contact> {
    normals.iter().flat_map(|n| face(*n)).collect()
}

fn class_of(contacts: &[Contact]) -> TranslationClass {
    Constraints::from_contacts(contacts)
        .unwrap()
        .analyse()
        .class
}

const UP: [f64; 3] = [0.0, 0.0, 1.0];
const DOWN: [f64; 3] = [0.0, 0.0, -1.0];
const PX: [f64; 3] = [1.0, 0.0, 0.0];
const NX: [f64; 3] = [-1.0, 0.0, 0.0];
const PY: [f64; 3] = [0.0, 1.0, 0.0];
const NY: [f64; 3] = [0.0, -1.0, 0.0];

#[test]
fn all_ten_translation_classes_from_physical_situations() {
    type Case = (
        &'static str,
        Vec<Contact>,
        &'static str,
        (usize, usize, usize),
    );
    let cases: Vec<Case> = vec![
        ("held in the hand", vec![], "3d-s", (3, 0, 0)),
        ("box on a table", faces(&[UP]), "3d-a", (2, 1, 0)),
        (
            "box in a floor-wall corner",
            faces(&[UP, PX]),
            "3d-b",
            (1, 2, 0),
        ),
        (
            "box in a room corner",
            faces(&[UP, PX, PY]),
            "3d-c",
            (0, 3, 0),
        ),
        (
            "plate between two guides",
            faces(&[PY, NY]),
            "2d-s",
            (2, 0, 1),
        ),
        (
            "part on the floor of a slot",
            faces(&[PY, NY, UP]),
            "2d-a",
            (1, 1, 1),
        ),
        (
            "part in a corner of a slot",
            faces(&[PY, NY, UP, PX]),
            "2d-b",
            (0, 2, 1),
        ),
        (
            "drawer on its rails",
            faces(&[PY, NY, UP, DOWN]),
            "1d-s",
            (1, 0, 2),
        ),
        (
            "drawer shut",
            faces(&[PY, NY, UP, DOWN, NX]),
            "1d-a",
            (0, 1, 2),
        ),
        (
            "wedged part",
            faces(&[PY, NY, UP, DOWN, NX, PX]),
            "0d",
            (0, 0, 3),
        ),
    ];
    let mut seen = Vec::new();
    for (what, contacts, name, (m, d, k)) in cases {
        let a = Constraints::from_contacts(&contacts).unwrap().analyse();
        assert_eq!(a.class.name(), name, "{what}");
        let s = a.translation;
        assert_eq!(
            (s.maintaining, s.detaching, s.constraining),
            (m, d, k),
            "{what}"
        );
        assert_eq!(a.class.is_subspace(), d == 0, "{what}");
        seen.push(a.class);
    }
    seen.sort();
    seen.dedup();
    assert_eq!(seen.len(), TranslationClass::ALL.len());
}

#[test]
fn classes_do_not_depend_on_frame_or_contact_count() {
    // A table tilted 30° about x with a single point contact is still one plane.
    let t = 30f64.to_radians();
    let n = [0.0, -t.sin(), t.cos()];
    assert_eq!(class_of(&[c([0.3, 0.2, 0.1], n)]), TranslationClass::D3a);
    // A wedge of two planes at 120° (not orthogonal) is still 3d-b.
    let wall = [
        (-60f64).to_radians().cos(),
        0.0,
        (-60f64).to_radians().sin().abs(),
    ];
    assert_eq!(
        class_of(&[c([0.0; 3], UP), c([0.0; 3], wall)]),
        TranslationClass::D3b
    );
    // Three normals that positively span the xy plane (a triangular bar in a triangular tube)
    // block both directions of that plane: a guide along z, 1d-s, with no opposite pair.
    let k = 3f64.sqrt() / 2.0;
    let tri = [
        c([0.0; 3], [1.0, 0.0, 0.0]),
        c([0.0; 3], [-0.5, k, 0.0]),
        c([0.0; 3], [-0.5, -k, 0.0]),
    ];
    assert_eq!(class_of(&tri), TranslationClass::D1s);
    // Four normals that positively span space: 0d with no opposite pair at all.
    let tet = [
        c([0.0; 3], [0.0, 0.0, 1.0]),
        c([0.0; 3], [0.943, 0.0, -0.333]),
        c([0.0; 3], [-0.471, 0.816, -0.333]),
        c([0.0; 3], [-0.471, -0.816, -0.333]),
    ];
    assert_eq!(class_of(&tet), TranslationClass::D0);
    // Duplicated and unnormalised normals change nothing.
    let dup = [
        c([0.0; 3], [0.0, 0.0, 2.0]),
        c([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
    ];
    assert_eq!(class_of(&dup), TranslationClass::D3a);
}

fn rotation(contacts: &[Contact]) -> RotationIndex {
    Constraints::from_contacts(contacts)
        .unwrap()
        .analyse()
        .rotation
}

fn index(m: usize, d: usize, c: usize) -> RotationIndex {
    RotationIndex {
        maintaining: m,
        detaching: d,
        constraining: c,
    }
}

#[test]
fn rotation_index_of_a_box_on_a_table() {
    // It may spin about z both ways and tip over any bottom edge (one way each).
    assert_eq!(rotation(&faces(&[UP])), index(1, 2, 0));
    // Free in the hand: every rotation maintains nothing at all.
    assert_eq!(Constraints::free().analyse().rotation, index(3, 0, 0));
    // Upright kept while carried: only the turn about the vertical remains.
    let up = Constraints::free()
        .with_rows(&upright_rows(&Vec3::z()))
        .unwrap();
    let a = up.analyse();
    assert_eq!(a.class, TranslationClass::D3s);
    assert_eq!(a.rotation, index(1, 0, 2));
}

/// Contacts of a peg of radius 1 cm in a hole: 8 points around the wall at two heights, the
/// wall's normals pointing inward, and optionally the hole's bottom.
fn peg(with_bottom: bool) -> Vec<Contact> {
    let r = 0.01;
    let mut out = Vec::new();
    for z in [0.0, 0.04] {
        for k in 0..8 {
            let t = k as f64 * std::f64::consts::PI / 4.0;
            out.push(c([r * t.cos(), r * t.sin(), z], [-t.cos(), -t.sin(), 0.0]));
        }
    }
    if with_bottom {
        for (x, y) in [(r, 0.0), (-r, 0.0), (0.0, r), (0.0, -r)] {
            out.push(c([x, y, 0.0], UP));
        }
    }
    out
}

#[test]
fn rotation_index_of_a_peg_in_a_hole() {
    let a = Constraints::from_contacts(&peg(false)).unwrap().analyse();
    assert_eq!(a.class, TranslationClass::D1s);
    assert_eq!(a.rotation, index(1, 0, 2));
    let a = Constraints::from_contacts(&peg(true)).unwrap().analyse();
    assert_eq!(a.class, TranslationClass::D1a);
    assert_eq!(a.rotation, index(1, 0, 2));
}

#[test]
fn rotation_index_of_a_door_on_a_hinge() {
    let axis = Vec3::z();
    let origin = Vec3::new(0.8, 0.75, 0.9);
    let half_open = Constraints::free()
        .with_rows(&revolute_rows(&axis, &origin, 0.5, 0.0, 1.6))
        .unwrap()
        .analyse();
    assert_eq!(half_open.class, TranslationClass::D0);
    assert_eq!(half_open.rotation, index(1, 0, 2));
    let shut = Constraints::free()
        .with_rows(&revolute_rows(&axis, &origin, 0.0, 0.0, 1.6))
        .unwrap()
        .analyse();
    assert_eq!(shut.rotation, index(0, 1, 2));
}

#[test]
fn drawer_rows_give_1d_classes() {
    let axis = -Vec3::x();
    let rows = |s| {
        Constraints::free()
            .with_rows(&prismatic_rows(&axis, s, 0.3))
            .unwrap()
    };
    assert_eq!(rows(0.0).analyse().class, TranslationClass::D1a);
    assert_eq!(rows(0.1).analyse().class, TranslationClass::D1s);
    assert_eq!(rows(0.3).analyse().class, TranslationClass::D1a);
    assert_eq!(rows(0.1).analyse().rotation, index(0, 0, 3));
    // Shut: it can be pulled out (-x) but not pushed in.
    assert!(rows(0.0).is_feasible(&-Vec3::x()));
    assert!(!rows(0.0).is_feasible(&Vec3::x()));
    assert!(!rows(0.1).is_feasible(&Vec3::y()));
}

#[test]
fn feasibility_queries_on_a_box_on_a_table() {
    let on_table = Constraints::from_contacts(&faces(&[UP])).unwrap();
    let up = Vec3::z();
    let down = -Vec3::z();
    let slide = Vec3::x();
    let diagonal = Vec3::new(1.0, 0.0, 1.0);
    assert!(on_table.is_feasible(&up) && on_table.detaches(&up) && !on_table.keeps(&up));
    assert!(!on_table.is_feasible(&down) && !on_table.detaches(&down));
    assert_eq!(on_table.violated_by(&down), vec![Vec3::z()]);
    assert!(on_table.is_feasible(&slide) && !on_table.detaches(&slide) && on_table.keeps(&slide));
    assert!(on_table.detaches(&diagonal));
    assert!(on_table.resists_gravity());
    // A box against a wall only, or in free space, falls.
    assert!(!Constraints::from_contacts(&faces(&[PX]))
        .unwrap()
        .resists_gravity());
    assert!(!Constraints::free().resists_gravity());
    // On a 30° slope the normal cone still has +z outside it: friction is not modelled.
    let slope = [c([0.0; 3], [0.0, -0.5, 0.866])];
    assert!(!Constraints::from_contacts(&slope)
        .unwrap()
        .resists_gravity());
    // Two slopes forming a V hold it.
    let v = [
        c([0.0; 3], [0.0, -0.5, 0.866]),
        c([0.0; 3], [0.0, 0.5, 0.866]),
    ];
    assert!(Constraints::from_contacts(&v).unwrap().resists_gravity());
}

#[test]
fn degenerate_input_is_an_error_not_a_class() {
    let nan = [c([0.0, f64::NAN, 0.0], UP)];
    assert!(matches!(
        Constraints::from_contacts(&nan),
        Err(ContactError::NotFinite { index: 0, .. })
    ));
    let inf = [c([0.0; 3], UP), c([0.0; 3], [f64::INFINITY, 0.0, 0.0])];
    assert!(matches!(
        Constraints::from_contacts(&inf),
        Err(ContactError::NotFinite { index: 1, .. })
    ));
    let zero = [c([0.0; 3], [0.0, 0.0, 1e-12])];
    match Constraints::from_contacts(&zero) {
        Err(ContactError::ZeroNormal { index: 0, length }) => assert!(length < 1e-9),
        other => panic!("{other:?}"),
    }
    let err = Constraints::from_contacts(&zero).unwrap_err().to_string();
    assert!(err.contains("1e-12"), "{err}");
    // Parallel normals from many points are one plane, not an error.
    let parallel: Vec<Contact> = (0..50)
        .map(|i| c([i as f64 * 0.01, 0.0, 0.0], UP))
        .collect();
    assert_eq!(class_of(&parallel), TranslationClass::D3a);
}
