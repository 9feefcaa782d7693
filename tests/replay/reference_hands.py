"""Finger models the physics replay derives at run time from upstream robot descriptions.

The project's rule: the upstream URDFs and meshes under ../shared/reference/robots/ serve the tests
and are never copied into the project. So the replay reads them where they are, and the changes it
makes for its own model are made here, in code, each with its numbers and where they come from.

Where the reference is: `--reference DIR` (replay.py), else the environment variable
LFOC_REFERENCE, else ../shared/reference beside the repository root (where the Rust tests find
../shared). When the file is not there the replay stops with `ReferenceMissing` (exit 3).
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path

REFERENCE_ENV = "LFOC_REFERENCE"
DEFAULT_REFERENCE = Path(__file__).resolve().parents[2].parent / "shared" / "reference"
_override = None


class ReferenceMissing(Exception):
    """The upstream reference files are not on this machine: the replay cannot run here."""


class UpstreamMismatch(Exception):
    """The upstream file is not what the changes below were written for."""


def set_reference(path):
    """`--reference DIR`: read the upstream files from DIR (the folder that holds `robots/`)."""
    global _override
    _override = None if path is None else Path(path)


def reference_dir():
    if _override is not None:
        return _override
    env = os.environ.get(REFERENCE_ENV)
    return Path(env) if env else DEFAULT_REFERENCE


def reference_file(rel, what):
    path = reference_dir() / rel
    if not path.is_file():
        raise ReferenceMissing(
            f"{what} is read from the upstream reference, and {path} does not exist. The project "
            f"never copies upstream robot files; the replay reads them from ../shared/reference beside "
            f"the repository, or from the folder given by {REFERENCE_ENV}=DIR or --reference DIR")
    return path


# ---------------------------------------------------------------------------------------------
# The Shadow Dexterous Hand Lite (right, hand_g, G1M5)

# Upstream: sr_description (github.com/shadow-robot/sr_common, noetic-devel efa7d387), expanded from
# its xacro by the research notes (shared/reference/robots/SOURCES.md, "How the derived/ files were
# made"). Copyright (c) 2022 Shadow Robot Company Ltd, BSD-3-Clause (that folder's LICENSE). Joint
# names, origins, axes and limits and the primitive collisions are used as upstream writes them.
SHADOW_LITE_SOURCE = "robots/shadow_hand_lite/derived/sr_hand_lite_G1M5_right.urdf"

# Change 1: the root is rh_palm. The replay bolts it to the hand file's frame of the same name
# (stdlib/hands/shadow_lite.toml); what lies above it (world, rh_forearm, the fixed 40-degree wrist
# rh_WRJ1) is the hand file's mount and frames. rh_palm's own seven collision boxes are dropped: the
# hand file's palm bounds box stands for them (conservative, README "Fidelity").
SHADOW_LITE_ROOT = "rh_palm"

# Change 2: the collision meshes, which the replay cannot model (no meshes are stored), are replaced
# by the primitive the research notes give for each (shared/reference/robots/README.md, section 4,
# "Collision primitives"). The notes read the meshes' bounds in the link frame (the collision
# origin is identity upstream, checked below):
#   f_distal_pst.dae (FF, MF, RF distal): x +-0.0086, y -0.0073..0.0070, z 0.0047..0.032
#     -> "a capsule r ~ 0.009 from z 0.006 to 0.025" (reaching z -0.003..0.034);
#   th_distal_pst.dae (thumb distal): x +-0.0106, y -0.0088..0.0090, z 0.0033..0.035
#     -> "a capsule r ~ 0.011 from z 0.007 to 0.027" (reaching z -0.004..0.038).
# Each capsule covers the bounds along every axis (|x|, |y| < r; the z range inside), not the
# bounding box's corners: the mesh's rounded tip is assumed inside, as the notes do.
MESH_CAPSULES = {          # mesh file -> (radius, z from, z to), along the link's z axis
    "f_distal_pst.dae": (0.009, 0.006, 0.025),
    "th_distal_pst.dae": (0.011, 0.007, 0.027),
}

# Change 3 (exact, no numbers of its own): a cylinder along z with two spheres of its radius
# centred on its end faces is one capsule (upstream's middle phalanges: cylinder r 0.007, length
# 0.025 at z 0.0125 and spheres r 0.007 at z 0 and 0.025; the notes: "exactly a capsule r 0.007
# from z 0 to 0.025"). One capsule, one contact per pair, the same geometry.
#
# Change 4: links with no collision geometry and no movable joint below them (rh_manipulator,
# rh_imu, the fingertip frames) are left out; they carry nothing the replay checks.

_TOL = 1e-9


def _vec(el, attr, default="0 0 0"):
    return [float(v) for v in ((el.get(attr) if el is not None else None) or default).split()]


def _collision_capsule(radius, z0, z1):
    c = ET.Element("collision", name="capsule")
    # rounded to 1e-12 m: the numbers as written (0.025 - 0.006 is 0.019000000000000003 in binary)
    ET.SubElement(c, "origin", xyz=f"0 0 {round((z0 + z1) / 2, 12)!r}", rpy="0 0 0")
    g = ET.SubElement(c, "geometry")
    ET.SubElement(g, "cylinder", radius=repr(radius), length=repr(round(z1 - z0, 12)))
    return c


def _replace_mesh(where, col):
    mesh = col.find("geometry/mesh")
    name = Path(mesh.get("filename", "")).name
    if name not in MESH_CAPSULES:
        raise UpstreamMismatch(f"{where}: collision mesh {mesh.get('filename')} has no documented primitive "
                               f"(reference_hands.MESH_CAPSULES knows {sorted(MESH_CAPSULES)})")
    o = col.find("origin")
    if any(abs(v) > _TOL for v in _vec(o, "xyz") + _vec(o, "rpy")):
        raise UpstreamMismatch(f"{where}: the mesh {name} has a collision origin; its bounds were read "
                               "without one")
    if abs(float(mesh.get("scale", "1 1 1").split()[0]) - 0.001) > _TOL:
        raise UpstreamMismatch(f"{where}: the mesh {name} is scaled {mesh.get('scale')}, not 0.001 (mm to m)")
    return _collision_capsule(*MESH_CAPSULES[name])


def _merge_capsule(cols):
    """[cylinder along z, sphere, sphere] of one radius with the spheres on the cylinder's end
    faces -> [capsule]; anything else unchanged."""
    if len(cols) != 3:
        return cols
    cyl = [c for c in cols if c.find("geometry/cylinder") is not None]
    sph = [c for c in cols if c.find("geometry/sphere") is not None]
    if len(cyl) != 1 or len(sph) != 2:
        return cols
    o = cyl[0].find("origin")
    xyz, rpy = _vec(o, "xyz"), _vec(o, "rpy")
    g = cyl[0].find("geometry/cylinder")
    r, length = float(g.get("radius")), float(g.get("length"))
    if abs(xyz[0]) > _TOL or abs(xyz[1]) > _TOL or any(abs(v) > _TOL for v in rpy):
        return cols
    ends = sorted(_vec(s.find("origin"), "xyz")[2] for s in sph)
    for s in sph:
        sx, sy, _ = _vec(s.find("origin"), "xyz")
        if abs(sx) > _TOL or abs(sy) > _TOL or abs(float(s.find("geometry/sphere").get("radius")) - r) > _TOL:
            return cols
    if abs(ends[0] - (xyz[2] - length / 2)) > _TOL or abs(ends[1] - (xyz[2] + length / 2)) > _TOL:
        return cols
    return [_collision_capsule(r, ends[0], ends[1])]


def shadow_lite_fingers():
    """The Shadow Lite's fingers as a URDF element tree: the upstream file with changes 1-4."""
    path = reference_file(SHADOW_LITE_SOURCE, "The Shadow Hand Lite's finger kinematics")
    try:
        src = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise UpstreamMismatch(f"{path}: {e}") from None
    links = {l.get("name"): l for l in src.findall("link")}
    joints = src.findall("joint")
    if SHADOW_LITE_ROOT not in links:
        raise UpstreamMismatch(f"{path}: no link {SHADOW_LITE_ROOT}")
    below = {}
    for j in joints:
        below.setdefault(j.find("parent").get("link"), []).append(j)

    def kept(link):
        return bool(links[link].findall("collision")) or any(
            j.get("type") != "fixed" or kept(j.find("child").get("link")) for j in below.get(link, []))

    out = ET.Element("robot", name=f"shadow_lite_fingers, derived from {path}")
    ET.SubElement(out, "link", name=SHADOW_LITE_ROOT)

    def walk(link):
        for j in below.get(link, []):
            child = j.find("child").get("link")
            if not kept(child):
                continue
            jo = ET.SubElement(out, "joint", name=j.get("name"), type=j.get("type"))
            for tag in ("origin", "parent", "child", "axis", "limit"):
                if j.find(tag) is not None:
                    jo.append(j.find(tag))
            lo = ET.SubElement(out, "link", name=child)
            cols = []
            for c in links[child].findall("collision"):
                mesh = c.find("geometry/mesh")
                cols.append(_replace_mesh(f"{path}: link {child}", c) if mesh is not None else c)
            for c in _merge_capsule(cols):
                lo.append(c)
            walk(child)

    walk(SHADOW_LITE_ROOT)
    return out


# name in tests/replay/hands/<hand>.toml `fingers = { derived = NAME }` -> the derivation
DERIVED_FINGERS = {"shadow_lite": (shadow_lite_fingers, SHADOW_LITE_SOURCE)}
