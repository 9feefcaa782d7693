//! The Labanotation vocabulary every stage shares (lfo_theory.md §3.2): the 26 direction
//! symbols of one limb, their names as each output spells them, and the LABAN rule that puts a
//! direction into a symbol. The checked IR carries these symbols, `observe` reads them off a
//! recorded arm, `robot::laban` derives joint ranges for them, and `retarget` and the plan
//! printer use them as they are; nothing converts between copies.
//!
//! **Classification** ([`classify`]) is the LABAN rule in the body frame (x forward, y left,
//! z up): the zenith angle θ gives the level (Place High below 22.5°, High below 67.5°, Normal
//! below 112.5°, Low below 157.5°, Place Low beyond), the azimuth φ from +x toward +y the
//! direction in 45° bins centred on Forward (0°), Left Forward (45°), … Right Forward (−45°); a
//! bin includes its upper edge.
//!
//! **Names.** One symbol has three spellings, all kept because each is an output format:
//! [`LabanDirection::name`] (`left_forward_normal`, the robot's and `lfoc robot`'s),
//! [`LabanDirection::ites_label`] (`leftforward_middle`, the ITES label of the hand plan) and
//! [`LabanDirection::text`] (`left forward middle`, as the language writes it).

use std::f64::consts::PI;
use std::fmt;

use crate::geometry::Vec3;

/// The level of a symbol that is not a place: its zenith band.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    High,
    /// "middle" in the language and in ITES.
    Normal,
    Low,
}

/// The eight horizontal directions, in counter-clockwise order from Forward (azimuth `k · 45°`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Azimuth {
    Forward,
    LeftForward,
    Left,
    LeftBackward,
    Backward,
    RightBackward,
    Right,
    RightForward,
}

impl Azimuth {
    pub const ALL: [Azimuth; 8] = [
        Azimuth::Forward,
        Azimuth::LeftForward,
        Azimuth::Left,
        Azimuth::LeftBackward,
        Azimuth::Backward,
        Azimuth::RightBackward,
        Azimuth::Right,
        Azimuth::RightForward,
    ];

    /// Centre azimuth (rad), from +x toward +y, in (−π, π].
    pub fn angle(self) -> f64 {
        let k = self as usize as f64;
        let a = k * PI / 4.0;
        if a > PI {
            a - 2.0 * PI
        } else {
            a
        }
    }

    /// `left_forward`.
    pub fn as_str(self) -> &'static str {
        match self {
            Azimuth::Forward => "forward",
            Azimuth::LeftForward => "left_forward",
            Azimuth::Left => "left",
            Azimuth::LeftBackward => "left_backward",
            Azimuth::Backward => "backward",
            Azimuth::RightBackward => "right_backward",
            Azimuth::Right => "right",
            Azimuth::RightForward => "right_forward",
        }
    }

    /// `left forward`: as the language writes it, the side first.
    pub fn words(self) -> &'static str {
        match self {
            Azimuth::Forward => "forward",
            Azimuth::LeftForward => "left forward",
            Azimuth::Left => "left",
            Azimuth::LeftBackward => "left backward",
            Azimuth::Backward => "backward",
            Azimuth::RightBackward => "right backward",
            Azimuth::Right => "right",
            Azimuth::RightForward => "right forward",
        }
    }
}

impl Level {
    pub const ALL: [Level; 3] = [Level::High, Level::Normal, Level::Low];

    /// Zenith-angle band `[lo, hi)` (rad).
    fn band(self) -> (f64, f64) {
        let d = PI / 8.0; // 22.5°
        match self {
            Level::High => (d, 3.0 * d),
            Level::Normal => (3.0 * d, 5.0 * d),
            Level::Low => (5.0 * d, 7.0 * d),
        }
    }

    /// Steps of 45° above the horizontal: 1 high, 0 normal, −1 low.
    fn steps(self) -> i8 {
        match self {
            Level::High => 1,
            Level::Normal => 0,
            Level::Low => -1,
        }
    }

