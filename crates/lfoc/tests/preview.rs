//! The preview page (`lfoc preview`, `lfoc compile --preview`; docs/preview.md) for each seed
//! demonstration on each bundled robot.
//!
//! Cheap, always: the page is one self-contained file (no URL outside the vendored libraries'
//! own texts, no `src`/`href`, within the size bound), the same input gives the same bytes, the
//! embedded trajectory is exactly what `lfoc compile` prints, and the command line writes the
//! same page as the library.
//!
//! In a real browser, when Node and Chromium are installed (`tests/browser/drive.mjs` here drives
//! Debian's `chromium` over the DevTools protocol): no console error, no failed request and no
//! request but the file itself; a first frame drawn (its time printed, not bounded: speeds are
//! measured, not asserted in tests; docs/preview.md has the figures); screenshots at
//! three instants that differ where the arm moves and nowhere else, with the robot and the
//! table drawn; the slider, the play button and a click on a task do what they say. The
//! screenshots are left under `target/tmp/preview/` to look at. Without Chromium or Node the
//! test says it was skipped, and fails when `CI` is set.
//!
//! Tests read and write files directly; the core reads through `World`.
#![allow(clippy::disallowed_methods)]

use std::path::PathBuf;
use std::process::Command;

use lfoc::lower::pipeline::{compile_with, Options, Output};
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::world::DiskWorld;

const DEMOS: [&str; 2] = ["place_on_plate", "shelf"];
const ROBOTS: [&str; 2] = ["fetch", "nextage"];
/// The issue's bound on a seed demonstration's page.
const MAX_PAGE_BYTES: usize = 3_000_000;

fn repo() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// The example's path as the page names it (relative to the repository root).
fn example(demo: &str) -> String {
    format!("examples/{demo}.lfo")
}

/// `demo` compiled on `robot`: the source, the target and the output.
fn compiled(demo: &str, robot: &str) -> (String, Target, Output) {
    let source = std::fs::read_to_string(repo().join(example(demo))).expect("example readable");
    let target = Target::load(&DiskWorld, robot).expect("bundled target");
    let mut retargeter = Retargeter::new(target.clone()).expect("bundled chain");
    let output = compile_with(&source, &mut retargeter, &Options::default())
        .unwrap_or_else(|d| panic!("{demo} on {robot} does not compile: {d:?}"));
    (source, target, output)
}

/// The preview page of `demo` on `robot`, from the library.
fn page(demo: &str, robot: &str) -> String {
    let (source, target, output) = compiled(demo, robot);
    lfoc::preview::page_of(
        &example(demo),
        &source,
        &target,
        &output,
        &Options::default(),
    )
    .unwrap_or_else(|d| panic!("{demo} on {robot}: no preview: {d:?}"))
}

/// The embedded `lfoc.preview/1` document.
fn document(page: &str) -> serde_json::Value {
    let open = r#"<script type="application/json" id="lfoc-preview">"#;
    let start = page.find(open).expect("the document's script element") + open.len();
    let end = start + page[start..].find("</script>").expect("its end");
    serde_json::from_str(&page[start..end]).expect("the document is JSON")
}

fn vendored(name: &str) -> String {
    std::fs::read_to_string(repo().join("crates/lfoc-preview/src/vendor").join(name))
        .expect("vendored file")
}

/// Every `http://` or `https://` in `text`, with what follows up to a quote or space.
fn urls(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    for scheme in ["http://", "https://"] {
        for (i, _) in text.match_indices(scheme) {
            let rest = &text[i..];
            let end = rest.find(['"', '\'', ' ', ')', '`']).unwrap_or(rest.len());
            found.push(rest[..end].to_string());
        }
    }
    found
}

