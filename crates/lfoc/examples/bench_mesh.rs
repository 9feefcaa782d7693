//! Mesh robots: `cargo run --release -p lfoc --example bench_mesh [RUNS]`.
//!
//! Needs `../shared/reference/robots` (the vendor URDFs and meshes, read in place). For Fetch
//! (`fetch.urdf`, STL) and Nextage (`NextageOpen.urdf`, Collada) as users' targets it reports
//! the load time with every collision mesh approximated (cold, no cache) and from an in-memory
//! cache, median of `RUNS` (default 10); then, for each seed demonstration
//! (examples/place_on_plate.lfo, examples/shelf.lfo), the collision check (`collision_stage`:
//! the collision world, the timeline and the whole trajectory against scene and robot) of the
//! trajectory lowered on the bundled robot, against the bundled primitives and against the
//! vendor's meshes (the chains are the same, `tests/vendor_robots.rs` checks the FK), median of
//! `RUNS`. One core.
#![allow(clippy::disallowed_methods)] // A benchmark writes its manifests to a temp dir.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use lfoc::check;
use lfoc::collision::Until;
use lfoc::library::Library;
use lfoc::lower::pipeline::{collision_stage, compile, Options, Request};
use lfoc::robot::meshes::{LoadOptions, MemoryCache, NoCache};
use lfoc::robot::target::Target;
use lfoc::syntax;
use lfoc::world::{DiskWorld, World};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// This thread's time on a CPU so far (/proc/thread-self/schedstat, Linux): on a loaded
/// machine the wall clock counts other processes' turns too.
fn cpu() -> Duration {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .map_or(Duration::ZERO, Duration::from_nanos)
}

fn median(mut v: Vec<Duration>) -> f64 {
    v.sort();
    v[v.len() / 2].as_secs_f64() * 1e3
}

/// The bundled manifest with `urdf` pointing at the vendor's file (as tests/vendor_robots.rs).
fn vendor_dir(root: &Path, robot: &str) -> PathBuf {
    let bundled = DiskWorld
        .read(&repo().join("robots").join(robot).join("manifest.toml"))
        .unwrap();
    let q = |p: &Path| format!("{:?}", p.to_string_lossy());
    let manifest = match robot {
        "fetch" => bundled
            .replace(
                "urdf = \"fetch.urdf\"",
                &format!(
                    "urdf = {}\nsearch_path = [{}]\nhand_links = [\"gripper_link\", \
                     \"l_gripper_finger_link\", \"r_gripper_finger_link\"]",
                    q(&root.join("fetch/fetch.urdf")),
                    q(&root.join("fetch"))
                ),
            )
            .replace(
                "\n[held]\n",
                "\n[held]\nl_gripper_finger_joint = 0.05\nr_gripper_finger_joint = 0.05\n\
                 bellows_joint = 0.0\nl_wheel_joint = 0.0\nr_wheel_joint = 0.0\n",
            ),
        _ => bundled
            .replace(
                "urdf = \"nextage.urdf\"",
                &format!("urdf = {}", q(&root.join("nextage/NextageOpen.urdf"))),
            )
            .replace(
                "\n[held]\n",
                "\n[held]\nLARM_JOINT0 = 0.010472\nLARM_JOINT1 = 0.0\nLARM_JOINT2 = -1.745329\n\
                 LARM_JOINT3 = 0.265290\nLARM_JOINT4 = 0.164061\nLARM_JOINT5 = -0.055851\n",
            )
            .replace("velocity = 1.0\n", "velocity = 0.5\n"),
    };
    let dir = std::env::temp_dir().join(format!("lfoc-bench-mesh-{robot}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("manifest.toml"), manifest).unwrap();
    dir
}

fn main() {
    let runs: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10);
    let root = repo().join("../shared/reference/robots");
    if !root.join("fetch/meshes").is_dir() {
        eprintln!("{} is absent: nothing to measure", root.display());
        std::process::exit(1);
    }
    let root = root.canonicalize().unwrap();
    let packages = vec![("nextage_description".to_string(), root.join("nextage"))];
    let library = Library::standard();
    println!("{runs} runs per case, median ms, one core\n");
    for robot in ["fetch", "nextage"] {
        let dir = vendor_dir(&root, robot);
        let dir_str = dir.to_string_lossy().into_owned();
        let mut cold = Vec::new();
        let mut cold_cpu = Vec::new();
        let mut meshes = 0;
        for _ in 0..runs {
            let options = LoadOptions {
                packages: packages.clone(),
                cache: &NoCache,
                ..LoadOptions::default()
            };
            let (clock, on_cpu) = (Instant::now(), cpu());
            let t = Target::load_with(&DiskWorld, &dir_str, &options).expect("vendor loads");
            cold.push(clock.elapsed());
            cold_cpu.push(cpu() - on_cpu);
            meshes = t.meshes.len();
        }
        let cache = MemoryCache::default();
        let cached = LoadOptions {
            packages: packages.clone(),
            cache: &cache,
            ..LoadOptions::default()
        };
        let vendor = Target::load_with(&DiskWorld, &dir_str, &cached).unwrap();
        let pieces: usize = vendor.meshes.iter().map(|m| m.pieces).sum();
        let mut warm = Vec::new();
        for _ in 0..runs {
            let clock = Instant::now();
            Target::load_with(&DiskWorld, &dir_str, &cached).unwrap();
            warm.push(clock.elapsed());
        }
        let clock = Instant::now();
        let bundled = Target::load(&DiskWorld, robot).unwrap();
        let bundled_load = clock.elapsed();
        println!(
            "{robot}: vendor URDF with {meshes} meshes ({pieces} convex pieces): load cold {:.1} ms \
             ({:.1} ms on the CPU), from the cache {:.1} ms; bundled primitives {:.2} ms",
            median(cold),
            median(cold_cpu),
            median(warm),
            bundled_load.as_secs_f64() * 1e3
        );
        for example in ["place_on_plate", "shelf"] {
            let source = DiskWorld
                .read(&repo().join("examples").join(format!("{example}.lfo")))
                .unwrap();
            let (ast, _) = syntax::parse(&source, &library);
            let program = check::check(&source, &ast, &library, check::Options::default())
                .program
                .expect("the example checks");
            let request = Request {
                source: &source,
                target: robot,
                base: None,
                options: Options::default(),
                load: &LoadOptions::default(),
            };
            let out = compile(&DiskWorld, &request).expect("the example compiles on the bundled");
            let (path, trajectory) = (out.path.unwrap(), out.trajectory.unwrap());
            let mut line = format!("  {example:<16}");
            for (label, target) in [("primitives", &bundled), ("meshes", &vendor)] {
                let mut times = Vec::new();
                let mut verdict = String::new();
                for _ in 0..runs {
                    let clock = Instant::now();
                    let until = Until::End;
                    let r = collision_stage(&program, target, &out.plan, &path, &trajectory, until);
                    times.push(clock.elapsed());
                    verdict = match r {
                        Ok(c) => format!(
                            "min clearance {:.4} m",
                            c.segments
                                .iter()
                                .filter_map(|s| s.distance)
                                .fold(f64::INFINITY, f64::min)
                        ),
                        Err((d, _)) => d[0].code.to_string(),
                    };
                }
                line += &format!(
                    "  collision check, {label}: {:.1} ms ({verdict})",
                    median(times)
                );
            }
            println!("{line}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
