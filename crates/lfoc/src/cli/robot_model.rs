//! `lfoc robot collision-model DIR|URDF`: a robot's collision meshes as fitted primitives
//! (boxes and capsules, a few pieces where a body is concave), written as URDF `<collision>`
//! elements with each primitive's fit in a comment: the project's own data, derived from the
//! meshes by a command anyone can rerun (`crate::robot::fit` does the fitting).

use std::path::{Path, PathBuf};

use super::out::{errln, outln, write_file};
use super::Outcome;
use crate::robot::fit::{self, FitParams, LinkFit, Primitive};
use crate::robot::manifest::Manifest;
use crate::robot::meshes::{self, LinkMesh};
use crate::robot::package::SearchPath;
use crate::robot::target::TargetError;
use crate::robot::urdf;
use crate::world::{DiskWorld, World};

#[derive(clap::Args, Debug)]
pub struct ModelArgs {
    /// A URDF file, or a directory holding manifest.toml (its `urdf`) or exactly one .urdf.
    pub robot: PathBuf,
    /// Write the <link> elements here instead of to standard output (the fit table then goes
    /// to standard output).
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Only these links (repeatable); default every link with a collision mesh.
    #[arg(long = "link", value_name = "NAME")]
    pub links: Vec<String>,
    /// At most this many primitives per link.
    #[arg(long, default_value_t = FitParams::default().max_pieces)]
    pub max_pieces: usize,
    /// At most N primitives for link NAME (repeatable): more pieces fit a body more closely
    /// where another body comes near it (a shoulder housing beside the chest).
    #[arg(long = "pieces", value_name = "NAME=N")]
    pub pieces: Vec<String>,
    /// Cut link NAME's mesh by the plane AXIS = VALUE (m, the link's x, y or z) before fitting
    /// (repeatable): a joint flange that turns beside another body gets its own primitive.
    #[arg(long = "cut", value_name = "NAME:AXIS=VALUE")]
    pub cuts: Vec<String>,
    /// Keep only the part of link NAME's mesh where AXIS > VALUE (or < VALUE), clipped at the
    /// plane (repeatable): for a part the target does not carry, such as the stock hand the
    /// manifest's hand replaces. The fit report then covers the kept part only.
    #[arg(long = "keep", value_name = "NAME:AXIS>VALUE")]
    pub keeps: Vec<String>,
}

pub fn run(args: &ModelArgs) -> Outcome {
    match model(args) {
        Ok(()) => Outcome::Ok,
        Err((code, message)) => {
            errln!("error[{code}]: {message}");
            Outcome::Diagnostics
        }
    }
}