#[test]
fn each_page_is_self_contained_deterministic_and_within_the_size_bound() {
    let three = vendored("three.min.js");
    let uplot = vendored("uPlot.iife.min.js");
    for demo in DEMOS {
        for robot in ROBOTS {
            let page = page(demo, robot);
            assert!(
                page.len() <= MAX_PAGE_BYTES,
                "{demo} on {robot}: {} bytes, over the {MAX_PAGE_BYTES} bound",
                page.len()
            );
            assert_eq!(
                page,
                self::page(demo, robot),
                "{demo} on {robot}: not deterministic"
            );
            // The libraries are embedded whole; outside them the page names no URL at all, and
            // what they name is a namespace or a banner, never something loaded.
            assert!(page.contains(&three) && page.contains(&uplot));
            let own = page.replace(&three, "").replace(&uplot, "");
            assert_eq!(urls(&own), Vec::<String>::new(), "{demo} on {robot}");
            for url in urls(&three).into_iter().chain(urls(&uplot)) {
                assert!(
                    url == "http://www.w3.org/1999/xhtml"
                        || url.starts_with("https://github.com/leeoniya/uPlot"),
                    "a vendored library names {url}"
                );
            }
            for attribute in [" src=", " href=", "url(", "@import"] {
                assert!(
                    !own.contains(attribute),
                    "{demo} on {robot}: the page has {attribute}"
                );
            }
            let doc = document(&page);
            assert_eq!(doc["format"], "lfoc.preview/1");
            let points = doc["trajectory"]["points"].as_array().unwrap().len();
            for track in doc["tracks"].as_array().unwrap() {
                if let Some(poses) = track["poses"].as_array() {
                    assert_eq!(poses.len(), 7 * points, "{}", track["name"]);
                }
            }
            for kind in ["scene", "robot"] {
                let series = &doc["clearance"][kind];
                for key in ["distance", "exact", "pair"] {
                    assert_eq!(
                        series[key].as_array().unwrap().len(),
                        points,
                        "{kind}.{key}"
                    );
                }
            }
            let kinds: Vec<&str> = doc["bodies"]
                .as_array()
                .unwrap()
                .iter()
                .map(|b| b["kind"].as_str().unwrap())
                .collect();
            for kind in ["link", "hand", "surface", "object"] {
                assert!(kinds.contains(&kind), "{demo} on {robot}: no {kind} drawn");
            }
        }
    }
}

/// The embedded trajectory is `lfoc compile`'s output, byte for byte; the command line writes
/// the library's page, from `lfoc preview` and from `lfoc compile --preview` alike.
#[test]
fn the_command_line_writes_the_page_and_embeds_the_compiled_trajectory() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("preview-cli");
    std::fs::create_dir_all(&dir).unwrap();
    let lfoc = env!("CARGO_BIN_EXE_lfoc");
    let (demo, robot) = ("shelf", "nextage");
    let from_preview = dir.join("preview.html");
    let from_compile = dir.join("compile.html");
    let trajectory = dir.join("trajectory.json");
    let status = Command::new(lfoc)
        .current_dir(repo())
        .args(["preview", "--target", robot, &example(demo), "-o"])
        .arg(&from_preview)
        .status()
        .unwrap();
    assert!(status.success());
    let status = Command::new(lfoc)
        .current_dir(repo())
        .args(["compile", "--target", robot, &example(demo), "-o"])
        .arg(&trajectory)
        .arg("--preview")
        .arg(&from_compile)
        .status()
        .unwrap();
    assert!(status.success());
    let expected = page(demo, robot);
    assert_eq!(std::fs::read_to_string(&from_preview).unwrap(), expected);
    assert_eq!(std::fs::read_to_string(&from_compile).unwrap(), expected);
    let printed = std::fs::read_to_string(&trajectory).unwrap();
    let doc = document(&expected);
    let embedded: serde_json::Value = serde_json::from_str(&printed).unwrap();
    assert_eq!(doc["trajectory"], embedded);
    assert!(
        expected.contains(printed.trim_end()),
        "not embedded verbatim"
    );
}

/// The clearance curve is the check's own measurement, both ways: at the instant the check
/// reports a segment's minimum, `clearance_at` finds a pair at that distance or closer (it looks
/// at every pair at once, the check at the pairs due then); and at every point of the page inside
/// a segment, the curve is no lower than the check's minimum less `REPORT_TOLERANCE` (the
/// check's minimum is the true one within that tolerance, over the same pairs).
/// (demo, robot) whose sampled clearance curve goes below what the collision check over time
/// reported for the segment, with why; the test fails when a listed case agrees again (remove it
/// here). Empty since the surfaces cut at the robot's stand are measured as quarter-spaces
/// (`collision/parry.rs`): against the 100 m box that stood for them, GJK returned metres for
/// millimetres beside Fetch's base, and the check skipped past the hand 1.6 mm in the table on
/// shelf's planned start transit.
const KNOWN_DISAGREEING: &[(&str, &str)] = &[];

