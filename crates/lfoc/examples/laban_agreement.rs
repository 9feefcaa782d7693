//! How close the compiled arm comes to the demonstrated Labanotation, with and without the
//! ranking of grasp candidates by the demonstrated posture (issue 16, item 1):
//! `cargo run -p lfoc --example laban_agreement [--scores]`.
//!
//! For both seed demonstrations (examples/place_on_plate.lfo, examples/shelf.lfo) on both
//! bundled robots, the lowering search runs twice on the same hand plan: over each grasp's
//! candidates in the expansion's order (`pipeline::search` with no ranking: what lfoc did
//! before) and in the posture ranking's (`pipeline::rank_grasps`, what `lfoc compile` does).
//! Each prints, per task with a Labanotation, the symbol each limb reaches, its angle from the
//! demonstrated one and whether it is in the cell, and the grasp candidates lowered. With
//! `--scores`, each grasp's candidates and their scores are listed too; `--laban UPPER,FORE`
//! replaces the first clause by another pair (symbol names as `lfoc robot` prints them), and
//! `--only NAME` keeps one robot or one example.

use lfoc::check;
use lfoc::library::Library;
use lfoc::lower::pipeline::{expand_stage, rank_grasps, search, with_target_hand, Ends};
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::syntax;
use lfoc::world::DiskWorld;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scores = args.iter().any(|a| a == "--scores");
    // `--laban UPPER,FORE` (symbol names): the first clause replaced, to try another posture.
    let laban = args
        .iter()
        .position(|a| a == "--laban")
        .and_then(|i| args.get(i + 1))
        .map(|pair| {
            let (u, f) = pair.split_once(',').expect("--laban UPPER,FORE");
            let text = |s: &str| {
                lfoc::laban::LabanDirection::parse(s)
                    .expect("a symbol")
                    .text()
            };
            format!("laban(upper: {}, fore: {})", text(u), text(f))
        });
    let only: Option<&str> = args
        .iter()
        .position(|a| a == "--only")
        .and_then(|i| args.get(i + 1))
        .map(|s| s.as_str());
    let library = Library::standard();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for robot in ["fetch", "nextage"] {
        let target = Target::load(&DiskWorld, robot).expect("target");
        let mut retargeter = Retargeter::new(target).expect("chain");
        for example in ["place_on_plate", "shelf"] {
            if only.is_some_and(|o| o != robot && o != example) {
                continue;
            }
            #[allow(clippy::disallowed_methods)] // a benchmark reads the repository's examples
            let mut source =
                std::fs::read_to_string(root.join(format!("examples/{example}.lfo"))).unwrap();
            if let Some(clause) = &laban {
                let k = source.find("laban(").expect("a laban clause");
                let close = k + source[k..].find(')').expect("closed") + 1;
                source.replace_range(k..close, clause);
            }
            let (program, _) = syntax::parse(&source, &library);
            let checked = check::check(&source, &program, &library, check::Options::default());
            let program = checked.program.expect("checks");
            let (substituted, _) = with_target_hand(&program, retargeter.target());
            let program = substituted.as_ref().unwrap_or(&program);
            let plan = expand_stage(program, retargeter.target()).expect("expands");
            let ends = Ends::home(retargeter.target());
            let ranks = rank_grasps(&mut retargeter, &plan);
            if scores {
                for (g, r) in ranks.iter().enumerate() {
                    for &k in &r.order {
                        let grasp = &plan.grasps[g];
                        println!(
                            "  {robot} {example} grasp {g} candidate {k} (roll {:.0}°, tilt {:.0}°, \
                             lift {:.3}): {:?}",
                            grasp.angles[k].to_degrees(),
                            grasp.tilts[k].to_degrees(),
                            grasp.lifts[k],
                            r.scores[k].map(|s| (
                                s.outside,
                                (s.cost * 1e3).round() / 1e3,
                                s.angles.0.to_degrees().round(),
                                s.angles.1.to_degrees().round(),
                                s.achieved.0.map(|d| d.name()),
                                s.achieved.1.map(|d| d.name())
                            ))
                        );
                    }
                }
            }
            for (how, order) in [("expansion order", &[][..]), ("posture ranked", &ranks[..])] {
                let t0 = std::time::Instant::now();
                let chosen = search(program, &mut retargeter, &plan, &ends, 96, order);
                let elapsed = t0.elapsed();
                let Ok(chosen) = chosen else {
                    println!("{robot} {example} {how}: does not compile");
                    continue;
                };
                let readings: Vec<String> = chosen
                    .path
                    .laban
                    .iter()
                    .map(|a| {
                        let limb = |r: &lfoc::robot::laban::LimbReading| {
                            format!(
                                "{} {:.1}° {}",
                                r.achieved.map_or("-".to_string(), |d| d.name()),
                                r.angle.to_degrees(),
                                if r.in_cell() { "in" } else { "out" }
                            )
                        };
                        format!(
                            "task {}: upper {} | fore {}",
                            a.origin.index,
                            limb(&a.upper_arm),
                            limb(&a.forearm)
                        )
                    })
                    .collect();
                println!(
                    "{robot} {example} {how} ({}, {:.0} ms): {}",
                    chosen.choice.describe(&plan),
                    elapsed.as_secs_f64() * 1e3,
                    readings.join("; ")
                );
            }
        }
    }
}