    /// `normal`.
    pub fn as_str(self) -> &'static str {
        match self {
            Level::High => "high",
            Level::Normal => "normal",
            Level::Low => "low",
        }
    }

    /// `middle`: the language's and ITES's word.
    pub fn word(self) -> &'static str {
        match self {
            Level::High => "high",
            Level::Normal => "middle",
            Level::Low => "low",
        }
    }
}

/// One of the 26 Labanotation direction symbols of one limb.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum LabanDirection {
    PlaceHigh,
    Cell(Azimuth, Level),
    PlaceLow,
}

impl LabanDirection {
    /// All 26 symbols: Place High, the 24 cells (azimuth-major), Place Low.
    pub fn all() -> Vec<LabanDirection> {
        let mut all = vec![LabanDirection::PlaceHigh];
        for a in Azimuth::ALL {
            for l in Level::ALL {
                all.push(LabanDirection::Cell(a, l));
            }
        }
        all.push(LabanDirection::PlaceLow);
        all
    }

    /// The symbol's canonical unit vector in the body frame (§3.3 inverse mapping: High 45°,
    /// Normal 90°, Low 135° from up, at the bin's centre azimuth; Place High/Low straight up and
    /// down). The synthetic demonstrations pose their arm with it.
    pub fn vector(self) -> Vec3 {
        match self {
            LabanDirection::PlaceHigh => Vec3::z(),
            LabanDirection::PlaceLow => -Vec3::z(),
            LabanDirection::Cell(a, l) => {
                let theta = (90.0 - 45.0 * f64::from(l.steps())).to_radians();
                let phi = (45.0 * (a as u8 as f64)).to_radians();
                Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.sin() * phi.sin(),
                    theta.cos(),
                )
            }
        }
    }

    /// `forward_normal`, `place_high`, ….
    pub fn name(self) -> String {
        match self {
            LabanDirection::PlaceHigh => "place_high".into(),
            LabanDirection::PlaceLow => "place_low".into(),
            LabanDirection::Cell(a, l) => format!("{}_{}", a.as_str(), l.as_str()),
        }
    }

    /// The ITES label: `leftforward_middle`, `place_high`.
    pub fn ites_label(self) -> String {
        match self {
            LabanDirection::PlaceHigh => "place_high".into(),
            LabanDirection::PlaceLow => "place_low".into(),
            LabanDirection::Cell(a, l) => {
                format!("{}_{}", a.as_str().replace('_', ""), l.word())
            }
        }
    }

    /// As the language writes it: `right forward low`, `place high`.
    pub fn text(self) -> String {
        match self {
            LabanDirection::PlaceHigh => "place high".into(),
            LabanDirection::PlaceLow => "place low".into(),
            LabanDirection::Cell(a, l) => format!("{} {}", a.words(), l.word()),
        }
    }

    /// Parse a symbol name; `middle` is accepted for `normal` (the ITES spelling), and
    /// `leftforward` for `left_forward`.
    pub fn parse(name: &str) -> Option<LabanDirection> {
        let n = name.trim().to_ascii_lowercase().replace('-', "_");
        match n.as_str() {
            "place_high" => return Some(LabanDirection::PlaceHigh),
            "place_low" => return Some(LabanDirection::PlaceLow),
            _ => {}
        }
        let (az, level) = n.rsplit_once('_')?;
        let level = match level {
            "high" => Level::High,
            "normal" | "middle" => Level::Normal,
            "low" => Level::Low,
            _ => return None,
        };
        let az = Azimuth::ALL
            .into_iter()
            .find(|a| a.as_str() == az || a.as_str().replace('_', "") == az)?;
        Some(LabanDirection::Cell(az, level))
    }
}

impl fmt::Display for LabanDirection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

/// Zenith θ ∈ [0, π] and azimuth φ ∈ (−π, π] of a non-zero vector.
fn spherical(v: &Vec3) -> Option<(f64, f64)> {
    let n = v.norm();
    if !(n > 1e-12 && n.is_finite()) {
        return None;
    }
    Some(((v.z / n).clamp(-1.0, 1.0).acos(), v.y.atan2(v.x)))
}

