//! The names of contact states: the (m, d, c) split of translations and its ten class names,
//! and the rotation index (lfo_theory.md §1.2–1.4). Names follow the rule `(3−c)d-<suffix>`
//! with suffix `s`, `a`, `b`, `c` for d = 0, 1, 2, 3.

use std::fmt;
use std::str::FromStr;

/// The translation split: `m` maintaining (both senses keep every contact), `d` detaching (one
/// sense only, breaking a contact), `c` constraining (blocked in both senses); `m + d + c = 3`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct TranslationIndex {
    pub m: u8,
    pub d: u8,
    pub c: u8,
}

impl TranslationIndex {
    pub fn class(self) -> TranslationClass {
        // The constructor in `index` guarantees m + d + c = 3, so `from_index` always succeeds;
        // a defensive fallback keeps this total.
        TranslationClass::from_index(self).unwrap_or(TranslationClass::D0)
    }
}

impl fmt::Display for TranslationIndex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "(m {}, d {}, c {})", self.m, self.d, self.c)
    }
}

/// The ten translation classes of Ikeuchi & Suehiro, named as in the literature.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum TranslationClass {
    /// 3d-s: free (all of R³); an object carried in the hand.
    D3s,
    /// 3d-a: a half-space; a cup on a table.
    D3a,
    /// 3d-b: a wedge; a box in a floor–wall corner.
    D3b,
    /// 3d-c: a pointed 3-D cone; a box in a room corner.
    D3c,
    /// 2d-s: a plane; a plate between two parallel guides.
    D2s,
    /// 2d-a: a half-plane; a part in a slot touching its floor.
    D2a,
    /// 2d-b: a pointed wedge in a plane; a part in a corner of a slot.
    D2b,
    /// 1d-s: a line; a drawer part-way open on its rails.
    D1s,
    /// 1d-a: a ray; a drawer shut against its stop.
    D1a,
    /// 0d: no translation; a wedged part.
    D0,
}

impl TranslationClass {
    pub const ALL: [TranslationClass; 10] = [
        TranslationClass::D3s,
        TranslationClass::D3a,
        TranslationClass::D3b,
        TranslationClass::D3c,
        TranslationClass::D2s,
        TranslationClass::D2a,
        TranslationClass::D2b,
        TranslationClass::D1s,
        TranslationClass::D1a,
        TranslationClass::D0,
    ];

    /// The class of a split, or `None` when `m + d + c ≠ 3`.
    pub fn from_index(index: TranslationIndex) -> Option<TranslationClass> {
        TranslationClass::ALL
            .into_iter()
            .find(|class| class.index() == index)
    }

    /// The (m, d, c) split this class stands for.
    pub fn index(self) -> TranslationIndex {
        let (m, d, c) = match self {
            TranslationClass::D3s => (3, 0, 0),
            TranslationClass::D3a => (2, 1, 0),
            TranslationClass::D3b => (1, 2, 0),
            TranslationClass::D3c => (0, 3, 0),
            TranslationClass::D2s => (2, 0, 1),
            TranslationClass::D2a => (1, 1, 1),
            TranslationClass::D2b => (0, 2, 1),
            TranslationClass::D1s => (1, 0, 2),
            TranslationClass::D1a => (0, 1, 2),
            TranslationClass::D0 => (0, 0, 3),
        };
        TranslationIndex { m, d, c }
    }

    pub fn name(self) -> &'static str {
        match self {
            TranslationClass::D3s => "3d-s",
            TranslationClass::D3a => "3d-a",
            TranslationClass::D3b => "3d-b",
            TranslationClass::D3c => "3d-c",
            TranslationClass::D2s => "2d-s",
            TranslationClass::D2a => "2d-a",
            TranslationClass::D2b => "2d-b",
            TranslationClass::D1s => "1d-s",
            TranslationClass::D1a => "1d-a",
            TranslationClass::D0 => "0d",
        }
    }

    /// True when the feasible set is a linear subspace (d = 0): every allowed translation can
    /// be undone, and none of them breaks a contact.
    pub fn is_subspace(self) -> bool {
        self.index().d == 0
    }
}

impl fmt::Display for TranslationClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A class name that is not one of the ten, for stdlib data that names classes.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("`{0}` is not a translation class; expected one of 3d-s, 3d-a, 3d-b, 3d-c, 2d-s, 2d-a, 2d-b, 1d-s, 1d-a, 0d")]
pub struct UnknownClass(pub String);

impl FromStr for TranslationClass {
    type Err = UnknownClass;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        TranslationClass::ALL
            .into_iter()
            .find(|class| class.name() == s)
            .ok_or_else(|| UnknownClass(s.to_string()))
    }
}

/// The rotation index from the 6-D rows (lfo_theory.md §1.2): rotational maintaining,
/// detaching and constraining DOF, `r_m + r_d + r_c = 3`. Rotational detaching of type I and
/// II is not distinguished (as in APO), so this is a triple, not one of the paper's 13 labels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RotationIndex {
    pub r_m: u8,
    pub r_d: u8,
    pub r_c: u8,
}

impl fmt::Display for RotationIndex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "(r_m {}, r_d {}, r_c {})", self.r_m, self.r_d, self.r_c)
    }
}

/// Both indices of one contact set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ContactState {
    pub translation: TranslationIndex,
    pub rotation: RotationIndex,
}

impl ContactState {
    pub fn class(&self) -> TranslationClass {
        self.translation.class()
    }
}

impl fmt::Display for ContactState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} {} rotation {}",
            self.class(),
            self.translation,
            self.rotation
        )
    }
}
