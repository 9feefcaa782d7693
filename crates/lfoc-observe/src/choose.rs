//! The names a task acts on, from the words and the geometry together.
//!
//! Recognition (`recognise::mentioned`) gives the scene names the utterance says, partial
//! names and synonyms included, with ties kept ("the board" of a shelf with two). Geometry then
//! decides what the words leave open, and overrides what it contradicts:
//!
//! - **The grasped object** is the graspable item whose grasp point the task's hand stops at
//!   when the grasp ends. Of the items the words name, the nearest to that hand is taken; when
//!   the hand stops within [`AT_HAND`] of another item and the named one is more than
//!   [`DISAGREE`] further away, geometry wins and a warning says so.
//! - **The landing place** of a place is the item whose top the held object's bottom reaches
//!   at the end of the place: the hand's end position plus the hand-to-object offset fixed at
//!   the grasp, minus the object's half height, over the item's footprint (a plane covers
//!   everything). **Height counts**: two boards that share a centre are told apart by their
//!   tops. Of the items the words name, the one whose top is nearest the object's bottom is
//!   taken; when another item's top is within [`ON_TOP`] of it and the named one's is more
//!   than [`DISAGREE`] further, geometry wins, with a warning (a few centimetres either way are
//!   the demonstrator pressing the object down, or the scene's sizes being rounded).
//!
//! Without the geometry (an object with no `at` position, no offset), the words decide as they
//! are, first named first.

use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::Vec3;

use super::params::stop_skeleton;
use super::recognise::Recognised;
use super::scene::{ItemKind, SceneIndex, SceneItem};
use super::track::Track;

/// A hand this near an item's grasp point at the end of a grasp is at that item (m).
pub const AT_HAND: f64 = 0.10;
/// How much further (m) a named item must be than the one the geometry shows (from the hand at
/// a grasp; from the object's bottom at a place) for the geometry to override the words.
pub const DISAGREE: f64 = 0.05;
/// An object's bottom this near an item's top (m) rests on it.
pub const ON_TOP: f64 = 0.03;
/// The farthest a grasp without a named object may reach for the nearest one (m).
pub const REACH: f64 = 0.3;

/// The object a grasp acts on (module doc), with a warning when the words did not name it or
/// geometry overrode them.
pub fn grasp_object(
    track: &Track,
    r: &Recognised,
    scene: &SceneIndex,
) -> Result<(String, Option<Diagnostic>), Diagnostic> {
    let hand = stop_skeleton(track, r.segment.to)[super::hands::hand_joint(r.segment.side)];
    let distance = |i: &SceneItem| i.grasp_point().map(|p| (p - hand).norm());
    let nearest = scene
        .items
        .iter()
        .filter(|i| i.graspable())
        .filter_map(|i| Some((distance(i)?, i)))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    let named: Vec<&SceneItem> = r
        .mentioned
        .iter()
        .filter_map(|n| scene.item(n))
        .filter(|i| i.graspable())
        .collect();
    let time = r.segment.motion;
    if let Some(first) = named.first() {
        let best = named
            .iter()
            .filter_map(|i| Some((distance(i)?, *i)))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let Some((d_named, said)) = best else {
            return Ok((first.name.clone(), None));
        };
        if let Some((d_near, near)) = nearest {
            if near.name != said.name && d_near < AT_HAND && d_named - d_near > DISAGREE {
                let w = super::error::warning_words_and_geometry(
                    "grasp",
                    &said.name,
                    &near.name,
                    &format!(
                        "the {} hand stops {:.1} cm from `{}` and {:.1} cm from `{}`",
                        super::hands::side_name(r.segment.side),
                        d_near * 100.0,
                        near.name,
                        d_named * 100.0,
                        said.name
                    ),
                    time,
                );
                return Ok((near.name.clone(), Some(w)));
            }
        }
        return Ok((said.name.clone(), None));
    }
    nearest
        .filter(|(d, _)| *d < REACH)
        .map(|(d, i)| {
            let w = super::error::warning_nearest_object(&i.name, d, time);
            (i.name.clone(), Some(w))
        })
        .ok_or_else(|| super::error::no_object("grasp", &r.text, time, &scene.names()))
}

/// How far (m) the held object's bottom is from an item's top when the object's centre is at
/// `centre`; `None` when the item has no top or its footprint is elsewhere.
fn gap(item: &SceneItem, centre: Vec3, bottom: f64) -> Option<f64> {
    let top = item.top?;
    item.covers_xy(centre).then(|| (top - bottom).abs())
}

/// The landing place of a place task (module doc): the name, and a warning when geometry
/// overrode the words.
pub fn landing(
    r: &Recognised,
    scene: &SceneIndex,
    held: Option<&str>,
    end: Vec3,
    offset: Option<Vec3>,
) -> (String, Option<Diagnostic>) {
    let others = || {
        scene
            .items
            .iter()
            .filter(move |i| Some(i.name.as_str()) != held)
    };
    let named: Vec<&SceneItem> = r
        .mentioned
        .iter()
        .filter(|n| Some(n.as_str()) != held)
        .filter_map(|n| scene.item(n))
        .collect();
    // Where the held object's centre and bottom are when the place ends.
    let object = held
        .and_then(|h| scene.item(h))
        .and_then(|o| Some((offset?, o.half_height?)));
    let Some((offset, half)) = object else {
        return (by_words(&named, scene, end, held), None);
    };
    let centre = end + offset;
    let bottom = centre.z - half;
    let resting = others()
        .filter_map(|i| Some((gap(i, centre, bottom)?, i)))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    let said = named
        .iter()
        .map(|i| (gap(i, centre, bottom).unwrap_or(f64::INFINITY), *i))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    match (said, resting) {
        (Some((g_said, s)), Some((g_geo, geo))) => {
            if geo.name != s.name && g_geo <= ON_TOP && g_said - g_geo > DISAGREE {
                let why = format!(
                    "at the end of the place the object's bottom is at z = {bottom:.3} m: {:.1} cm \
                     from the top of `{}` and {} from the top of `{}`",
                    g_geo * 100.0,
                    geo.name,
                    if g_said.is_finite() {
                        format!("{:.1} cm", g_said * 100.0)
                    } else {
                        "not over".to_owned()
                    },
                    s.name
                );
                let w = super::error::warning_words_and_geometry(
                    "place",
                    &s.name,
                    &geo.name,
                    &why,
                    r.segment.motion,
                );
                (geo.name.clone(), Some(w))
            } else {
                (s.name.clone(), None)
            }
        }
        (Some((_, s)), None) => (s.name.clone(), None),
        (None, Some((g, geo))) if g <= ON_TOP => (geo.name.clone(), None),
        (None, _) => (by_words(&named, scene, end, held), None),
    }
}

/// The landing place without geometry: the first name said, else the object or fixture whose
/// position is nearest below the hand horizontally, else the first surface.
fn by_words(named: &[&SceneItem], scene: &SceneIndex, end: Vec3, held: Option<&str>) -> String {
    if let Some(first) = named.first() {
        return first.name.clone();
    }
    scene
        .items
        .iter()
        .filter(|i| Some(i.name.as_str()) != held)
        .filter(|i| matches!(i.kind, ItemKind::Object | ItemKind::Fixture))
        .filter_map(|i| {
            let p = i.position?;
            (p.z < end.z).then(|| ((p - end).xy().norm(), i.name.clone()))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, n)| n)
        .or_else(|| {
            scene
                .items
                .iter()
                .find(|i| i.kind == ItemKind::Surface)
                .map(|i| i.name.clone())
        })
        .unwrap_or_default()
}