/// The Labanotation symbol of a direction given in the body frame (x forward, y left, z up);
/// `None` for a zero or non-finite vector, which has no direction.
pub fn classify(v: &Vec3) -> Option<LabanDirection> {
    let (theta, phi) = spherical(v)?;
    let d = PI / 8.0;
    let level = if theta < d {
        return Some(LabanDirection::PlaceHigh);
    } else if theta < 3.0 * d {
        Level::High
    } else if theta < 5.0 * d {
        Level::Normal
    } else if theta < 7.0 * d {
        Level::Low
    } else {
        return Some(LabanDirection::PlaceLow);
    };
    // Bins of 45° centred on k·45°, each including its upper edge: (c − 22.5°, c + 22.5°].
    let k = ((phi + d) / (PI / 4.0)).ceil() as i64 - 1;
    Some(LabanDirection::Cell(
        Azimuth::ALL[k.rem_euclid(8) as usize],
        level,
    ))
}

/// Angular distance (rad) from direction `v` to the boundary of `cell`, when `v` lies in it; 0
/// when it does not. A lower bound for `Cell` symbols (meridian boundaries are taken as whole
/// half great circles), exact for the places.
pub fn margin(v: &Vec3, cell: LabanDirection) -> f64 {
    if classify(v) != Some(cell) {
        return 0.0;
    }
    let Some((theta, phi)) = spherical(v) else {
        return 0.0;
    };
    let d = PI / 8.0;
    match cell {
        LabanDirection::PlaceHigh => d - theta,
        LabanDirection::PlaceLow => theta - 7.0 * d,
        LabanDirection::Cell(a, l) => {
            let (lo, hi) = l.band();
            let to_meridian = |boundary: f64| {
                let delta = wrap(phi - boundary);
                if delta.abs() <= PI / 2.0 {
                    (theta.sin() * delta.sin().abs()).clamp(0.0, 1.0).asin()
                } else {
                    theta.min(PI - theta)
                }
            };
            (theta - lo)
                .min(hi - theta)
                .min(to_meridian(a.angle() - d))
                .min(to_meridian(a.angle() + d))
        }
    }
}

fn wrap(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w <= -PI {
        w + 2.0 * PI
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_symbol_vector_classifies_as_itself() {
        let all = LabanDirection::all();
        assert_eq!(all.len(), 26);
        for d in all {
            assert_eq!(classify(&d.vector()), Some(d), "{}", d.text());
        }
    }

    #[test]
    fn bin_edges_follow_the_table() {
        use LabanDirection::Cell;
        let at = |theta: f64, phi: f64| {
            let (t, p) = (theta.to_radians(), phi.to_radians());
            classify(&Vec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())).unwrap()
        };
        assert_eq!(at(22.4, 0.0), LabanDirection::PlaceHigh);
        assert_eq!(at(67.4, 22.4), Cell(Azimuth::Forward, Level::High));
        assert_eq!(at(67.6, 22.6), Cell(Azimuth::LeftForward, Level::Normal));
        assert_eq!(at(120.0, -100.0), Cell(Azimuth::Right, Level::Low));
        assert_eq!(at(90.0, 179.0), Cell(Azimuth::Backward, Level::Normal));
        assert_eq!(at(90.0, -170.0), Cell(Azimuth::Backward, Level::Normal));
        assert_eq!(at(157.6, 50.0), LabanDirection::PlaceLow);
        assert_eq!(classify(&Vec3::zeros()), None);
    }

    #[test]
    fn the_three_spellings() {
        let d = LabanDirection::Cell(Azimuth::LeftForward, Level::Normal);
        assert_eq!(d.name(), "left_forward_normal");
        assert_eq!(d.ites_label(), "leftforward_middle");
        assert_eq!(d.text(), "left forward middle");
        assert_eq!(LabanDirection::PlaceLow.ites_label(), "place_low");
        assert_eq!(LabanDirection::PlaceHigh.text(), "place high");
        assert_eq!(LabanDirection::parse(&d.ites_label()), Some(d));
    }
}
