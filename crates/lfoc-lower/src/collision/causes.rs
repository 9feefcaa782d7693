//! One root cause, one diagnostic: the collisions the check finds, one per pair of bodies and
//! segment, grouped by what causes them, so that an arm passing through the waist for four
//! tasks is one error with notes saying where else it shows, not eight.
//!
//! Two rules, both on data only:
//! - **A pair's run.** Collisions of the same two bodies belong together when they are in the
//!   same task or in neighbouring segments (the overlap carries on from one segment into the
//!   next).
//! - **A cause.** Runs that share a body (the waist, against the upper arm and the elbow; the
//!   table, against the hand and what it holds) and whose segments overlap or touch are one
//!   cause: the same motion takes several bodies into the same obstacle.
//!
//! A cause of one collision is that collision's own diagnostic ([`Collision::to_diagnostic`]).

use std::collections::BTreeSet;

use lfoc_core::diag::Diagnostic;

use super::element::Body;
use super::report::Collision;
use super::CONTACT_TOLERANCE;

/// Places listed per pair in a note before "and K more".
const PLACES_SHOWN: usize = 4;
/// Pairs given a note of their own before "and K more pairs".
const PAIRS_SHOWN: usize = 4;

/// The collisions of one root cause, in time order.
#[derive(Clone, Debug, PartialEq)]
pub struct Cause<'a> {
    pub collisions: Vec<&'a Collision>,
}

fn pair_key(c: &Collision) -> (Body, Body) {
    if c.a.body <= c.b.body {
        (c.a.body.clone(), c.b.body.clone())
    } else {
        (c.b.body.clone(), c.a.body.clone())
    }
}

/// Group `list` (any order) into causes, ordered by their first instant.
pub fn causes(list: &[Collision]) -> Vec<Cause<'_>> {
    let mut order: Vec<&Collision> = list.iter().collect();
    order.sort_by(|x, y| x.time.total_cmp(&y.time).then(x.segment.cmp(&y.segment)));
    // Runs of one pair.
    let mut runs: Vec<Vec<&Collision>> = Vec::new();
    for c in order {
        let key = pair_key(c);
        let joins = runs.iter_mut().find(|run| {
            pair_key(run[0]) == key
                && run
                    .iter()
                    .any(|r| r.origin.index == c.origin.index || r.segment.abs_diff(c.segment) <= 1)
        });
        match joins {
            Some(run) => run.push(c),
            None => runs.push(vec![c]),
        }
    }
    // Runs sharing a body over overlapping or touching segments: union by repeated merging
    // (a handful of runs; quadratic is fine).
    let span = |run: &[&Collision]| {
        let lo = run.iter().map(|c| c.segment).min().unwrap_or(0);
        let hi = run.iter().map(|c| c.segment).max().unwrap_or(0);
        (lo, hi)
    };
    let bodies = |run: &[&Collision]| -> BTreeSet<Body> {
        run.iter()
            .flat_map(|c| [c.a.body.clone(), c.b.body.clone()])
            .collect()
    };
    let mut merged = true;
    while merged {
        merged = false;
        'outer: for i in 0..runs.len() {
            for j in i + 1..runs.len() {
                let (a, b) = (span(&runs[i]), span(&runs[j]));
                let touch = a.0 <= b.1 + 1 && b.0 <= a.1 + 1;
                if touch && !bodies(&runs[i]).is_disjoint(&bodies(&runs[j])) {
                    let taken = runs.remove(j);
                    runs[i].extend(taken);
                    merged = true;
                    break 'outer;
                }
            }
        }
    }
    let mut out: Vec<Cause> = runs
        .into_iter()
        .map(|mut run| {
            run.sort_by(|x, y| x.time.total_cmp(&y.time).then(x.segment.cmp(&y.segment)));
            Cause { collisions: run }
        })
        .collect();
    out.sort_by(|x, y| x.collisions[0].time.total_cmp(&y.collisions[0].time));
    out
}

