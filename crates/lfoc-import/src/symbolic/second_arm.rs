//! Dual-arm plans: which steps need the second arm.

use std::collections::BTreeMap;

use super::hand_key;
use super::object_of;
use crate::plan::{Kind, Plan};
use lfoc_core::diag::Diagnostic;
use lfoc_syntax::ast::Laterality;

/// A plan that uses both arms (dual-arm ChatGPT plans): lfoc compiles one arm, the
/// program's `hand`, so every step of the other hand needs the second arm. One warning per run
/// of consecutive steps of the other hand, naming its steps and what the program's hand holds
/// meanwhile (when it holds something, the two arms are needed at once).
pub fn second_arm(plan: &Plan, program_hand: Laterality) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let mut held: BTreeMap<u8, String> = BTreeMap::new();
    let mut run: Vec<(usize, Option<String>)> = Vec::new();
    let mut other = None;
    let flush = |run: &mut Vec<(usize, Option<String>)>,
                 other: Option<Laterality>,
                 out: &mut Vec<Diagnostic>| {
        let (Some(hand), Some((first, holding))) = (other, run.first().cloned()) else {
            return;
        };
        let steps: Vec<String> = run
            .iter()
            .map(|(i, _)| plan.tasks[*i].step.index.to_string())
            .collect();
        let t = &plan.tasks[first].step;
        let at_once = match holding {
            Some(o) => format!(", while the {} hand holds `{o}`", program_hand.as_str()),
            None => String::new(),
        };
        out.push(
            Diagnostic::warning(
                crate::error::SECOND_ARM,
                format!(
                    "step {} `{}` needs the second arm: the {} hand does step{} {}{at_once}",
                    t.index,
                    t.action,
                    hand.as_str(),
                    if steps.len() == 1 { "" } else { "s" },
                    steps.join(", ")
                ),
            )
            .with_note(t.describe())
            .with_note(format!(
                "the program is for one arm, the {} hand; each task of the {} hand carries \
                 `hand {}`, but dual-arm programs do not compile yet",
                program_hand.as_str(),
                hand.as_str(),
                hand.as_str()
            ))
            .with_help("compile the steps of each arm as a program of its own, or wait for dual-arm support"),
        );
        run.clear();
    };
    for (index, t) in plan.tasks.iter().enumerate() {
        let mine = t.hand.is_none() || t.hand == Some(program_hand);
        if mine {
            flush(&mut run, other, &mut out);
        } else {
            other = t.hand;
            run.push((index, held.get(&hand_key(Some(program_hand))).cloned()));
        }
        match t.kind {
            Kind::Grasp => {
                held.insert(hand_key(t.hand), object_of(t).unwrap_or_default());
            }
            Kind::Release => {
                held.remove(&hand_key(t.hand));
            }
            _ => {}
        }
    }
    flush(&mut run, other, &mut out);
    out
}