type Failure = (&'static str, String);

fn model(args: &ModelArgs) -> Result<(), Failure> {
    let urdf_path = urdf_of(&args.robot)?;
    let options = super::packages::options();
    let mut search = SearchPath {
        roots: vec![urdf_path.parent().unwrap_or(Path::new(".")).to_owned()],
        packages: options.packages.clone(),
    };
    search.roots.extend(options.roots.iter().cloned());
    let robot = urdf::load(&DiskWorld, &urdf_path, &search)
        .map_err(|e| ("lfoc::target::urdf", e.to_string()))?;
    let mut links = meshes::link_meshes(&DiskWorld, &robot).map_err(|e| {
        let d = TargetError::Mesh(e).to_diagnostic();
        (d.code, d.message)
    })?;
    for name in &args.links {
        if !links.iter().any(|l| &l.link == name) {
            let known: Vec<&str> = links.iter().map(|l| l.link.as_str()).collect();
            return Err((
                "lfoc::robot::link",
                format!(
                    "--link {name}: no link of that name has a collision mesh in {}; those that \
                     do: {}",
                    urdf_path.display(),
                    known.join(", ")
                ),
            ));
        }
    }
    if !args.links.is_empty() {
        links.retain(|l| args.links.contains(&l.link));
    }
    if links.is_empty() {
        return Err((
            "lfoc::robot::no-mesh",
            format!("{}: no link has a collision mesh", urdf_path.display()),
        ));
    }
    let mut per_link: Vec<(String, usize)> = Vec::new();
    for p in &args.pieces {
        match p
            .split_once('=')
            .map(|(name, n)| (name, n.parse::<usize>()))
        {
            Some((name, Ok(n))) if n > 0 && links.iter().any(|l| l.link == name) => {
                per_link.push((name.to_owned(), n))
            }
            _ => {
                return Err((
                    "lfoc::robot::pieces",
                    format!(
                        "--pieces {p}: expected NAME=N with NAME a link that has a collision \
                         mesh and N ≥ 1"
                    ),
                ))
            }
        }
    }
    let mut cuts: Vec<(String, usize, f64)> = Vec::new();
    for c in &args.cuts {
        let parsed = c.split_once(':').and_then(|(name, plane)| {
            let (axis, value) = plane.split_once('=')?;
            let axis = ["x", "y", "z"].iter().position(|a| *a == axis)?;
            let value: f64 = value.parse().ok().filter(|v: &f64| v.is_finite())?;
            links
                .iter()
                .any(|l| l.link == name)
                .then(|| (name.to_owned(), axis, value))
        });
        match parsed {
            Some(cut) => cuts.push(cut),
            None => {
                return Err((
                    "lfoc::robot::cut",
                    format!(
                        "--cut {c}: expected NAME:AXIS=VALUE with NAME a link that has a \
                         collision mesh, AXIS x, y or z and VALUE in metres (e.g. \
                         RARM_JOINT1_Link:y=-0.05)"
                    ),
                ))
            }
        }
    }
    for k in &args.keeps {
        let parsed = k.split_once(':').and_then(|(name, plane)| {
            let (axis, above, value) = match plane.split_once('>') {
                Some((a, v)) => (a, true, v),
                None => plane.split_once('<').map(|(a, v)| (a, false, v))?,
            };
            let axis = ["x", "y", "z"].iter().position(|a| *a == axis)?;
            let value: f64 = value.parse().ok().filter(|v: &f64| v.is_finite())?;
            let link = links.iter_mut().find(|l| l.link == name)?;
            Some((link, axis, above, value))
        });
        let Some((link, axis, above, value)) = parsed else {
            return Err((
                "lfoc::robot::keep",
                format!(
                    "--keep {k}: expected NAME:AXIS>VALUE or NAME:AXIS<VALUE with NAME a link \
                     that has a collision mesh, AXIS x, y or z and VALUE in metres (e.g. \
                     RARM_JOINT5_Link:x>-0.065)"
                ),
            ));
        };
        let (vertices, triangles) = fit::keep_side(
            &link.mesh.vertices,
            &link.mesh.triangles,
            axis,
            value,
            above,
        );
        if triangles.is_empty() {
            return Err((
                "lfoc::robot::keep",
                format!(
                    "--keep {k}: no part of the mesh of {} is on that side",
                    link.link
                ),
            ));
        }
        link.mesh.vertices = vertices;
        link.mesh.triangles = triangles;
        link.kept.push(format!(
            "{}{}{}",
            ["x", "y", "z"][axis],
            if above { " ≥ " } else { " ≤ " },
            n(value)
        ));
    }
    let fits: Vec<(LinkMesh, LinkFit)> = links
        .into_iter()
        .map(|l| {
            let max_pieces = per_link
                .iter()
                .rev()
                .find(|(name, _)| *name == l.link)
                .map_or(args.max_pieces, |(_, n)| *n)
                .max(1);
            let params = FitParams {
                max_pieces,
                ..FitParams::default()
            };
            let planes: Vec<(usize, f64)> = cuts
                .iter()
                .filter(|(name, ..)| *name == l.link)
                .map(|&(_, axis, value)| (axis, value))
                .collect();
            // The frames of the joints this link carries (a shoulder rolled on the chest).
            let frames: Vec<[f64; 3]> = robot
                .joints
                .iter()
                .filter(|j| j.parent == l.link)
                .map(|j| {
                    let (r, p, y) = j.parent_from_joint.rotation.euler_angles();
                    [r, p, y]
                })
                .filter(|rpy| rpy.iter().any(|a| a.abs() > 1e-9))
                .collect();
            let f = fit::fit_with_cuts(
                &l.mesh.vertices,
                &l.mesh.triangles,
                &params,
                &planes,
                &frames,
            );
            (l, f)
        })
        .collect();
    let text = document(&robot.name, &fits);
    match &args.output {
        None => outln!("{text}"),
        Some(path) => {
            write_file(path, &[&urdf_path], &text).map_err(|e| ("lfoc::io::write", e))?;
            for (l, f) in &fits {
                outln!("{}", summary(l, f));
            }
        }
    }
    Ok(())
}

/// The URDF a directory names, or the file itself.
fn urdf_of(robot: &Path) -> Result<PathBuf, Failure> {
    if !robot.is_dir() {
        return Ok(robot.to_owned());
    }
    let manifest = robot.join("manifest.toml");
    if let Ok(text) = DiskWorld.read(&manifest) {
        let m = Manifest::parse(&text).map_err(|e| {
            (
                "lfoc::target::manifest",
                format!("{}: {e}", manifest.display()),
            )
        })?;
        return Ok(robot.join(m.urdf));
    }
    #[allow(clippy::disallowed_methods)] // The CLI lists the directory it was given.
    let entries = std::fs::read_dir(robot)
        .map_err(|e| ("lfoc::target::file", format!("{}: {e}", robot.display())))?;
    let mut urdfs: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .collect();
    urdfs.sort();
    match urdfs.as_slice() {
        [one] => Ok(one.clone()),
        _ => Err((
            "lfoc::target::file",
            format!(
                "{}: holds no manifest.toml and {} .urdf files ({}); name the URDF file",
                robot.display(),
                urdfs.len(),
                urdfs
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )),
    }
}

fn n(v: f64) -> String {
    let s = format!("{v:.4}");
    if s == "-0.0000" {
        "0.0000".into()
    } else {
        s
    }
}

fn triple(v: [f64; 3]) -> String {
    v.map(n).join(" ")
}

/// One line per link: what it became and how well.
fn summary(l: &LinkMesh, f: &LinkFit) -> String {
    let volume: f64 = f.pieces.iter().map(|p| p.primitive.volume()).sum();
    let ratio = match f.mesh_volume {
        Some(v) if v > 0.0 => format!("{:.2} × the mesh's volume", volume / v),
        _ => "the mesh is open (no volume)".to_string(),
    };
    let excess = f.pieces.iter().map(|p| p.excess).fold(0.0, f64::max);
    format!(
        "{}: {} triangles → {} primitive(s), {:.5} m³ ({ratio}); lies up to {:.4} m outside the \
         mesh; mesh points outside the primitives: {:.4} m",
        l.link,
        f.triangles,
        f.pieces.len(),
        volume,
        excess,
        f.outside
    )
}

/// The `<link>` elements with the fitted `<collision>`s, a comment per link and per primitive.
fn document(robot: &str, fits: &[(LinkMesh, LinkFit)]) -> String {
    let mut out = format!(
        "<?xml version=\"1.0\"?>\n<!-- Collision primitives fitted to the collision meshes of \
         \"{robot}\" by `lfoc robot collision-model`\n     (every mesh point inside its link's \
         primitives; numbers to 0.1 mm and 1e-4 rad). -->\n<robot name=\"{robot}\">\n"
    );
    for (l, f) in fits {
        out += &format!("  <link name=\"{}\">\n", l.link);
        let names: Vec<&str> = l.sources.iter().map(|(uri, _)| uri.as_str()).collect();
        out += &format!("    <!-- {}: {} -->\n", names.join(", "), summary(l, f));
        if !l.kept.is_empty() {
            out += &format!(
                "    <!-- Only the part of the mesh where {} (the rest is not on this robot). -->\n",
                l.kept.join(", ")
            );
        }
        if l.primitives > 0 {
            out += &format!(
                "    <!-- The link's {} primitive collision element(s) are not included. -->\n",
                l.primitives
            );
        }
        for (k, p) in f.pieces.iter().enumerate() {
            let kind = match p.primitive {
                Primitive::Box { .. } => "box",
                Primitive::Cylinder { .. } => "cylinder",
                Primitive::Capsule { .. } => "capsule",
            };
            out += &format!(
                "    <!-- {kind} {} of {}: {:.5} m³, {:.2} × the hull of its part; up to {:.4} m \
                 outside the mesh; mesh points outside it: {:.4} m -->\n",
                k + 1,
                f.pieces.len(),
                p.primitive.volume(),
                p.hull_ratio,
                p.excess,
                p.outside
            );
            out += &match &p.primitive {
                Primitive::Box { xyz, rpy, size } => format!(
                    "    <collision>\n      <origin xyz=\"{}\" rpy=\"{}\"/>\n      \
                     <geometry><box size=\"{}\"/></geometry>\n    </collision>\n",
                    triple(*xyz),
                    triple(*rpy),
                    triple(*size)
                ),
                Primitive::Cylinder {
                    xyz,
                    rpy,
                    radius,
                    length,
                }
                | Primitive::Capsule {
                    xyz,
                    rpy,
                    radius,
                    length,
                } => {
                    // lfoc reads a cylinder named "capsule" as a capsule (docs/targets.md).
                    let name = match p.primitive {
                        Primitive::Capsule { .. } => " name=\"capsule\"",
                        _ => "",
                    };
                    format!(
                        "    <collision{name}>\n      <origin xyz=\"{}\" rpy=\"{}\"/>\n      \
                         <geometry><cylinder radius=\"{}\" length=\"{}\"/></geometry>\n    \
                         </collision>\n",
                        triple(*xyz),
                        triple(*rpy),
                        n(*radius),
                        n(*length)
                    )
                }
            };
        }
        out += "  </link>\n";
    }
    out += "</robot>";
    out
}