impl Cause<'_> {
    /// The deepest collision of the cause (the first of equals).
    pub fn deepest(&self) -> &Collision {
        self.collisions
            .iter()
            .copied()
            .reduce(|best, c| if c.depth > best.depth { c } else { best })
            .expect("a cause has a collision")
    }

    /// The cause as one diagnostic on the task where it starts: its first collision names the
    /// two bodies and the instant, the deepest overlap of the cause its depth; every other task
    /// it shows in gets a label, and each pair a note with its segments and times.
    pub fn to_diagnostic(&self) -> Diagnostic {
        let first = self.collisions[0];
        if self.collisions.len() == 1 {
            return first.to_diagnostic();
        }
        let deepest = self.deepest();
        let segments: BTreeSet<usize> = self.collisions.iter().map(|c| c.segment).collect();
        let mut tasks: Vec<usize> = Vec::new();
        for c in &self.collisions {
            if !tasks.contains(&c.origin.index) {
                tasks.push(c.origin.index);
            }
        }
        let mut d = Diagnostic::error(
            "lfoc::collision::contact",
            format!(
                "{} collides with {} at t = {:.3} s, and the same cause shows in {} segments of \
                 {} task{} (deepest penetration {:.4} m, {} with {} at t = {:.3} s)",
                first.a,
                first.b,
                first.time,
                segments.len(),
                tasks.len(),
                if tasks.len() == 1 { "" } else { "s" },
                deepest.depth,
                deepest.a,
                deepest.b,
                deepest.deepest_time,
            ),
        )
        .with_label(
            first.origin.span,
            format!("the motion of this task ({}) collides", first.label),
        );
        for &task in &tasks[1..] {
            let here: Vec<&&Collision> = self
                .collisions
                .iter()
                .filter(|c| c.origin.index == task)
                .collect();
            let depth = here.iter().map(|c| c.depth).fold(0.0, f64::max);
            let labels: Vec<&str> = here.iter().map(|c| c.label.as_str()).collect();
            let mut unique = labels.clone();
            unique.dedup();
            d = d.with_label(
                here[0].origin.span,
                format!("and this one ({}), up to {:.4} m", unique.join(", "), depth),
            );
        }
        // One note per pair, in order of first appearance.
        let mut pairs: Vec<(Body, Body)> = Vec::new();
        for c in &self.collisions {
            let k = pair_key(c);
            if !pairs.contains(&k) {
                pairs.push(k);
            }
        }
        for key in pairs.iter().take(PAIRS_SHOWN) {
            let of: Vec<&&Collision> = self
                .collisions
                .iter()
                .filter(|c| &pair_key(c) == key)
                .collect();
            let places: Vec<String> = of
                .iter()
                .take(PLACES_SHOWN)
                .map(|c| {
                    format!(
                        "segment {} {} from t = {:.3} s, {:.4} m deep at t = {:.3} s",
                        c.segment, c.label, c.time, c.depth, c.deepest_time
                    )
                })
                .collect();
            let more = match of.len().saturating_sub(PLACES_SHOWN) {
                0 => String::new(),
                1 => "; and 1 more segment".to_string(),
                k => format!("; and {k} more segments"),
            };
            d = d.with_note(format!(
                "{} with {}: {}{more}",
                of[0].a,
                of[0].b,
                places.join("; ")
            ));
        }
        if pairs.len() > PAIRS_SHOWN {
            let k = pairs.len() - PAIRS_SHOWN;
            d = d.with_note(format!(
                "and {k} more pair{} of bodies in the same segments",
                if k == 1 { "" } else { "s" }
            ));
        }
        d.with_note(format!(
            "overlaps up to {CONTACT_TOLERANCE} m are treated as contact"
        ))
        .with_help(
            "add via points that keep the hand and what it holds clear of the obstacle, or \
             change the approach direction; the first task named is where the motion first \
             reaches the obstacle",
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::element::Named;
    use lfoc_check::checked::TaskOrigin;
    use lfoc_core::span::Span;

    fn link(name: &str) -> Named {
        Named {
            body: Body::Link(name.to_string()),
            name: name.to_string(),
        }
    }

    fn hit(a: &str, b: &str, segment: usize, task: usize, time: f64, depth: f64) -> Collision {
        Collision {
            time,
            deepest_time: time,
            depth,
            a: link(a),
            b: link(b),
            segment,
            label: format!("task{task}:step"),
            origin: TaskOrigin {
                index: task,
                span: Span::new(10 * task, 10 * task + 5),
                line: task + 1,
            },
        }
    }

    #[test]
    fn one_pair_across_neighbouring_segments_is_one_cause() {
        let list = vec![
            hit("WAIST", "ARM1", 3, 2, 3.3, 0.009),
            hit("WAIST", "ARM1", 4, 3, 4.2, 0.010),
            hit("WAIST", "ARM1", 5, 3, 5.0, 0.012),
        ];
        let c = causes(&list);
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].collisions.len(), 3);
        assert_eq!(c[0].deepest().segment, 5);
        let d = c[0].to_diagnostic();
        assert!(d.message.contains("3 segments of 2 tasks"), "{}", d.message);
        assert_eq!(d.labels.len(), 2);
    }

    #[test]
    fn pairs_sharing_a_body_in_the_same_segments_are_one_cause() {
        let list = vec![
            hit("WAIST", "ARM1", 3, 2, 3.3, 0.009),
            hit("WAIST", "ARM2", 3, 2, 3.7, 0.010),
            hit("WAIST", "ARM2", 4, 3, 4.2, 0.010),
        ];
        assert_eq!(causes(&list).len(), 1);
    }

    #[test]
    fn separate_causes_stay_separate() {
        // Another pair with no body in common, and the same pair again four segments later in
        // another task.
        let list = vec![
            hit("WAIST", "ARM1", 1, 0, 1.0, 0.009),
            hit("hand", "box", 1, 0, 1.1, 0.004),
            hit("WAIST", "ARM1", 6, 4, 6.0, 0.009),
        ];
        let c = causes(&list);
        assert_eq!(c.len(), 3);
        // A cause of one collision is that collision's own diagnostic.
        assert_eq!(c[0].to_diagnostic(), list[0].to_diagnostic());
    }
}