#[test]
fn the_clearance_curve_agrees_with_the_check() {
    use lfoc::collision::{
        clearance_at, segment_end_times, CollisionWorld, RobotModel, Timeline, REPORT_TOLERANCE,
    };
    for demo in DEMOS {
        for robot in ROBOTS {
            let (source, target, output) = compiled(demo, robot);
            let library = lfoc::library::Library::standard();
            let (ast, _) = lfoc::syntax::parse(&source, &library);
            let checked = lfoc::check::check(&source, &ast, &library, Default::default());
            let program = checked.program.unwrap();
            let (path, trajectory) = (output.path.unwrap(), output.trajectory.unwrap());
            let world = CollisionWorld::new(&program.scene).unwrap();
            let segments: Vec<usize> = path.points.iter().map(|p| p.segment).collect();
            let ends = segment_end_times(
                output.plan.segments.len(),
                &segments,
                trajectory.waypoint_times(),
            );
            let timeline = Timeline::from_plan(&program, &output.plan, &ends, &world).unwrap();
            let model = RobotModel::new(&target).unwrap();
            let report = output.clearance.unwrap();
            let name = format!("{demo} on {robot}");
            let mut at_minima = 0;
            for c in &report.segments {
                let (Some(reported), true) = (c.distance, c.exact) else {
                    continue;
                };
                let iv = &timeline.intervals[c.segment];
                if !(iv.start <= c.time && c.time < iv.end) {
                    continue; // at a junction the instant belongs to the next segment
                }
                let at = clearance_at(&world, &model, &trajectory, &timeline, &[c.time]).unwrap();
                let closest = at[0].closest().expect("a pair is checked");
                assert!(
                    closest.distance <= reported + 1e-12,
                    "{name} segment {}: the curve has {} m at {} s, the check {reported} m",
                    c.segment,
                    closest.distance,
                    c.time
                );
                at_minima += 1;
            }
            assert!(at_minima >= 3, "{name}: only {at_minima} minima compared");
            // Every point of the page, against its segment's minimum.
            let times: Vec<f64> = trajectory
                .knots(lfoc::emit::SAMPLE_DT)
                .iter()
                .map(|k| k.time)
                .collect();
            let curve = clearance_at(&world, &model, &trajectory, &timeline, &times).unwrap();
            let mut points = 0;
            let known = KNOWN_DISAGREEING.contains(&(demo, robot));
            let mut disagrees = false;
            for (&t, at) in times.iter().zip(&curve) {
                let iv = timeline.interval_at(t).unwrap();
                let c = &report.segments[iv.segment];
                let (Some(reported), true, Some(sample)) = (c.distance, c.exact, at.closest())
                else {
                    continue;
                };
                if !sample.exact {
                    continue; // a bound, at least EXACT_RANGE: far from any minimum
                }
                if known && sample.distance < reported - REPORT_TOLERANCE {
                    disagrees = true;
                    continue;
                }
                assert!(
                    sample.distance >= reported - REPORT_TOLERANCE,
                    "{name} at {t} s (segment {}): the curve has {} m between {} and {}, \
                     below the check's minimum {reported} m less the tolerance",
                    iv.segment,
                    sample.distance,
                    sample.pair.0,
                    sample.pair.1
                );
                points += 1;
            }
            assert!(
                points > times.len() / 2,
                "{name}: only {points} points compared"
            );
            assert!(
                !known || disagrees,
                "{name}: the curve agrees with the check now; remove it from KNOWN_DISAGREEING"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// In the browser.

/// Chromium and Node, or why the browser test cannot run.
fn browser() -> Result<(PathBuf, PathBuf), String> {
    let find = |names: &[&str]| -> Option<PathBuf> {
        let path = std::env::var_os("PATH")?;
        names.iter().find_map(|name| {
            std::env::split_paths(&path)
                .map(|d| d.join(name))
                .find(|p| p.is_file())
        })
    };
    let chromium = std::env::var_os("LFOC_CHROMIUM")
        .map(PathBuf::from)
        .or_else(|| find(&["chromium", "chromium-browser"]))
        .ok_or("no chromium on PATH (Debian: apt-get install -y chromium)")?;
    let node = find(&["node"]).ok_or("no node on PATH")?;
    Ok((chromium, node))
}

#[test]
fn each_page_draws_moves_and_answers_in_headless_chromium() {
    let (chromium, node) = match browser() {
        Ok(found) => found,
        Err(why) => {
            assert!(
                std::env::var_os("CI").is_none(),
                "the browser test must run in CI: {why}"
            );
            eprintln!("SKIPPED: the preview browser test did not run: {why}");
            return;
        }
    };
    let driver = repo().join("crates/lfoc/tests/browser/drive.mjs");
    let mut first_frames = Vec::new();
    for demo in DEMOS {
        for robot in ROBOTS {
            let name = format!("{demo}-{robot}");
            let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
                .join("preview")
                .join(&name);
            std::fs::create_dir_all(&dir).unwrap();
            let html = dir.join("page.html");
            std::fs::write(&html, page(demo, robot)).unwrap();
            let out = Command::new(&node)
                .arg(&driver)
                .arg("--chromium")
                .arg(&chromium)
                .arg("--page")
                .arg(&html)
                .arg("--out")
                .arg(&dir)
                .output()
                .expect("node runs");
            let stdout = String::from_utf8_lossy(&out.stdout);
            let report: serde_json::Value =
                serde_json::from_str(stdout.trim()).unwrap_or_else(|e| {
                    panic!(
                        "{name}: no report ({e}): {stdout}\n{}",
                        String::from_utf8_lossy(&out.stderr)
                    )
                });
            judge(&name, &report);
            first_frames.push((name, report["firstFrameMs"].as_f64().unwrap()));
            eprintln!("{}: screenshots in {}", first_frames.len(), dir.display());
        }
    }
    eprintln!("first frame (ms from navigation): {first_frames:?}");
}

/// What a page must have done in the browser (see the module doc).
fn judge(name: &str, r: &serde_json::Value) {
    assert!(r["fatal"].is_null(), "{name}: {}", r["fatal"]);
    let empty = |key: &str| r[key].as_array().is_some_and(|a| a.is_empty());
    assert!(
        empty("consoleErrors"),
        "{name}: console errors {}",
        r["consoleErrors"]
    );
    assert!(
        empty("failedRequests"),
        "{name}: failed requests {}",
        r["failedRequests"]
    );
    assert!(
        empty("foreignRequests"),
        "{name}: requests {}",
        r["foreignRequests"]
    );
    let first = r["firstFrameMs"].as_f64().unwrap();
    // Drawn, and when: the time is printed, not bounded here (speeds are measured, not asserted
    // in tests; a page that stalls never becomes ready, which drive.mjs reports as fatal).
    assert!(
        first.is_finite() && first > 0.0,
        "{name}: no first frame ({first} ms)"
    );
    for shot in r["shots"].as_array().unwrap() {
        let fraction = |key: &str| shot[key].as_f64().unwrap_or(0.0);
        assert!(
            fraction("robot") > 0.2,
            "{name} at {} s: the robot's rectangle is background ({shot})",
            shot["time"]
        );
        assert!(
            fraction("table") > 0.4,
            "{name} at {} s: the table's rectangle is background ({shot})",
            shot["time"]
        );
    }
    for (k, change) in r["armChange"].as_array().unwrap().iter().enumerate() {
        let change = change.as_f64().unwrap();
        assert!(
            change > 0.03,
            "{name}: screenshots {k} and {} barely differ where the arm moves ({change})",
            k + 1
        );
    }
    assert!(
        r["cornerChange"].as_f64().unwrap() < 0.001,
        "{name}: a corner of the view changed between screenshots"
    );
    let duration = r["duration"].as_f64().unwrap();
    let (want, got) = (
        r["slider"]["expected"].as_f64().unwrap(),
        r["slider"]["got"].as_f64().unwrap(),
    );
    assert!(
        (want - got).abs() <= 0.02 * duration,
        "{name}: a click at 75 % of the slider went to {got} s, not {want} s"
    );
    assert_eq!(r["play"]["playing"], true, "{name}: play did not play");
    assert!(
        r["play"]["advanced"].as_f64().unwrap() > 0.1,
        "{name}: 600 ms of play moved time by {} s",
        r["play"]["advanced"]
    );
    let task = &r["task"];
    assert!(
        (task["t"].as_f64().unwrap() - task["start"].as_f64().unwrap()).abs() < 1e-6,
        "{name}: a click on task {} went to {} s, not its start {}",
        task["index"],
        task["t"],
        task["start"]
    );
    assert_eq!(
        task["task"], task["index"],
        "{name}: the clicked task is not current"
    );
    assert_eq!(
        task["highlighted"],
        serde_json::json!([task["index"].to_string()]),
        "{name}: the task list highlights {}",
        task["highlighted"]
    );
}
