//! How a user's robot directory is loaded: `--package-path NAME=DIR` (repeatable), the ROS
//! variables `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH`, and the on-disk cache of mesh
//! approximations (`--cache-dir DIR`, default `$XDG_CACHE_HOME/lfoc/hulls`, else
//! `$HOME/.cache/lfoc/hulls`; `--no-cache` turns it off). These are global flags: every command
//! that takes a target honours them.

use std::path::PathBuf;
use std::sync::OnceLock;

use crate::robot::meshes::{HullCache, LoadOptions, NoCache};
use crate::robot::package::SearchPath;
use crate::robot::target::{Target, TargetError};
use crate::world::DiskWorld;

#[derive(clap::Args, Clone, Debug, Default)]
pub struct PackageArgs {
    /// Where `package://NAME/…` paths of a user's URDF point (repeatable); tried before the
    /// manifest's search_path, ROS_PACKAGE_PATH and AMENT_PREFIX_PATH.
    #[arg(long = "package-path", global = true, value_name = "NAME=DIR")]
    pub package_path: Vec<String>,
    /// Directory for the convex approximations of collision meshes [default:
    /// $XDG_CACHE_HOME/lfoc/hulls, else ~/.cache/lfoc/hulls].
    #[arg(long, global = true, value_name = "DIR")]
    pub cache_dir: Option<PathBuf>,
    /// Approximate every collision mesh anew; read and write no cache.
    #[arg(long, global = true)]
    pub no_cache: bool,
}

struct Setup {
    packages: Vec<(String, PathBuf)>,
    roots: Vec<PathBuf>,
    cache: Option<DiskCache>,
}

static SETUP: OnceLock<Setup> = OnceLock::new();

/// Record the flags (once, before any target loads); a malformed `NAME=DIR` is a usage error.
pub fn configure(args: &PackageArgs) -> Result<(), String> {
    let mut packages = Vec::new();
    for p in &args.package_path {
        match p.split_once('=') {
            Some((name, dir)) if !name.is_empty() && !dir.is_empty() => {
                packages.push((name.to_owned(), PathBuf::from(dir)))
            }
            _ => return Err(format!("--package-path {p}: expected NAME=DIR")),
        }
    }
    let env = |k: &str| std::env::var(k).ok();
    let roots = SearchPath::default()
        .with_ros_env(
            env("ROS_PACKAGE_PATH").as_deref(),
            env("AMENT_PREFIX_PATH").as_deref(),
        )
        .roots;
    let dir = args.cache_dir.clone().or_else(|| {
        env("XDG_CACHE_HOME")
            .filter(|d| !d.is_empty())
            .map(|d| PathBuf::from(d).join("lfoc/hulls"))
            .or_else(|| env("HOME").map(|h| PathBuf::from(h).join(".cache/lfoc/hulls")))
    });
    let cache = if args.no_cache {
        None
    } else {
        dir.map(|dir| DiskCache { dir })
    };
    let _ = SETUP.set(Setup {
        packages,
        roots,
        cache,
    });
    Ok(())
}

/// The load options the flags give (defaults when `configure` was not called).
pub fn options() -> LoadOptions<'static> {
    let Some(setup) = SETUP.get() else {
        return LoadOptions::default();
    };
    LoadOptions {
        packages: setup.packages.clone(),
        roots: setup.roots.clone(),
        cache: match &setup.cache {
            Some(c) => c,
            None => &NoCache,
        },
        ..LoadOptions::default()
    }
}

/// A bundled target by name or a user's directory, with the flags' package paths and cache.
pub fn load(name_or_dir: &str) -> Result<Target, TargetError> {
    Target::load_with(&DiskWorld, name_or_dir, &options())
}

/// One file per entry, `DIR/KEY.hull`. A cache that cannot be written is skipped silently: it
/// only saves time.
struct DiskCache {
    dir: PathBuf,
}

impl HullCache for DiskCache {
    #[allow(clippy::disallowed_methods)] // The CLI owns the cache directory.
    fn get(&self, key: &str) -> Option<String> {
        std::fs::read_to_string(self.dir.join(format!("{key}.hull"))).ok()
    }

    #[allow(clippy::disallowed_methods)]
    fn put(&self, key: &str, text: &str) {
        let path = self.dir.join(format!("{key}.hull"));
        let partial = self
            .dir
            .join(format!("{key}.hull.{}.partial", std::process::id()));
        let _ = std::fs::create_dir_all(&self.dir)
            .and_then(|()| std::fs::write(&partial, text))
            .and_then(|()| std::fs::rename(&partial, &path));
    }
}
