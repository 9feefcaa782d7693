//! Where a URDF's mesh filename points: `package://NAME/rest`, `file:///abs/path`, or a path
//! relative to the URDF's directory.
//!
//! A `package://NAME/…` resolves, in this order, through
//! 1. an explicit mapping `NAME=DIR` (`--package-path`): `DIR/rest`;
//! 2. each search root, in order (the manifest's `search_path`, then the directories of
//!    `ROS_PACKAGE_PATH`, then each `AMENT_PREFIX_PATH` prefix's `share/`), the way ROS finds
//!    packages: `ROOT/NAME/package.xml` exists (then `ROOT/NAME/rest`), or `ROOT/package.xml`
//!    itself declares `<name>NAME</name>` (then `ROOT/rest`).
//!
//! The library never reads the environment: the command line passes the variables' values to
//! [`SearchPath::with_ros_env`].

use std::path::{Path, PathBuf};

use lfoc_core::world::World;

/// Where `package://` paths are looked for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SearchPath {
    /// Search roots, in order.
    pub roots: Vec<PathBuf>,
    /// Explicit `NAME=DIR` mappings, tried before the roots.
    pub packages: Vec<(String, PathBuf)>,
}

impl SearchPath {
    /// Append the roots the ROS conventions name: each `:`-separated directory of
    /// `ROS_PACKAGE_PATH`, and `PREFIX/share` for each prefix of `AMENT_PREFIX_PATH`.
    pub fn with_ros_env(mut self, ros_package_path: Option<&str>, ament: Option<&str>) -> Self {
        let dirs = |v: Option<&str>| -> Vec<PathBuf> {
            v.unwrap_or("")
                .split(':')
                .filter(|d| !d.is_empty())
                .map(PathBuf::from)
                .collect()
        };
        self.roots.extend(dirs(ros_package_path));
        self.roots
            .extend(dirs(ament).into_iter().map(|p| p.join("share")));
        self
    }
}

/// The outcome of resolving one filename: the path, or every place looked at.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolution {
    pub path: Option<PathBuf>,
    /// Each candidate tried, in order, with what was looked for there.
    pub searched: Vec<String>,
}

/// Resolve `uri` as written in the `<mesh filename>` of `urdf_file`.
pub fn resolve(world: &dyn World, search: &SearchPath, urdf_file: &Path, uri: &str) -> Resolution {
    let found = |path: PathBuf, searched: Vec<String>| Resolution {
        path: Some(path),
        searched,
    };
    if let Some(path) = uri.strip_prefix("file://") {
        return found(PathBuf::from(path), Vec::new());
    }
    let Some(rest) = uri.strip_prefix("package://") else {
        return found(
            urdf_file.parent().unwrap_or(Path::new("")).join(uri),
            Vec::new(),
        );
    };
    let mut searched = Vec::new();
    let Some((package, inner)) = rest.split_once('/') else {
        searched.push(format!("\"{uri}\" has no path after the package name"));
        return Resolution {
            path: None,
            searched,
        };
    };
    if let Some((_, dir)) = search.packages.iter().find(|(n, _)| n == package) {
        return found(dir.join(inner), searched);
    }
    searched.push(format!("--package-path {package}=DIR (not given)"));
    for root in &search.roots {
        let nested = root.join(package).join("package.xml");
        if world.read(&nested).is_ok() {
            return found(root.join(package).join(inner), searched);
        }
        searched.push(nested.display().to_string());
        let own = root.join("package.xml");
        match world.read(&own) {
            Ok(text) if names_package(&text, package) => return found(root.join(inner), searched),
            Ok(_) => searched.push(format!("{} (names another package)", own.display())),
            Err(_) => searched.push(own.display().to_string()),
        }
    }
    if search.roots.is_empty() {
        searched.push("no search_path, ROS_PACKAGE_PATH or AMENT_PREFIX_PATH root".into());
    }
    Resolution {
        path: None,
        searched,
    }
}

/// True when a ROS `package.xml` declares `<name>package</name>`.
fn names_package(package_xml: &str, package: &str) -> bool {
    package_xml
        .split("<name>")
        .skip(1)
        .filter_map(|s| s.split_once("</name>"))
        .any(|(name, _)| name.trim() == package)
}

#[cfg(test)]
mod tests {
    use super::*;
    use lfoc_core::world::MemoryWorld;

    fn world() -> MemoryWorld {
        MemoryWorld {
            files: vec![
                (
                    PathBuf::from("ws/src/arm_description/package.xml"),
                    "<package><name>arm_description</name></package>".into(),
                ),
                (
                    PathBuf::from("vendor/package.xml"),
                    "<package><name>vendor_description</name></package>".into(),
                ),
            ],
        }
    }

    #[test]
    fn explicit_mapping_then_roots_in_order() {
        let w = world();
        let urdf = Path::new("robots/mine/robot.urdf");
        let mut search = SearchPath {
            roots: vec![PathBuf::from("ws/src"), PathBuf::from("vendor")],
            packages: vec![],
        };
        let r = resolve(&w, &search, urdf, "package://arm_description/meshes/a.stl");
        assert_eq!(
            r.path,
            Some(PathBuf::from("ws/src/arm_description/meshes/a.stl"))
        );
        let r = resolve(&w, &search, urdf, "package://vendor_description/m/b.dae");
        assert_eq!(r.path, Some(PathBuf::from("vendor/m/b.dae")));
        search
            .packages
            .push(("arm_description".into(), PathBuf::from("/opt/arm")));
        let r = resolve(&w, &search, urdf, "package://arm_description/meshes/a.stl");
        assert_eq!(r.path, Some(PathBuf::from("/opt/arm/meshes/a.stl")));
        let r = resolve(&w, &search, urdf, "meshes/c.obj");
        assert_eq!(r.path, Some(PathBuf::from("robots/mine/meshes/c.obj")));
        let r = resolve(&w, &search, urdf, "file:///abs/d.stl");
        assert_eq!(r.path, Some(PathBuf::from("/abs/d.stl")));
    }

    #[test]
    fn an_unknown_package_lists_every_place_searched() {
        let search = SearchPath::default().with_ros_env(Some("ws/src:vendor"), Some("/opt/ros"));
        assert_eq!(
            search.roots,
            [
                PathBuf::from("ws/src"),
                PathBuf::from("vendor"),
                PathBuf::from("/opt/ros/share")
            ]
        );
        let r = resolve(
            &world(),
            &search,
            Path::new("r.urdf"),
            "package://nope/x.stl",
        );
        assert_eq!(r.path, None);
        assert_eq!(
            r.searched,
            [
                "--package-path nope=DIR (not given)",
                "ws/src/nope/package.xml",
                "ws/src/package.xml",
                "vendor/nope/package.xml",
                "vendor/package.xml (names another package)",
                "/opt/ros/share/nope/package.xml",
                "/opt/ros/share/package.xml",
            ]
        );
    }
}
