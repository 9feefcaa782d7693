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
//! `--only NAME` keeps one robot or one example. `--time N` instead times N whole compiles of
//! each with and without its clauses (median CPU time of this thread; use a release build).

use lfoc::check;
use lfoc::library::Library;
use lfoc::lower::pipeline::{expand_stage, rank_grasps, search, with_target_hand, Ends};
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::syntax;
use lfoc::world::DiskWorld;

/// CPU time of this thread so far (`/proc/thread-self/schedstat`); zero off Linux.
fn cpu() -> std::time::Duration {
    #[allow(clippy::disallowed_methods)] // a benchmark reads the kernel's clock, not a program
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").unwrap_or_default();
    let ns: u64 = text
        .split_whitespace()
        .next()
        .and_then(|n| n.parse().ok())
        .unwrap_or(0);
    std::time::Duration::from_nanos(ns)
}

/// `source` with every ` laban(...)` clause removed.
fn without_laban(source: &str) -> String {
    let mut out = String::new();
    let mut rest = source;
    while let Some(k) = rest.find(" laban(") {
        out.push_str(&rest[..k]);
        rest = &rest[k + rest[k..].find(')').expect("closed") + 1..];
    }
    out + rest
}

/// `--time N`: the median CPU time of N whole compiles (`compile_with`, JSON written) of each
/// demonstration with and without its clauses, per robot.
fn time(runs: usize) {
    use lfoc::lower::pipeline::{compile_with, Options};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    println!("median CPU ms of {runs} compiles: with clauses, without, ratio");
    for robot in ["fetch", "nextage"] {
        let target = Target::load(&DiskWorld, robot).expect("target");
        let mut r = Retargeter::new(target).expect("chain");
        for example in ["place_on_plate", "shelf"] {
            #[allow(clippy::disallowed_methods)] // a benchmark reads the repository's examples
            let source =
                std::fs::read_to_string(root.join(format!("examples/{example}.lfo"))).unwrap();
            let mut medians = Vec::new();
            for text in [source.clone(), without_laban(&source)] {
                let mut cpus = Vec::new();
                for _ in 0..runs {
                    let before = cpu();
                    match compile_with(&text, &mut r, &Options::default()) {
                        Ok(out) => {
                            let _ = out.text();
                            cpus.push(cpu().saturating_sub(before));
                        }
                        Err(_) => break,
                    }
                }
                cpus.sort();
                medians.push(cpus.get(runs / 2).map(|d| d.as_secs_f64() * 1e3));
            }
            let show =
                |m: Option<f64>| m.map_or("does not lower".to_string(), |m| format!("{m:.1} ms"));
            let ratio = match (medians[0], medians[1]) {
                (Some(a), Some(b)) => format!("{:+.0}%", (a / b - 1.0) * 100.0),
                _ => "-".to_string(),
            };
            println!(
                "{robot} {example}: {}, {}, {ratio}",
                show(medians[0]),
                show(medians[1])
            );
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(n) = args
        .iter()
        .position(|a| a == "--time")
        .and_then(|i| args.get(i + 1))
    {
        time(n.parse().expect("--time N"));
        return;
    }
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
            let before = cpu();
            let ranks = rank_grasps(&mut retargeter, &plan);
            println!(
                "{robot} {example}: ranking the grasp candidates {:.1} ms CPU",
                cpu().saturating_sub(before).as_secs_f64() * 1e3
            );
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
                let t0 = cpu();
                let chosen = search(program, &mut retargeter, &plan, &ends, 96, order);
                let elapsed = cpu().saturating_sub(t0);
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
                    "{robot} {example} {how} ({}, search {:.0} ms CPU): {}",
                    chosen.choice.describe(&plan),
                    elapsed.as_secs_f64() * 1e3,
                    readings.join("; ")
                );
            }
        }
    }
}
