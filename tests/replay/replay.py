#!/usr/bin/env python3
"""An independent physics replay of lfoc trajectories in MuJoCo (tests/replay/README.md).

It shares no code with the compiler. It reads only
  - the compiled `lfoc.trajectory/1` JSON,
  - the target: robots/<name>/manifest.toml and its URDF, the hand file (stdlib/hands/<hand>.toml)
    and, to move the fingers, tests/replay/hands/<hand>.toml with the fingers' URDF (the Shadow
    Lite's is the upstream file in ../shared/reference, changed by reference_hands.py),
  - the program text: its `scene { }` block (parsed here) and its task list (for object names,
    place targets, via points, slide and turn amounts).

and checks, for one case,
  1. penetration between the robot (hand and fingers included) or the held object and the scene,
     on the trajectory interpolated every 2 ms (quintic Hermite through the points), deepest per
     pair, > 2 mm fails except contacts the task means (the rules are in `Timeline` and the
     README);
  2. objects: what is held is welded to the hand; everything else is simulated with gravity;
     1 s after the trajectory ends every placed object must lie on its target (1 cm), upright
     and at rest, and nothing else may have moved more than 1 cm or tipped;
  3. drawers and doors follow the hand along their joint and end at the commanded opening.

Usage: python3 tests/replay/replay.py --lfoc BIN [--only NAME] [--robots fetch,nextage] [-v] [--json FILE]
       python3 tests/replay/replay.py --trajectory OUT.json --program X.lfo --target robots/fetch
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import re
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import reference_hands
from reference_hands import ReferenceMissing

try:
    import tomllib
except ImportError:  # Python < 3.11
    import tomli as tomllib

try:
    import mujoco
except ImportError as _e:  # reported by main(); the library parts below still import
    mujoco = None
    MUJOCO_IMPORT_ERROR = _e
else:
    MUJOCO_IMPORT_ERROR = None

REPO = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
ROBOTS = ("fetch", "nextage")

# Tolerances (README "Tolerances").
PENETRATION_TOL = 0.002      # m: deeper than this is a collision
CHECK_DT = 0.002             # s: the penetration check's sampling interval
SIM_DT = 0.001               # s: the dynamics time step
SETTLE = 1.0                 # s: simulated after the trajectory's end
PLACE_TOL = 0.01             # m: a placed object's final centre from its target
MOVE_TOL = 0.01              # m: how far anything else may move
TILT_TOL = math.radians(5.0)  # an object's up axis may turn this much
REST_SPEED = 0.005           # m/s: at rest, linear
REST_SPIN = 0.1              # rad/s: at rest, angular
SUPPORT_GAP = 0.002          # m: "on its target": the gap to the target surface at release and at the end
JOINT_DRIFT = 0.01           # m: how far the hand may leave a drawer's rails or a door's arc
GRASP_REACH = 0.002          # m: at the grasp, the hand's geometry must come this close to the object
HANDLE_REACH = 0.01          # m: at the grasp of a drawer or door, the tool frame this close to its handle
POSTURE_TOL = 0.02           # rad (or m): finger joints "at" a posture
PRESS_TOL = 0.005            # m: how deep a held object may press into its support, target or wiped surface
CUT_HALF = 5.0               # m: half-size of the box that stands for a cut surface


class ReplayError(Exception):
    """Input the replay cannot model: a clear error, never a silent skip."""


# ---------------------------------------------------------------------------------------------
# Rigid transforms (4x4 homogeneous, numpy)

def rpy_matrix(r, p, y):
    """URDF fixed-axis roll-pitch-yaw: R = Rz(y) Ry(p) Rx(r)."""
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


def axis_angle(axis, angle):
    a = np.asarray(axis, float)
    a = a / np.linalg.norm(a)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)


def transform(xyz=(0, 0, 0), rot=None):
    t = np.eye(4)
    t[:3, 3] = xyz
    if rot is not None:
        t[:3, :3] = rot
    return t


def inv(t):
    r = t[:3, :3].T
    out = np.eye(4)
    out[:3, :3] = r
    out[:3, 3] = -r @ t[:3, 3]
    return out


def quat_wxyz(rot):
    """Rotation matrix -> unit quaternion (w, x, y, z), w >= 0."""
    m = rot
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        q = [(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s]
    else:
        s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def quat_matrix(q):
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def rotation_angle(r):
    return math.acos(max(-1.0, min(1.0, (np.trace(r) - 1) / 2)))


def fmt_vec(v):
    return "(" + ", ".join(f"{x:.3f}" for x in v) + ")"


def attr_vec(s):
    return " ".join(repr(float(x)) for x in s)


# ---------------------------------------------------------------------------------------------
# The task language: the scene block and the task list (docs/language.md)

_TOKEN = re.compile(
    r"\s*(?:(?P<num>[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)"
    r"|(?P<axis>[-+][xyz])(?![A-Za-z0-9_])"
    r"|(?P<word>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<punct>[(),:\[\]=]))"
)
LENGTH_UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}
ANGLE_UNITS = {"deg": math.pi / 180, "rad": 1.0}
NAMED_DIRECTIONS = {
    "up": (0, 0, 1), "down": (0, 0, -1), "forward": (1, 0, 0), "backward": (-1, 0, 0),
    "left": (0, 1, 0), "right": (0, -1, 0),
    "x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1),
}


def strip_comments(text):
    return re.sub(r"//[^\n]*", lambda m: " " * len(m.group(0)), text)


class Tokens:
    """A cursor over the tokens of one statement."""

    def __init__(self, text, what):
        self.what = what
        self.items = []
        pos = 0
        text = text.rstrip()
        while pos < len(text):
            m = _TOKEN.match(text, pos)
            if not m or m.end() == pos:
                rest = text[pos:].strip()
                if not rest:
                    break
                raise ReplayError(f"{what}: cannot read {rest[:30]!r}")
            kind = m.lastgroup
            self.items.append((kind, m.group(kind)))
            pos = m.end()
        self.i = 0

    def peek(self, k=0):
        j = self.i + k
        return self.items[j] if j < len(self.items) else (None, None)

    def next(self):
        tok = self.peek()
        if tok[0] is None:
            raise ReplayError(f"{self.what}: unexpected end")
        self.i += 1
        return tok

    def done(self):
        return self.i >= len(self.items)

    def fail(self, expected):
        kind, val = self.peek()
        found = "the end" if kind is None else repr(val)
        raise ReplayError(f"{self.what}: expected {expected}, found {found}")

    def word(self, expected=None):
        kind, val = self.peek()
        if kind != "word" or (expected is not None and val != expected):
            self.fail(expected or "a name")
        self.i += 1
        return val

    def is_word(self, val):
        return self.peek() == ("word", val)

    def punct(self, p):
        if self.peek() != ("punct", p):
            self.fail(repr(p))
        self.i += 1

    def is_punct(self, p):
        return self.peek() == ("punct", p)

    def number(self):
        kind, val = self.peek()
        if kind != "num":
            if kind == "word" and val == "hole":
                raise ReplayError(f"{self.what}: a hole(...) cannot be replayed")
            self.fail("a number")
        self.i += 1
        return float(val)

    def quantity(self, units, what):
        v = self.number()
        kind, u = self.peek()
        if kind == "word" and u in units:
            self.i += 1
            return v * units[u]
        raise ReplayError(f"{self.what}: {what} needs a unit ({', '.join(units)})")

    def length(self):
        return self.quantity(LENGTH_UNITS, "a length")

    def angle(self):
        return self.quantity(ANGLE_UNITS, "an angle")

    def vector(self):
        self.punct("(")
        v = [self.number()]
        for _ in range(2):
            self.punct(",")
            v.append(self.number())
        self.punct(")")
        scale = 1.0
        kind, u = self.peek()
        if kind == "word" and u in LENGTH_UNITS:
            self.i += 1
            scale = LENGTH_UNITS[u]
        return np.array(v) * scale

    def points(self):
        self.punct("[")
        pts = []
        while not self.is_punct("]"):
            pts.append(self.vector())
            if self.is_punct(","):
                self.i += 1
        self.punct("]")
        if not pts:
            raise ReplayError(f"{self.what}: an empty point list")
        return pts

    def direction(self):
        kind, val = self.peek()
        if kind == "axis":
            self.i += 1
            v = np.zeros(3)
            v["xyz".index(val[1])] = 1.0 if val[0] == "+" else -1.0
            return v
        if kind == "word" and val in NAMED_DIRECTIONS:
            self.i += 1
            return np.array(NAMED_DIRECTIONS[val], float)
        if kind == "punct" and val == "(":
            v = self.vector()
            n = np.linalg.norm(v)
            if n < 1e-12:
                raise ReplayError(f"{self.what}: a zero direction")
            return v / n
        self.fail("a direction")

    def shape(self):
        kind = self.word()
        self.punct("(")
        args = []
        while not self.is_punct(")"):
            key = None
            if self.peek()[0] == "word":
                key = self.word()
                if self.is_punct(":"):
                    self.i += 1
            args.append((key, self))
            if kind == "superquadric" and key in ("e1", "e2"):
                args[-1] = (key, self.number())
            else:
                args[-1] = (key, self.length())
            if self.is_punct(","):
                self.i += 1
        self.punct(")")
        if kind == "box":
            if len(args) != 3 or any(k is not None for k, _ in args):
                raise ReplayError(f"{self.what}: box(X, Y, Z) takes three lengths")
            return Shape("box", np.array([v for _, v in args]))
        named = dict(args)
        if len(named) != len(args) or None in named:
            raise ReplayError(f"{self.what}: {kind}(...) takes named arguments")
        if kind == "cylinder":
            if set(named) != {"r", "h"}:
                raise ReplayError(f"{self.what}: cylinder(r R, h H)")
            return Shape("cylinder", np.array([named["r"], named["h"]]))
        if kind == "superquadric":
            if set(named) != {"a", "b", "c", "e1", "e2"}:
                raise ReplayError(f"{self.what}: superquadric(a, b, c, e1, e2)")
            if abs(named["e1"] - 1) > 1e-9 or abs(named["e2"] - 1) > 1e-9:
                raise ReplayError(
                    f"{self.what}: a superquadric with exponents other than 1 (an ellipsoid) "
                    "has no MuJoCo primitive; the replay does not model it")
            return Shape("ellipsoid", np.array([named["a"], named["b"], named["c"]]))
        raise ReplayError(f"{self.what}: unknown shape `{kind}`")


@dataclass
class Shape:
    kind: str              # box (full extents) | cylinder (r, h) | ellipsoid (semi-axes)
    size: np.ndarray

    def extent(self, rot, u):
        """max over the shape at orientation `rot` (centre at 0) of u . x."""
        l = rot.T @ np.asarray(u, float)
        if self.kind == "box":
            return float(np.abs(l) @ (self.size / 2))
        if self.kind == "cylinder":
            r, h = self.size
            return float(r * math.hypot(l[0], l[1]) + h / 2 * abs(l[2]))
        return float(np.linalg.norm(self.size * l))

    def mj(self):
        """(MuJoCo geom type, size)."""
        if self.kind == "box":
            return "box", self.size / 2
        if self.kind == "cylinder":
            return "cylinder", np.array([self.size[0], self.size[1] / 2])
        return "ellipsoid", self.size


@dataclass
class Item:
    name: str
    kind: str                      # surface | object | fixture | drawer | door
    text: str
    shape: Shape | None = None
    pos: np.ndarray | None = None
    yaw: float = 0.0
    on: str | None = None
    upright: np.ndarray | None = None
    normal: np.ndarray | None = None   # surface
    offset: float = 0.0                # surface
    axis: np.ndarray | None = None     # drawer rails, door hinge axis
    hinge_at: np.ndarray | None = None
    travel: float = 0.0
    lower: float = 0.0
    upper: float = 0.0
    open: float = 0.0
    handle: np.ndarray | None = None

    @property
    def rot(self):
        return axis_angle((0, 0, 1), self.yaw)


@dataclass
class Task:
    index: int
    keyword: str
    kind: str                  # canonical: stg12 -> ptg12
    text: str
    object: str | None = None
    grasp_type: str | None = None
    direction: np.ndarray | None = None
    distance: float = 0.0
    points: list = field(default_factory=list)
    surface: str | None = None
    surface_axis: np.ndarray | None = None
    center: np.ndarray | None = None
    angle: float = 0.0


@dataclass
class Program:
    items: dict                # name -> Item, in scene order
    tasks: list
    hand: tuple | None         # (side, model)


def find_scene_block(text):
    """(start, end) of `scene { ... }` in comment-stripped text, end after the closing brace."""
    m = re.search(r"\bscene\s*\{", text)
    if not m:
        raise ReplayError("the program has no `scene { }` block")
    depth, i = 0, m.end() - 1
    while i < len(text):
        if text[i] == "{":
            depth += 1
        elif text[i] == "}":
            depth -= 1
            if depth == 0:
                return m.start(), m.end(), i
        i += 1
    raise ReplayError("the scene block is not closed")


def parse_scene_items(body, items=None):
    items = {} if items is None else items
    for stmt in body.split(";"):
        if not stmt.strip():
            continue
        what = "scene item `" + " ".join(stmt.split())[:60] + "`"
        tk = Tokens(stmt, what)
        name = tk.word()
        tk.punct("=")
        kind = tk.word()
        it = Item(name=name, kind=kind, text=" ".join(stmt.split()))
        if name in items:
            raise ReplayError(f"{what}: `{name}` is defined twice")
        if kind == "surface":
            tk.word("plane")
            it.normal = tk.direction()
            it.offset = tk.length()
        elif kind in ("object", "fixture", "drawer", "door"):
            it.shape = tk.shape()
            tk.word("at")
            it.pos = tk.vector()
            allowed = {
                "object": {"on", "yaw", "upright"},
                "fixture": {"on", "yaw"},
                "drawer": {"rails", "travel", "open", "handle"},
                "door": {"hinge", "range", "open", "handle"},
            }[kind]
            seen = set()
            while not tk.done():
                kw = tk.word()
                if kw not in allowed or kw in seen:
                    raise ReplayError(f"{what}: unexpected `{kw}` (a {kind} takes {', '.join(sorted(allowed))})")
                seen.add(kw)
                if kw == "on":
                    it.on = tk.word()
                elif kw == "yaw":
                    it.yaw = tk.angle()
                elif kw == "upright":
                    it.upright = tk.direction()
                elif kw == "rails":
                    it.axis = tk.direction()
                elif kw == "travel":
                    it.travel = tk.length()
                elif kw == "open":
                    it.open = tk.angle() if kind == "door" else tk.length()
                elif kw == "handle":
                    it.handle = tk.vector()
                elif kw == "hinge":
                    it.axis = tk.direction()
                    tk.word("at")
                    it.hinge_at = tk.vector()
                elif kw == "range":
                    it.lower = tk.angle()
                    tk.word("to")
                    it.upper = tk.angle()
            required = {"drawer": {"rails", "travel", "handle"}, "door": {"hinge", "range", "handle"}}.get(kind, set())
            if required - seen:
                raise ReplayError(f"{what}: missing {', '.join(sorted(required - seen))}")
            if kind in ("fixture", "drawer", "door") and it.shape.kind == "ellipsoid":
                raise ReplayError(f"{what}: a {kind} must be a box or a cylinder")
        else:
            raise ReplayError(f"{what}: unknown scene item kind `{kind}` (surface, object, fixture, drawer, door)")
        if not tk.done():
            tk.fail("the end of the item")
        items[name] = it
    for it in items.values():
        if it.on is not None and it.on not in items:
            raise ReplayError(f"scene item `{it.name}`: `on {it.on}` names nothing in the scene")
    return items


TASK_KINDS = {"grasp": "grasp", "ptg11": "ptg11", "ptg12": "ptg12", "stg12": "ptg12", "ptg13": "ptg13",
              "release": "release", "ptg3": "ptg3", "ptg5": "ptg5", "wipe": "wipe"}


def parse_task(index, stmt, items):
    flat = " ".join(stmt.split())
    what = f"task {index} `{flat[:60]}`"
    # laban(...) is a skill parameter the replay does not need; its words would read as clauses.
    stmt = re.sub(r"\blaban\s*\([^)]*\)", " ", stmt)
    tk = Tokens(stmt, what)
    kw = tk.word()
    if kw not in TASK_KINDS:
        raise ReplayError(f"{what}: unknown task `{kw}`")
    t = Task(index=index, keyword=kw, kind=TASK_KINDS[kw], text=flat)

    def name_of(kinds):
        n = tk.word()
        if n == "hole":
            raise ReplayError(f"{what}: a hole(...) cannot be replayed")
        if n not in items:
            raise ReplayError(f"{what}: `{n}` is not in the scene")
        if items[n].kind not in kinds:
            raise ReplayError(f"{what}: `{n}` is a {items[n].kind}")
        return n

    if t.kind == "grasp":
        t.object = name_of({"object", "drawer", "door"})
        t.grasp_type = tk.word()
    elif t.kind in ("ptg11", "ptg3"):
        t.direction = tk.direction()
        t.distance = tk.length()
    elif t.kind == "ptg12":
        tk.word("via")
        t.points = tk.points()
    elif t.kind == "ptg13":
        tk.word("onto")
        t.surface = name_of({"surface", "object", "fixture"})
    elif t.kind == "ptg5":
        tk.word("about")
        t.direction = tk.direction()
        tk.word("at")
        t.center = tk.vector()
        tk.word("by")
        t.angle = tk.angle()
    elif t.kind == "wipe":
        tk.word("on")
        t.surface = name_of({"surface", "object", "fixture"})
        tk.word("via")
        t.points = tk.points()
    # The optional groups and common clauses, in any order.
    while not tk.done():
        w = tk.word()
        if w in ("start", "end"):
            tk.vector()
        elif w == "hand":
            tk.word()
        elif w == "approach" and t.kind == "grasp":
            tk.direction()
        elif w == "depart" and t.kind == "release":
            tk.direction()
        elif w == "surface" and t.kind == "ptg13":
            t.surface_axis = tk.direction()
        else:
            raise ReplayError(f"{what}: unexpected `{w}`")
    return t


def parse_program(text, extra_scene=""):
    """The scene items and the tasks of a program. `extra_scene` is more scene items (the planted
    obstacles of the self-tests): the replay's scene only, never the compiled one."""
    clean = strip_comments(text)
    start, open_end, close = find_scene_block(clean)
    items = parse_scene_items(clean[open_end:close])
    if extra_scene:
        parse_scene_items(strip_comments(extra_scene), items)
    rest = clean[:start] + " " + clean[close + 1:]
    tasks, hand = [], None
    for stmt in rest.split(";"):
        if not stmt.strip():
            continue
        words = stmt.split()
        if words[0] == "hand":
            if len(words) != 3 or words[1] not in ("left", "right"):
                raise ReplayError(f"cannot read the hand declaration `{' '.join(words)}`")
            hand = (words[1], words[2])
            continue
        tasks.append(parse_task(len(tasks), stmt, items))
    return Program(items=items, tasks=tasks, hand=hand)


# ---------------------------------------------------------------------------------------------
# Robots: URDF, manifest, hand file

@dataclass
class Collision:
    origin: np.ndarray          # link_from_shape
    kind: str                   # box | cylinder | capsule | sphere
    size: tuple                 # box: full extents; cylinder/capsule: (r, length); sphere: (r,)


@dataclass
class Joint:
    name: str
    kind: str
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray
    lower: float
    upper: float


@dataclass
class Urdf:
    path: Path
    links: dict                 # name -> [Collision]
    joints: dict                # name -> Joint
    children: dict              # link -> [joint names]
    parent: dict                # link -> joint name
    root: str


def _origin(el):
    o = el.find("origin") if el is not None else None
    xyz = [float(v) for v in (o.get("xyz", "0 0 0").split() if o is not None else [0, 0, 0])]
    rpy = [float(v) for v in (o.get("rpy", "0 0 0").split() if o is not None else [0, 0, 0])]
    return transform(xyz, rpy_matrix(*rpy))


def load_urdf(path):
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise ReplayError(f"{path}: {e}") from None
    return urdf_from_xml(root, path)


def urdf_from_xml(root, path):
    """The URDF `<robot>` element `root`; `path` names where it came from, for messages."""
    links, joints, children, parent = {}, {}, {}, {}
    for l in root.findall("link"):
        cols = []
        for c in l.findall("collision"):
            g = c.find("geometry")
            if g is None or len(g) != 1:
                raise ReplayError(f"{path}: link {l.get('name')}: a collision needs one geometry")
            g = g[0]
            if g.tag == "box":
                size = tuple(float(v) for v in g.get("size").split())
                kind = "box"
            elif g.tag == "cylinder":
                size = (float(g.get("radius")), float(g.get("length")))
                kind = "capsule" if c.get("name") == "capsule" else "cylinder"
            elif g.tag == "sphere":
                size = (float(g.get("radius")),)
                kind = "sphere"
            else:
                raise ReplayError(f"{path}: link {l.get('name')}: <{g.tag}> collision geometry is not modelled")
            cols.append(Collision(_origin(c), kind, size))
        links[l.get("name")] = cols
    for j in root.findall("joint"):
        a = j.find("axis")
        lim = j.find("limit")
        kind = j.get("type")
        if kind in ("floating", "planar"):
            raise ReplayError(f"{path}: joint {j.get('name')}: {kind} joints are not modelled")
        jt = Joint(
            name=j.get("name"), kind=kind, parent=j.find("parent").get("link"), child=j.find("child").get("link"),
            origin=_origin(j),
            axis=np.array([float(v) for v in (a.get("xyz").split() if a is not None else [1, 0, 0])]),
            lower=float(lim.get("lower", "-inf")) if lim is not None and kind != "continuous" else -math.inf,
            upper=float(lim.get("upper", "inf")) if lim is not None and kind != "continuous" else math.inf,
        )
        joints[jt.name] = jt
        children.setdefault(jt.parent, []).append(jt.name)
        if jt.child in parent:
            raise ReplayError(f"{path}: link {jt.child} has two parents")
        parent[jt.child] = jt.name
    roots = [l for l in links if l not in parent]
    if len(roots) != 1:
        raise ReplayError(f"{path}: expected one root link, found {roots}")
    return Urdf(path, links, joints, children, parent, roots[0])


def joint_motion(j, q):
    """parent_from_child of joint j at value q."""
    if j.kind in ("revolute", "continuous"):
        return j.origin @ transform(rot=axis_angle(j.axis, q))
    if j.kind == "prismatic":
        return j.origin @ transform(np.asarray(j.axis) / np.linalg.norm(j.axis) * q)
    return j.origin


@dataclass
class Hand:
    path: Path
    name: str
    tool: str
    frames: dict                 # name -> (parent, parent_from_frame)
    joints: dict                 # name -> (kind, lower, upper)
    joint_order: list
    postures: dict
    grasp: dict
    collisions: list             # [(frame, Collision)]
    articulation: dict | None    # tests/replay/hands/<name>.toml, with "urdf": Urdf
    collision_index: list        # 1-based position of each kept shape among the hand file's [[collision]]


HAND_MODEL = "articulated"   # or "envelope": the hand file's shapes only, fingers still (--hand-model)


def load_hand(path):
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise ReplayError(f"{path}: {e}") from None
    frames = {}
    for f in data.get("frame", []):
        if f["parent"] != "mount" and f["parent"] not in frames:
            raise ReplayError(f"{path}: frame {f['name']}: parent {f['parent']} is not an earlier frame")
        frames[f["name"]] = (f["parent"], transform(f.get("xyz", [0, 0, 0]), rpy_matrix(*f.get("rpy", [0, 0, 0]))))
    tool = data["tool"]
    if tool not in frames and tool != "mount":
        raise ReplayError(f"{path}: the tool frame {tool} is not a frame")
    joints, order = {}, []
    for j in data.get("joint", []):
        joints[j["name"]] = (j.get("kind", "revolute"), j["lower"], j["upper"])
        order.append(j["name"])
    # The hand file's finger links (`[[link]]`): on them sit the shapes the finger joints move.
    links = {}
    for l in data.get("link", []):
        if l["parent"] not in ("mount", *frames, *links):
            raise ReplayError(f"{path}: link {l['name']}: parent {l['parent']} is not a frame or an earlier link")
        if "joint" in l and l["joint"] not in joints:
            raise ReplayError(f"{path}: link {l['name']}: no finger joint {l['joint']}")
        links[l["name"]] = l
    cols = []
    for c in data.get("collision", []):
        o = transform(c.get("xyz", [0, 0, 0]), rpy_matrix(*c.get("rpy", [0, 0, 0])))
        if "box" in c:
            col = Collision(o, "box", tuple(c["box"]))
        elif "cylinder" in c:
            col = Collision(o, "cylinder", tuple(c["cylinder"]))
        elif "capsule" in c:
            col = Collision(o, "capsule", tuple(c["capsule"]))
        elif "sphere" in c:
            col = Collision(o, "sphere", (c["sphere"],))
        else:
            raise ReplayError(f"{path}: a [[collision]] without a shape")
        frame = c["frame"]
        if frame != "mount" and frame not in frames and frame not in links:
            raise ReplayError(f"{path}: collision on unknown frame {frame}")
        cols.append((frame, col, c))
    art = None
    art_path = HERE / "hands" / f"{data['name']}.toml"
    if art_path.exists() and HAND_MODEL == "articulated":
        art = tomllib.loads(art_path.read_text())
        art["urdf"] = load_fingers(art_path, art["fingers"])
        if art["attach"] != "mount" and art["attach"] not in frames:
            raise ReplayError(f"{art_path}: attach frame {art['attach']} is not a frame of {path}")
        if art["urdf"].root != art["attach"]:
            raise ReplayError(f"{art_path}: the fingers' root link must be named {art['attach']}")
        # Every shape on a hand-file link is the hand file's model of a finger: the articulated
        # fingers replace them all; the fixed shapes (palm, housing) stay.
        kept = [(frame, col, raw) for frame, col, raw in cols if frame not in links]
        moved = {l["joint"] for l in links.values() if "joint" in l}
        if moved != set(joints):
            raise ReplayError(f"{path}: the finger links move {sorted(moved)}, not every finger joint "
                              f"{sorted(joints)}: the articulation would replace fingers the hand file does not model")
        finger_joints = {j.name: j for j in art["urdf"].joints.values() if j.kind != "fixed"}
        if set(finger_joints) != set(joints):
            raise ReplayError(f"{art_path}: finger joints {sorted(finger_joints)} differ from {path}'s {sorted(joints)}")
        for n, (kind, lo, hi) in joints.items():
            fj = finger_joints[n]
            if abs(fj.lower - lo) > 1e-6 or abs(fj.upper - hi) > 1e-6:
                raise ReplayError(f"{art_path}: joint {n} limits differ from the hand file's")
        cols_out = kept
    else:
        # The compiler's own model without its finger motion: the links at the open posture.
        open_q = data.get("posture", {}).get("open", {})
        for name, l in links.items():
            origin = transform(l.get("xyz", [0, 0, 0]), rpy_matrix(*l.get("rpy", [0, 0, 0])))
            if "joint" in l:
                q, axis = open_q.get(l["joint"], 0.0), np.asarray(l["axis"], float)
                if joints[l["joint"]][0] == "prismatic":
                    origin = origin @ transform(axis / np.linalg.norm(axis) * q)
                else:
                    origin = origin @ transform(rot=axis_angle(axis, q))
            frames[name] = (l["parent"], origin)
        cols_out = cols
    index = [1 + next(k for k, c in enumerate(cols) if c[2] is raw) for _, _, raw in cols_out]
    return Hand(path, data["name"], tool, frames, joints, order, data.get("posture", {}),
                data.get("grasp", {}), [(f, c) for f, c, _ in cols_out], art, index)


def load_fingers(art_path, fingers):
    """The articulated fingers: a URDF beside the articulation file (`fingers = "x.urdf"`, only for
    the project's own hands), or derived at run time from an upstream file in the reference folder
    (`fingers = { derived = NAME }`, reference_hands.py: upstream files are never copied here)."""
    if isinstance(fingers, str):
        return load_urdf(art_path.parent / fingers)
    name = fingers.get("derived") if isinstance(fingers, dict) else None
    if name not in reference_hands.DERIVED_FINGERS:
        raise ReplayError(f"{art_path}: `fingers` is a URDF file name or {{ derived = NAME }} with NAME one of "
                          f"{sorted(reference_hands.DERIVED_FINGERS)}, not {fingers!r}")
    derive, _ = reference_hands.DERIVED_FINGERS[name]
    try:
        root = derive()
    except reference_hands.UpstreamMismatch as e:
        raise ReplayError(f"{art_path}: {e}") from None
    return urdf_from_xml(root, root.get("name"))


@dataclass
class Target:
    dir: Path
    name: str
    urdf: Urdf
    base: str
    tip: str
    held: dict
    world_from_base: np.ndarray
    tip_from_mount: np.ndarray
    hand: Hand
    chain_joints: list


def load_target(robot_dir):
    robot_dir = Path(robot_dir)
    mpath = robot_dir / "manifest.toml"
    try:
        man = tomllib.loads(mpath.read_text())
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise ReplayError(f"{mpath}: {e}") from None
    urdf = load_urdf(robot_dir / man["urdf"])
    hand_ref = man["hand"]
    hand_path = (robot_dir / hand_ref) if hand_ref.endswith(".toml") else REPO / "stdlib" / "hands" / f"{hand_ref}.toml"
    hand = load_hand(hand_path)
    place = man.get("placement_with", {}).get(hand.name, man["placement"])
    mount = man.get("mount", {}).get(hand.name)
    if mount is None:
        raise ReplayError(f"{mpath}: no [mount.{hand.name}]")
    base, tip = man["chain"]["base"], man["chain"]["tip"]
    # The chain: the joints from tip up to base.
    chain, link = [], tip
    while link != base:
        if link not in urdf.parent:
            raise ReplayError(f"{mpath}: the tip {tip} is not below the base {base}")
        j = urdf.joints[urdf.parent[link]]
        if j.kind != "fixed":
            chain.append(j.name)
        link = j.parent
    chain.reverse()
    held = dict(man.get("held", {}))
    for j in urdf.joints.values():
        if j.kind != "fixed" and j.name not in chain and j.name not in held:
            raise ReplayError(f"{mpath}: joint {j.name} is neither in the chain nor [held]")
    return Target(robot_dir, man["name"], urdf, base, tip, held,
                  transform(place["xyz"], rpy_matrix(*place["rpy"])),
                  transform(mount["xyz"], rpy_matrix(*mount["rpy"])), hand, chain)


# ---------------------------------------------------------------------------------------------
# The MuJoCo model (MJCF written here from the URDF, the hand and the scene)

@dataclass
class GeomInfo:
    side: str        # robot | scene
    kind: str        # link | hand | surface | fixture | object | drawer | door
    owner: str       # link / hand part / scene item name
    label: str       # for reports: `link wrist_flex_link`, `hand rh_palm`, `surface table`


class ModelBuilder:
    def __init__(self, target: Target, program: Program, cut=None):
        self.t = target
        self.p = program
        self.cut = cut            # {surface name: (toward, front)} or None for the first pass
        self.geoms = {}           # geom name -> GeomInfo
        self.n = 0
        self.root = ET.Element("mujoco", model=f"replay-{target.name}")
        ET.SubElement(self.root, "compiler", angle="radian", autolimits="true")
        opt = ET.SubElement(self.root, "option", timestep=repr(SIM_DT), gravity="0 0 -9.81",
                            integrator="implicitfast")
        ET.SubElement(opt, "flag", filterparent="disable")
        default = ET.SubElement(self.root, "default")
        ET.SubElement(default, "geom", solref="0.004 1", friction="0.8 0.005 0.0001", margin="0")
        self.world = ET.SubElement(self.root, "worldbody")

    def geom(self, body, info, kind, size, pos=None, rot=None, fromto=None, **extra):
        name = f"g{self.n}"
        self.n += 1
        self.geoms[name] = info
        attrs = dict(name=name, type=kind, size=attr_vec(size))
        if fromto is not None:
            attrs["fromto"] = attr_vec(fromto)
        else:
            if pos is not None:
                attrs["pos"] = attr_vec(pos)
            if rot is not None:
                attrs["quat"] = attr_vec(quat_wxyz(rot))
        attrs.update({k: str(v) for k, v in extra.items()})
        ET.SubElement(body, "geom", attrs)

    def collision(self, body, info, col: Collision):
        o = col.origin
        if col.kind == "box":
            self.geom(body, info, "box", np.array(col.size) / 2, o[:3, 3], o[:3, :3])
        elif col.kind == "cylinder":
            self.geom(body, info, "cylinder", [col.size[0], col.size[1] / 2], o[:3, 3], o[:3, :3])
        elif col.kind == "capsule":
            self.geom(body, info, "capsule", [col.size[0], col.size[1] / 2], o[:3, 3], o[:3, :3])
        elif col.kind == "sphere":
            self.geom(body, info, "sphere", [col.size[0]], o[:3, 3])

    def body(self, parent, name, pose):
        b = ET.SubElement(parent, "body", name=name, pos=attr_vec(pose[:3, 3]), quat=attr_vec(quat_wxyz(pose[:3, :3])))
        return b

    @staticmethod
    def heavy(body):
        # The robot is driven kinematically: heavy links with big armature barely move in one step
        # under contact forces, and their state is overwritten from the trajectory every step.
        # Gravity-compensated, so that within a step they do not sag onto what the hand touches.
        body.set("gravcomp", "1")
        ET.SubElement(body, "inertial", pos="0 0 0", mass="50", diaginertia="5 5 5")

    def robot_link(self, parent_el, link, pose):
        t = self.t
        b = self.body(parent_el, f"L:{link}", pose)
        self.heavy(b)
        for col in t.urdf.links[link]:
            self.collision(b, GeomInfo("robot", "link", link, f"link {link}"), col)
        if link == t.tip:
            self.hand(b)
        for jn in t.urdf.children.get(link, []):
            j = t.urdf.joints[jn]
            if j.name in t.chain_joints:
                cb = self.robot_link(b, j.child, j.origin)
                self.joint(cb, j.name, j.kind, j.axis)
            elif j.kind == "fixed" or j.name in t.held:
                self.robot_link(b, j.child, joint_motion(j, t.held.get(j.name, 0.0)))
            else:
                raise ReplayError(f"joint {j.name} is neither in the chain nor held")
        return b

    def joint(self, body, name, kind, axis):
        jt = {"revolute": "hinge", "continuous": "hinge", "prismatic": "slide"}[kind]
        # Insert the joint first among the body's children (MJCF order does not matter for joints).
        el = ET.Element("joint", name=f"J:{name}", type=jt, axis=attr_vec(axis), armature="10", limited="false")
        body.insert(0, el)

    def hand(self, tip_body):
        t, h = self.t, self.t.hand
        mount = self.body(tip_body, "H:mount", t.tip_from_mount)
        self.heavy(mount)
        frames = {"mount": mount}
        for name, (parent, pose) in h.frames.items():
            fb = self.body(frames[parent], f"H:{name}", pose)
            self.heavy(fb)
            frames[name] = fb
        for k, (frame, col) in enumerate(h.collisions):
            part = f"{frame} shape #{h.collision_index[k]}"
            self.collision(frames[frame], GeomInfo("robot", "hand", part, f"hand {part}"), col)
        if h.articulation:
            u = h.articulation["urdf"]
            self.fingers(frames[h.articulation["attach"]], u, u.root)

    def fingers(self, parent_el, u, link):
        for jn in u.children.get(link, []):
            j = u.joints[jn]
            b = self.body(parent_el, f"F:{j.child}", j.origin)
            self.heavy(b)
            if j.kind != "fixed":
                self.joint(b, j.name, j.kind, j.axis)
            for col in u.links[j.child]:
                self.collision(b, GeomInfo("robot", "hand", j.child, f"hand {j.child}"), col)
            self.fingers(b, u, j.child)

    def scene(self):
        items = self.p.items
        for it in items.values():
            lab = f"{it.kind} {it.name}"
            info = GeomInfo("scene", it.kind, it.name, lab)
            if it.kind == "surface":
                owner = surface_fixture(it, items)
                if owner is not None:
                    continue  # the fixture's top face: the fixture is its material
                n = it.normal
                # the dynamics: an unbounded plane (its z axis the outward normal)
                zrot = frame_with_z(n)
                self.geom(self.world, dataclasses.replace(info, kind="surface-plane"), "plane", [0, 0, 1],
                          n * it.offset, zrot)
                # the penetration check: the material below the plane, cut at the robot's stand
                if self.cut is not None and it.name in self.cut:
                    toward, front = self.cut[it.name]
                    side = np.cross(n, toward)
                    rot = np.column_stack([toward, side, n])
                    centre = n * it.offset + toward * (front + CUT_HALF) - n * CUT_HALF
                    self.geom(self.world, info, "box", [CUT_HALF] * 3, centre, rot)
            elif it.kind == "fixture":
                kind, size = it.shape.mj()
                self.geom(self.world, info, kind, size, it.pos, it.rot)
            elif it.kind == "object":
                b = ET.SubElement(self.world, "body", name=f"O:{it.name}", pos=attr_vec(it.pos),
                                  quat=attr_vec(quat_wxyz(it.rot)))
                ET.SubElement(b, "freejoint", name=f"J:{it.name}")
                kind, size = it.shape.mj()
                self.geom(b, info, kind, size, density="500")
            elif it.kind == "drawer":
                b = ET.SubElement(self.world, "body", name=f"O:{it.name}", pos=attr_vec(it.pos), gravcomp="1")
                ET.SubElement(b, "joint", name=f"J:{it.name}", type="slide", axis=attr_vec(it.axis),
                              damping="200", armature="1", range=f"0 {it.travel!r}")
                kind, size = it.shape.mj()
                self.geom(b, info, kind, size, density="500")
            elif it.kind == "door":
                b = ET.SubElement(self.world, "body", name=f"O:{it.name}", pos=attr_vec(it.hinge_at), gravcomp="1")
                ET.SubElement(b, "joint", name=f"J:{it.name}", type="hinge", axis=attr_vec(it.axis),
                              damping="20", armature="0.1", range=f"{it.lower!r} {it.upper!r}")
                kind, size = it.shape.mj()
                self.geom(b, info, kind, size, it.pos - it.hinge_at, density="500")

    def build(self):
        t = self.t
        # Place the URDF root so that the chain's base link is at world_from_base.
        root_from_base = np.eye(4)
        link = t.base
        while link != t.urdf.root:
            j = t.urdf.joints[t.urdf.parent[link]]
            if j.kind != "fixed" and j.name not in t.held:
                raise ReplayError(f"the chain base {t.base} hangs below the movable joint {j.name}")
            root_from_base = joint_motion(j, t.held.get(j.name, 0.0)) @ root_from_base
            link = j.parent
        self.robot_link(self.world, t.urdf.root, t.world_from_base @ inv(root_from_base))
        self.scene()
        return ET.tostring(self.root, encoding="unicode")


def frame_with_z(n):
    n = np.asarray(n, float) / np.linalg.norm(n)
    a = np.array([1.0, 0, 0]) if abs(n[0]) < 0.9 else np.array([0, 1.0, 0])
    x = np.cross(a, n)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(n, x), n])


def surface_fixture(surface, items):
    """The fixture whose face lies in this surface's plane (a shelf board named as a surface), or None."""
    for it in items.values():
        if it.kind == "fixture":
            top = float(surface.normal @ it.pos) + it.shape.extent(it.rot, surface.normal)
            if abs(top - surface.offset) < 1e-3:
                return it.name
    return None


# ---------------------------------------------------------------------------------------------
# The trajectory

class Trajectory:
    def __init__(self, doc):
        if doc.get("format") != "lfoc.trajectory/1":
            raise ReplayError(f"not an lfoc.trajectory/1 document (format {doc.get('format')!r})")
        self.doc = doc
        self.names = doc["joint_names"]
        pts = doc["points"]
        self.t = np.array([p["time"] for p in pts])
        self.q = np.array([p["positions"] for p in pts])
        self.v = np.array([p["velocities"] for p in pts])
        self.a = np.array([p["accelerations"] for p in pts])
        if len(pts) < 2 or np.any(np.diff(self.t) <= 0):
            raise ReplayError("the trajectory's times are not strictly increasing")
        self.end = float(self.t[-1])

    def sample(self, times):
        """Positions and velocities at `times` by quintic Hermite interpolation between points
        (position, velocity, acceleration at both ends), held at the last point after the end."""
        times = np.clip(np.asarray(times, float), self.t[0], self.t[-1])
        i = np.clip(np.searchsorted(self.t, times, side="right") - 1, 0, len(self.t) - 2)
        h = (self.t[i + 1] - self.t[i])[:, None]
        s = ((times - self.t[i])[:, None]) / h
        p0, v0, a0 = self.q[i], self.v[i] * h, self.a[i] * h * h
        p1, v1, a1 = self.q[i + 1], self.v[i + 1] * h, self.a[i + 1] * h * h
        s2, s3, s4, s5 = s * s, s ** 3, s ** 4, s ** 5
        pos = ((1 - 10 * s3 + 15 * s4 - 6 * s5) * p0 + (s - 6 * s3 + 8 * s4 - 3 * s5) * v0
               + (0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5) * a0 + (0.5 * s3 - s4 + 0.5 * s5) * a1
               + (-4 * s3 + 7 * s4 - 3 * s5) * v1 + (10 * s3 - 15 * s4 + 6 * s5) * p1)
        vel = ((-30 * s2 + 60 * s3 - 30 * s4) * p0 + (1 - 18 * s2 + 32 * s3 - 15 * s4) * v0
               + (s - 4.5 * s2 + 6 * s3 - 2.5 * s4) * a0 + (1.5 * s2 - 4 * s3 + 2.5 * s4) * a1
               + (-12 * s2 + 28 * s3 - 15 * s4) * v1 + (30 * s2 - 60 * s3 + 30 * s4) * p1) / h
        return pos, vel


# ---------------------------------------------------------------------------------------------
# What is held when, and which contacts the task means

@dataclass
class Hold:
    object: str
    grasp: Task
    release: Task | None
    close: dict                 # the grasp's posture event
    open: dict | None           # the release's posture event
    start: float                # welded from here (the fingers have closed)
    end: float                  # free from here (the fingers begin to open)
    open_end: float
    how_end: str


class Timeline:
    """The task timeline from the JSON's segments and hand_postures and the program's tasks.

    Rules (README "What is held when" and "Check 1"):
    - task i of the program is task i of the JSON; the kinds must agree (stg12 is ptg12);
    - `grasp X` holds X from the end of its posture event (open -> grasp posture; the fingers have
      closed) until the next `release` begins to open the hand: the start of the release's
      posture event, or the first instant the finger joints leave the grasp posture, whichever is
      earlier (so a trajectory whose fingers open early is caught even if its events say otherwise);
    - allowed contacts (not failures, reported as such):
      * the hand with what it grasps, from the grasp task's start to the release task's end;
        before its closing posture starts each hand part may be no deeper in it than while
        closing (+2 mm), after the opening posture ends no deeper than while opening (+2 mm);
      * the held object with what it rested on, from the grasp to the end of the lift (a ptg11
        right after the grasp; else only during the grasp task);
      * the held object with its place target, from the ptg13's start to the release's end;
      * the held object with the wiped surface, from its grasp to its release.
    Everything else (the hand or an arm link on a table, a fixture, another object; the held object
    on anything else or on an arm link) is a collision when deeper than 2 mm.
    """

    def __init__(self, program: Program, traj: Trajectory, hand: Hand, sample_hand):
        doc = traj.doc
        self.tasks = program.tasks
        segs = doc["segments"]
        spans = {}
        for s in segs:
            k = s["task"]
            if k >= len(self.tasks):
                raise ReplayError(f"segment {s['index']} names task {k}, the program has {len(self.tasks)}")
            if s["task_kind"] != self.tasks[k].kind:
                raise ReplayError(f"segment {s['index']}: task {k} is `{s['task_kind']}` in the JSON, "
                                  f"`{self.tasks[k].keyword}` in the program")
            a, b = spans.get(k, (math.inf, -math.inf))
            spans[k] = (min(a, s["start_time"]), max(b, s["end_time"]))
        if len(spans) != len(self.tasks):
            raise ReplayError(f"the JSON has segments for tasks {sorted(spans)}, the program has {len(self.tasks)} tasks")
        self.span = [spans[k] for k in range(len(self.tasks))]
        self.segments = segs
        events = {}
        for e in doc["hand_postures"]:
            events.setdefault(e["task"], []).append(e)
        hand_idx = [traj.names.index(n) for n in hand.joint_order if n in traj.names]
        self.holds = []
        self.problems = []
        for g in self.tasks:
            if g.kind != "grasp":
                continue
            ev = events.get(g.index, [])
            if len(ev) != 1:
                raise ReplayError(f"grasp task {g.index} has {len(ev)} posture events, expected 1")
            close = ev[0]
            posture = hand.grasp.get(g.grasp_type)
            if close["to"] != posture:
                raise ReplayError(f"grasp task {g.index}: closes to `{close['to']}`, the hand file's "
                                  f"{g.grasp_type} posture is `{posture}`")
            rel = next((t for t in self.tasks[g.index + 1:] if t.kind in ("release", "grasp")), None)
            if rel is not None and rel.kind == "grasp":
                raise ReplayError(f"task {rel.index}: a grasp while holding {g.object}")
            opening = None
            if rel is not None:
                oe = events.get(rel.index, [])
                if len(oe) != 1 or oe[0]["to"] != "open":
                    raise ReplayError(f"release task {rel.index}: expected one posture event to `open`")
                opening = oe[0]
            start = close["end_time"]
            end = opening["start_time"] if opening else math.inf
            if hand_idx:
                # The fingers close toward the named posture and stop where they meet the object
                # (issue 20, item 2): at the closing's end every finger joint lies between where
                # it started and the named posture (the contact itself is judged from the
                # geometry: GRASP_REACH, and the hand no deeper than PENETRATION_TOL in it).
                q_close, _ = sample_hand(np.array([close["start_time"], start]))
                want = np.array([hand.postures[posture][n] for n in hand.joint_order if n in traj.names])
                lo = np.minimum(q_close[0], want) - POSTURE_TOL
                hi = np.maximum(q_close[0], want) + POSTURE_TOL
                off = float(np.max(np.maximum(lo - q_close[1], q_close[1] - hi)))
                if off > 0.0:
                    self.problems.append(f"grasp task {g.index}: at {start:.3f} s the fingers are {off:.3f} "
                                         f"beyond the closing toward the `{posture}` posture the posture "
                                         "event closes to")
            how = "the release's posture event starts"
            # The fingers themselves: when do they leave the grasp posture?
            if hand_idx:
                grid = np.arange(start, min(end, traj.end) + 1e-9, 0.002)
                if len(grid):
                    q, _ = sample_hand(grid)
                    ref = q[0]
                    off = np.nonzero(np.max(np.abs(q - ref), axis=1) > POSTURE_TOL)[0]
                    if len(off) and grid[off[0]] < end - 1e-6:
                        end = float(grid[max(off[0] - 1, 0)])
                        how = "the fingers leave the grasp posture"
            open_end = opening["end_time"] if opening else math.inf
            if opening and open_end < end:
                open_end = end
            self.holds.append(Hold(g.object, g, rel, close, opening, start, end, open_end, how))

    def task_at(self, t):
        for s in reversed(self.segments):
            if s["start_time"] - 1e-9 <= t <= s["end_time"] + 1e-9:
                return s
        return self.segments[-1] if t > self.segments[-1]["end_time"] else self.segments[0]

    def where(self, t):
        s = self.task_at(t)
        return f"task {s['task']} {self.tasks[s['task']].keyword}/{s['step']}, line {s['line']}"

    def held_at(self, t):
        for h in self.holds:
            if h.start <= t < h.end:
                return h
        return None

    def hold_of(self, obj, t):
        """The hold whose grasp..release window contains t for object obj."""
        for h in self.holds:
            a = self.span[h.grasp.index][0]
            b = self.span[h.release.index][1] if h.release else math.inf
            if h.object == obj and a - 1e-9 <= t <= b + 1e-9:
                return h
        return None

    def held_contact_allowed(self, h: Hold, other: str, t, items):
        """May held object h.object touch scene item `other` at time t (it is held then)?"""
        g = h.grasp.index
        obj = items[h.object]
        nxt = self.tasks[g + 1] if g + 1 < len(self.tasks) else None
        support = supports_of(obj, items)
        if other in support:
            lift_end = self.span[g][1]
            if nxt is not None and nxt.kind == "ptg11":
                lift_end = self.span[nxt.index][1]
            if t <= lift_end + 1e-9:
                return True
        rel_end = self.span[h.release.index][1] if h.release else math.inf
        for task in self.tasks[g + 1:(h.release.index if h.release else len(self.tasks))]:
            if task.kind == "ptg13" and surface_owner(task.surface, items) == other:
                if self.span[task.index][0] - 1e-9 <= t <= rel_end + 1e-9:
                    return True
            if task.kind == "wipe" and surface_owner(task.surface, items) == other:
                if self.span[g][0] - 1e-9 <= t <= rel_end + 1e-9:
                    return True
        return False


def surface_owner(name, items):
    """The scene item whose material a surface name stands for."""
    it = items[name]
    if it.kind == "surface":
        return surface_fixture(it, items) or name
    return name


def supports_of(obj, items):
    out = set()
    if obj.on is not None:
        out.add(surface_owner(obj.on, items))
    return out


# ---------------------------------------------------------------------------------------------
# One case

@dataclass
class PairRecord:
    depth: float = 0.0
    time: float = 0.0
    where: str = ""


@dataclass
class Result:
    name: str
    failures: list = field(default_factory=list)   # strings
    notes: list = field(default_factory=list)
    collisions: dict = field(default_factory=dict)   # (a, b, task) -> PairRecord (disallowed, deepest)
    allowed: dict = field(default_factory=dict)      # (a, b, task) -> PairRecord (allowed, deepest)
    objects: list = field(default_factory=list)      # strings
    metrics: dict = field(default_factory=dict)      # "cup.place_error" -> m, "drawer.opening" -> m or rad, ...
    seconds: float = 0.0
    replayed: bool = True                            # False: the case could not be replayed (see failures)
    object_checks: dict = field(default_factory=dict)    # scene item -> its lines of `objects`
    object_failures: dict = field(default_factory=dict)  # scene item -> its failures (also in `failures`)

    @property
    def ok(self):
        return not self.failures

    def object_check(self, name, line):
        self.objects.append(line)
        self.object_checks.setdefault(name, []).append(line)

    def object_failure(self, name, text):
        self.failures.append(text)
        self.object_failures.setdefault(name, []).append(text)


class Replay:
    def __init__(self, target: Target, program: Program, doc: dict):
        if mujoco is None:
            raise ReplayError(f"the mujoco Python package is not importable: {MUJOCO_IMPORT_ERROR}")
        self.t, self.p = target, program
        self.traj = Trajectory(doc)
        if doc.get("hand") != target.hand.name:
            raise ReplayError(f"the trajectory is for hand {doc.get('hand')!r}, the target carries {target.hand.name!r}")
        if program.hand is not None and program.hand[1] != target.hand.name:
            raise ReplayError(f"the program declares hand {program.hand[1]}, the target carries {target.hand.name}")
        # First pass: the robot alone, to find the front of its stationary body.
        first = ModelBuilder(target, program, cut=None)
        m0 = mujoco.MjModel.from_xml_string(first.build())
        d0 = mujoco.MjData(m0)
        mujoco.mj_kinematics(m0, d0)
        self.cut = self.stand_cut(m0, d0, first.geoms)
        builder = ModelBuilder(target, program, cut=self.cut)
        self.xml = builder.build()
        self.mk = mujoco.MjModel.from_xml_string(self.xml)   # the penetration check
        self.md = mujoco.MjModel.from_xml_string(self.xml)   # the dynamics
        self.dk, self.dd = mujoco.MjData(self.mk), mujoco.MjData(self.md)
        self.info = {}
        for name, gi in builder.geoms.items():
            self.info[mujoco.mj_name2id(self.mk, mujoco.mjtObj.mjOBJ_GEOM, name)] = gi
        self.ginfo = [self.info.get(g) for g in range(self.mk.ngeom)]
        # joints
        jid = lambda n: mujoco.mj_name2id(self.mk, mujoco.mjtObj.mjOBJ_JOINT, f"J:{n}")
        self.robot_q, self.robot_v, self.traj_cols = [], [], []
        model_joints = list(target.chain_joints) + list(target.hand.joint_order)
        for n in model_joints:
            if n not in self.traj.names:
                raise ReplayError(f"the trajectory has no joint {n}")
        for k, n in enumerate(self.traj.names):
            j = jid(n)
            if j < 0 and n in target.hand.joints and target.hand.articulation is None:
                continue  # a hand without tests/replay/hands/<hand>.toml: its file's shapes, fingers still
            if j < 0:
                raise ReplayError(f"the trajectory's joint {n} is not a joint of {target.name} or its hand")
            self.robot_q.append(self.mk.jnt_qposadr[j])
            self.robot_v.append(self.mk.jnt_dofadr[j])
            self.traj_cols.append(k)
        self.robot_q, self.robot_v = np.array(self.robot_q), np.array(self.robot_v)
        self.traj_cols = np.array(self.traj_cols)
        self.limits = []
        for k, n in enumerate(self.traj.names):
            if n in target.urdf.joints:
                j = target.urdf.joints[n]
                self.limits.append((k, n, j.lower, j.upper))
            else:
                _, lo, hi = target.hand.joints[n]
                self.limits.append((k, n, lo, hi))
        self.items = program.items
        self.dyn = {}   # item name -> (qposadr, dofadr, body id) for objects, drawers, doors
        for it in self.items.values():
            if it.kind in ("object", "drawer", "door"):
                j = jid(it.name)
                self.dyn[it.name] = (self.mk.jnt_qposadr[j], self.mk.jnt_dofadr[j],
                                     mujoco.mj_name2id(self.mk, mujoco.mjtObj.mjOBJ_BODY, f"O:{it.name}"))
        self.mount_body = mujoco.mj_name2id(self.mk, mujoco.mjtObj.mjOBJ_BODY, "H:mount")
        tool = target.hand.tool
        self.tool_body = mujoco.mj_name2id(self.mk, mujoco.mjtObj.mjOBJ_BODY, f"H:{tool}")
        self.item_geoms = {}
        self.hand_geoms = []
        for g, gi in enumerate(self.ginfo):
            if gi is None:
                continue
            if gi.side == "scene":
                self.item_geoms.setdefault(gi.owner, []).append(g)
            elif gi.kind == "hand":
                self.hand_geoms.append(g)
        self.stationary = {g for g, gi in enumerate(self.ginfo)
                           if gi is not None and gi.side == "robot"
                           and self.mk.body_weldid[self.mk.geom_bodyid[g]] == 0}
        self.timeline = Timeline(program, self.traj, target.hand, self.sample_hand)
        self.setup_contacts()

    # -- set-up -------------------------------------------------------------------------------

    def sample_hand(self, times):
        q, v = self.traj.sample(times)
        cols = [self.traj.names.index(n) for n in self.t.hand.joint_order if n in self.traj.names]
        return q[:, cols], v[:, cols]

    def stand_cut(self, m, d, geoms):
        """Per unbounded surface: (toward, front). The surface is cut by the plane normal to it
        through the front of the robot's stationary body (the links no chain joint moves), facing
        from the chain's base toward the world origin (docs: ARCHITECTURE.md, collision/)."""
        base = self.t.world_from_base[:3, 3]
        out = {}
        for it in self.p.items.values():
            if it.kind != "surface" or surface_fixture(it, self.p.items) is not None:
                continue
            n = it.normal / np.linalg.norm(it.normal)
            flat = lambda v: v - n * (n @ v)
            toward = None
            for v in (flat(-base), flat(self.t.world_from_base[:3, :3] @ np.array([1.0, 0, 0]))):
                if np.linalg.norm(v) > 1e-6:
                    toward = v / np.linalg.norm(v)
                    break
            if toward is None:
                continue
            front = float(toward @ base)
            for name, gi in geoms.items():
                g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name)
                if gi.side != "robot" or m.body_weldid[m.geom_bodyid[g]] != 0:
                    continue
                front = max(front, geom_extent(m, d, g, toward))
            out[it.name] = (toward, front)
        return out

    def setup_contacts(self):
        mk, md = self.mk, self.md
        # Penetration check: robot (and, while held, the held object) against the scene.
        # Bits: 1 = against the scene, 2 = against the held object (arm links only: the hand holds it).
        for g, gi in enumerate(self.ginfo):
            if gi is None:
                continue
            if gi.side == "robot":
                mk.geom_contype[g], mk.geom_conaffinity[g] = (1 if gi.kind == "hand" else 3), 0
            elif gi.kind == "surface-plane":
                mk.geom_contype[g], mk.geom_conaffinity[g] = 0, 0
            else:
                mk.geom_contype[g], mk.geom_conaffinity[g] = 0, 1
        # Dynamics: bit 0 the static scene, one bit per dynamic body; the robot touches only
        # dynamic bodies; drawers and doors do not touch the static scene (their cabinet).
        bits = {}
        for k, name in enumerate(self.dyn):
            if k >= 30:
                raise ReplayError("more than 30 objects, drawers and doors")
            bits[name] = 1 << (k + 1)
        allbits = sum(bits.values())
        self.bits = bits
        for g, gi in enumerate(self.ginfo):
            if gi is None:
                continue
            if gi.side == "robot":
                md.geom_contype[g], md.geom_conaffinity[g] = 0, allbits
            elif gi.kind in ("surface", "fixture"):
                # the cut boxes are for the penetration check; the planes carry the dynamics
                on = gi.kind == "fixture"
                md.geom_contype[g], md.geom_conaffinity[g] = (1, 0) if on else (0, 0)
            elif gi.kind == "surface-plane":
                md.geom_contype[g], md.geom_conaffinity[g] = 1, 0
            elif gi.kind == "object":
                md.geom_contype[g], md.geom_conaffinity[g] = bits[gi.owner], 1 | allbits
            else:  # drawer, door
                md.geom_contype[g], md.geom_conaffinity[g] = bits[gi.owner], allbits

    def ghost(self, geoms, obj, on):
        b = self.bits[obj]
        for g in geoms:
            if on:
                self.md.geom_conaffinity[g] &= ~b
            else:
                self.md.geom_conaffinity[g] |= b

    # -- the run ------------------------------------------------------------------------------

    def run(self, name="case", verbose=False):
        t0 = time.monotonic()
        res = Result(name)
        tl, items = self.timeline, self.items
        md, dd = self.md, self.dd
        T = self.traj.end + SETTLE
        for h in tl.holds:
            if h.end != math.inf:
                T = max(T, h.end + SETTLE)
        nsteps = int(math.ceil(T / SIM_DT))
        times = np.arange(nsteps + 1) * SIM_DT
        Q, V = self.traj.sample(times)
        past_end = times > self.traj.end
        V[past_end] = 0.0
        check_every = max(1, int(round(CHECK_DT / SIM_DT)))

        # joint limits on the interpolated trajectory
        for k, n, lo, hi in self.limits:
            col = Q[:, k]
            worst = max(lo - col.min(), col.max() - hi)
            if worst > 1e-4:
                i = int(np.argmax(np.maximum(lo - col, col - hi)))
                res.failures.append(f"joint {n} leaves its limits [{lo:.4f}, {hi:.4f}] by {worst:.4f} at {times[i]:.3f} s")

        # initial state
        mujoco.mj_resetData(md, dd)
        for name_, (qa, da, _) in self.dyn.items():
            it = items[name_]
            if it.kind == "object":
                dd.qpos[qa:qa + 3] = it.pos
                dd.qpos[qa + 3:qa + 7] = quat_wxyz(it.rot)
            else:
                dd.qpos[qa] = it.open
        initial = {n: self.body_pose(dd, n) for n in self.dyn if items[n].kind == "object"}
        self.initial_overlaps(dd)
        res.failures.extend(tl.problems)
        self.static_check(res, Q[0])
        self.check_fk(res)

        # per-hold state
        weld = {}            # object -> (mount_from_object) while held
        art0 = {}            # articulated -> (tool position, opening) at the hold's start
        frozen = {}          # object -> pose while the hand closes on it
        ghosted = {}         # object -> set of hand geoms not yet clear of it after release
        hold_state = {id(h): "before" for h in tl.holds}
        hand_depth = {}      # object -> list of (t, depth, part)
        prev_pose = {}
        art_track = {}       # articulated -> list of (t, drift, opening)
        wipe_track = {}      # object -> list of (t, centre, gap)
        release_gap = {}
        grasp_gap = {}

        for k in range(nsteps + 1):
            t = times[k]
            dd.qpos[self.robot_q] = Q[k, self.traj_cols]
            dd.qvel[self.robot_v] = V[k, self.traj_cols]
            mujoco.mj_kinematics(md, dd)
            mount = self.xform(dd, self.mount_body)
            tool = self.xform(dd, self.tool_body)
            for h in tl.holds:
                obj = h.object
                it = items[obj]
                qa, da, bid = self.dyn[obj]
                state = hold_state[id(h)]
                g_start = tl.span[h.grasp.index][0]
                if state == "before" and t >= g_start - 1e-9:
                    state = "closing"
                    frozen[obj] = self.body_pose(dd, obj) if it.kind == "object" else dd.qpos[qa]
                    self.ghost(self.hand_geoms, obj, True)
                if state == "closing" and t >= h.start - 1e-9:
                    state = "held"
                    if it.kind == "object":
                        weld[obj] = inv(mount) @ pose_matrix(frozen[obj])
                    else:
                        art0[obj] = (tool.copy(), float(dd.qpos[qa]))
                    if it.kind == "object":
                        grasp_gap[obj] = self.gap(md, dd, self.hand_geoms, self.item_geoms[obj])
                    else:
                        grasp_gap[obj] = float(np.linalg.norm(tool[:3, 3] - handle_at(it, float(dd.qpos[qa]))))
                if state == "held" and t >= h.end - 1e-9:
                    state = "released"
                    weld.pop(obj, None)
                    art0.pop(obj, None)
                    self.unghost_clear(obj, set(self.hand_geoms), ghosted)
                    if it.kind == "object":
                        release_gap[obj] = self.release_support(h, dd)
                hold_state[id(h)] = state
                if state == "closing":
                    if it.kind == "object":
                        self.set_pose(dd, obj, frozen[obj], np.zeros(6))
                    else:
                        dd.qpos[qa] = frozen[obj]
                        dd.qvel[da] = 0.0
                elif state == "held":
                    if it.kind == "object":
                        pose = mount @ weld[obj]
                        vel = np.zeros(6)
                        if obj in prev_pose:
                            vel = twist(prev_pose[obj], pose, SIM_DT)
                        prev_pose[obj] = pose
                        self.set_pose(dd, obj, (pose[:3, 3], quat_wxyz(pose[:3, :3])), vel)
                    else:
                        s, drift = self.follow(it, art0[obj], tool)
                        dd.qpos[qa] = s
                        dd.qvel[da] = 0.0
                        art_track.setdefault(obj, []).append((t, drift, s))
                elif state == "released" and obj in ghosted and ghosted[obj]:
                    self.unghost_clear(obj, ghosted[obj], ghosted)
            # wipe bookkeeping
            h_now = tl.held_at(t)
            if h_now is not None:
                wt = tl.tasks[tl.task_at(t)["task"]]
                if wt.kind == "wipe":
                    c = self.body_pose(dd, h_now.object)[0]
                    wipe_track.setdefault(h_now.object, []).append((t, c.copy(), self.surface_gap(h_now.object, wt.surface, dd)))
            if k % check_every == 0:
                self.check_step(t, dd, res, hand_depth)
            if k < nsteps:
                mujoco.mj_step(md, dd)

        self.judge_hand_contacts(hand_depth, res)
        self.judge_objects(res, initial, release_gap, grasp_gap, art_track, wipe_track)
        for (a, b, _), r in sorted(res.collisions.items(), key=lambda kv: -kv[1].depth):
            if r.depth > PENETRATION_TOL:
                res.failures.append(f"{a} is {r.depth * 1000:.1f} mm into {b} at {r.time:.3f} s ({r.where})")
        res.seconds = time.monotonic() - t0
        return res

    # -- helpers ------------------------------------------------------------------------------

    @staticmethod
    def xform(d, body):
        t = np.eye(4)
        t[:3, :3] = d.xmat[body].reshape(3, 3)
        t[:3, 3] = d.xpos[body]
        return t

    def body_pose(self, d, name):
        qa = self.dyn[name][0]
        return d.qpos[qa:qa + 3].copy(), d.qpos[qa + 3:qa + 7].copy()

    def set_pose(self, d, name, pose, vel):
        qa, da, _ = self.dyn[name]
        d.qpos[qa:qa + 3] = pose[0]
        d.qpos[qa + 3:qa + 7] = pose[1]
        d.qvel[da:da + 6] = vel

    def follow(self, it, start, tool):
        """Where a drawer or door is when the hand that holds it is at `tool`, and how far the hand
        is off the drawer's rails or the door's arc (m)."""
        p0, s0 = start[0][:3, 3], start[1]
        p = tool[:3, 3]
        u = it.axis / np.linalg.norm(it.axis)
        if it.kind == "drawer":
            dp = p - p0
            along = float(dp @ u)
            return s0 + along, float(np.linalg.norm(dp - along * u))
        c = it.hinge_at
        r0, r = p0 - c, p - c
        a0, a = r0 @ u, r @ u
        r0p, rp = r0 - a0 * u, r - a * u
        ang = math.atan2(float(np.cross(r0p, rp) @ u), float(r0p @ rp))
        drift = math.hypot(np.linalg.norm(rp) - np.linalg.norm(r0p), a - a0)
        return s0 + ang, drift

    @staticmethod
    def gap(m, d, geoms_a, geoms_b):
        """Smallest signed distance (m) between two sets of geoms (capped at 1 m)."""
        best = math.inf
        for ga in geoms_a:
            for gb in geoms_b:
                best = min(best, mujoco.mj_geomDistance(m, d, ga, gb, 1.0, None))
        return best

    def unghost_clear(self, obj, candidates, ghosted):
        """Give back contact with `obj` to every hand geom in `candidates` that is clear of it."""
        md, dd = self.md, self.dd
        still = set()
        for g in candidates:
            d = min(mujoco.mj_geomDistance(md, dd, g, gb, 0.01, None) for gb in self.item_geoms[obj])
            if d > 0.0005:
                self.ghost([g], obj, False)
            else:
                still.add(g)
        ghosted[obj] = still

    def place_target(self, h: Hold):
        """(target item, surface normal) of the ptg13 or wipe before the release of hold h."""
        tl = self.timeline
        last = tl.tasks[h.release.index - 1] if h.release and h.release.index > 0 else None
        if last is None or last.kind not in ("ptg13", "wipe"):
            return None, None, last
        tgt = self.items[last.surface]
        n = tgt.normal if tgt.kind == "surface" else (last.surface_axis if last.surface_axis is not None else np.array([0, 0, 1.0]))
        return surface_owner(last.surface, self.items), n / np.linalg.norm(n), last

    def release_support(self, h: Hold, d):
        owner, n, last = self.place_target(h)
        if owner is None:
            return (None, math.inf, last)
        return (owner, self.gap(self.md, d, self.item_geoms[h.object], self.target_geoms(owner)), last)

    def target_geoms(self, owner):
        """Geoms that stand for a scene item in the dynamics (a surface: its plane)."""
        gs = self.item_geoms.get(owner, [])
        planes = [g for g in gs if self.ginfo[g].kind == "surface-plane"]
        return planes or gs

    def surface_gap(self, obj, surface, d):
        return self.gap(self.md, d, self.item_geoms[obj], self.target_geoms(surface_owner(surface, self.items)))

    def initial_overlaps(self, d):
        """The scene must start physically possible: no two bodies of it inside each other (more than
        1 mm; resting contact is 0). An error, not a failure: the program, not the trajectory, is wrong."""
        md = self.md
        mujoco.mj_kinematics(md, d)
        names = [n for n, it in self.items.items() if it.kind != "surface"]
        solids = {n: self.item_geoms[n] for n in names}
        for n, gs in self.item_geoms.items():
            if self.items[n].kind == "surface":
                solids[n] = [g for g in gs if self.ginfo[g].kind == "surface-plane"]
        keys = list(solids)
        for i, a in enumerate(keys):
            for b in keys[i + 1:]:
                if self.items[a].kind == "surface" and self.items[b].kind == "surface":
                    continue
                if {self.items[a].kind, self.items[b].kind} & {"drawer", "door"} and \
                        {self.items[a].kind, self.items[b].kind} & {"surface"}:
                    continue  # a drawer or door stands in its cabinet, on whatever it is on
                dist = min((mujoco.mj_geomDistance(md, d, ga, gb, 0.01, None)
                            for ga in solids[a] for gb in solids[b]), default=math.inf)
                if dist < -0.001:
                    raise ReplayError(f"the scene starts with {self.items[a].kind} {a} and {self.items[b].kind} {b} "
                                      f"{-dist * 1000:.1f} mm inside each other")

    def static_check(self, res, q0):
        """The stationary links against the fixtures (static against static: MuJoCo's own contact
        filter skips those pairs, so they are measured once here). Not against surfaces: the
        surfaces are cut at the stationary body's front by construction."""
        mk, dk = self.mk, self.dk
        dk.qpos[:] = self.dd.qpos
        dk.qpos[self.robot_q] = q0[self.traj_cols]
        mujoco.mj_kinematics(mk, dk)
        for g in self.stationary:
            for name, gs in self.item_geoms.items():
                if self.items[name].kind != "fixture":
                    continue
                for gb in gs:
                    dist = mujoco.mj_geomDistance(mk, dk, g, gb, 0.05, None)
                    if dist < 0:
                        key = (self.ginfo[g].label, self.ginfo[gb].label, 0)
                        rec = res.collisions.setdefault(key, PairRecord())
                        if -dist > rec.depth:
                            rec.depth, rec.time, rec.where = -dist, 0.0, "the robot's stationary body, always"

    def check_fk(self, res):
        """The replay's forward kinematics against the tool poses the JSON records with the
        guarded descents' goals, an agreement check between two independent implementations:
        positions within 1 mm; orientations within the compiler's own deviation bound (2 deg), since
        those poses are the planned ones and the joint values the compiler's IK solutions of them."""
        dp = dr = 0.0
        mk, dk = self.mk, self.dk
        for g in self.traj.doc.get("guarded", []):
            for st in g["steps"]:
                dk.qpos[self.robot_q] = np.array(st["positions"])[self.traj_cols]
                mujoco.mj_kinematics(mk, dk)
                p = dk.xpos[self.tool_body]
                dp = max(dp, float(np.linalg.norm(p - np.array(st["pose"]["position"]))))
                x, y, z, w = st["pose"]["orientation"]
                r = quat_matrix([w, x, y, z])
                dr = max(dr, rotation_angle(r.T @ dk.xmat[self.tool_body].reshape(3, 3)))
        if dp > 0.001 or dr > math.radians(2.0):
            res.failures.append(f"the replay's tool pose differs from the JSON's guarded goals by {dp * 1000:.2f} mm, "
                                f"{math.degrees(dr):.2f} deg (the robot model, mount or tool frame disagree)")
        elif self.traj.doc.get("guarded"):
            res.notes.append(f"tool pose agrees with the JSON's guarded goals: {dp * 1e6:.2f} um, {math.degrees(dr):.3f} deg")

    def check_step(self, t, dd, res, hand_depth):
        mk, dk, tl = self.mk, self.dk, self.timeline
        dk.qpos[:] = dd.qpos
        held = tl.held_at(t)
        if held is not None and self.items[held.object].kind == "object":
            for g in self.item_geoms[held.object]:
                mk.geom_contype[g], mk.geom_conaffinity[g] = 1, 2
        mujoco.mj_kinematics(mk, dk)
        mujoco.mj_collision(mk, dk)
        if held is not None and self.items[held.object].kind == "object":
            for g in self.item_geoms[held.object]:
                mk.geom_contype[g], mk.geom_conaffinity[g] = 0, 1
        best_hand = {}
        carried = held.object if held is not None and self.items[held.object].kind == "object" else None
        for i in range(dk.ncon):
            c = dk.contact[i]
            if c.dist >= 0:
                continue
            a, b = self.ginfo[c.geom[0]], self.ginfo[c.geom[1]]
            is_held = lambda gi: carried is not None and gi.side == "scene" and gi.owner == carried
            if a.side == "scene" and not is_held(a):
                a, b = b, a
            if is_held(a) and b.side == "robot":
                a, b = b, a   # an arm link against the held object: the link first
            depth = -c.dist
            if is_held(a):
                label = f"held object {a.owner}"
                allowed = tl.held_contact_allowed(held, b.owner, t, self.items)
                b_label = b.label
                if allowed and depth > PRESS_TOL:
                    allowed = False
                    b_label = f"{b.label} (pressed deeper than the {PRESS_TOL * 1000:.0f} mm a meant contact may)"
            else:
                label = a.label
                allowed = False
                b_label = f"held object {b.owner}" if is_held(b) else b.label
                if a.kind == "hand" and b.kind in ("object", "drawer", "door") and not is_held(b):
                    h = tl.hold_of(b.owner, t)
                    if h is not None:
                        # judged after the run (judge_hand_contacts): per hand part, the approach
                        # no deeper than the closing, the depart no deeper than the opening
                        k = (b.owner, a.owner)
                        best_hand[k] = max(best_hand.get(k, 0.0), depth)
                        continue
            key = (label, b_label, tl.task_at(t)["task"])
            rec = (res.allowed if allowed else res.collisions).setdefault(key, PairRecord())
            if depth > rec.depth:
                rec.depth, rec.time, rec.where = depth, t, tl.where(t)
        for (obj, part), depth in best_hand.items():
            hand_depth.setdefault(obj, []).append((t, depth, part))

    def judge_hand_contacts(self, hand_depth, res):
        tl = self.timeline
        for obj, rows in hand_depth.items():
            for h in tl.holds:
                if h.object != obj:
                    continue
                g0 = tl.span[h.grasp.index][0]
                r1 = tl.span[h.release.index][1] if h.release else math.inf
                mine = [r for r in rows if g0 - 1e-9 <= r[0] <= r1 + 1e-9]
                if not mine:
                    continue
                close0 = h.close["start_time"]
                closing, opening = {}, {}
                for t, d, part in mine:
                    if close0 - 1e-9 <= t <= h.start + 1e-9:
                        closing[part] = max(closing.get(part, 0.0), d)
                    if h.end - 1e-9 <= t <= h.open_end + 1e-9:
                        opening[part] = max(opening.get(part, 0.0), d)
                label = f"the hand on {self.items[obj].kind} {obj} (grasped)"
                rec = res.allowed.setdefault((label, f"{self.items[obj].kind} {obj}", h.grasp.index), PairRecord())
                for t, d, part in mine:
                    if t < close0 - 1e-9:
                        bound, phase = closing.get(part, 0.0), "approach"
                    elif t > h.open_end + 1e-9:
                        bound, phase = opening.get(part, 0.0), "depart"
                    else:
                        bound, phase = math.inf, None
                    if d > bound + PENETRATION_TOL:
                        key = (f"hand {part}", f"{self.items[obj].kind} {obj} (during the {phase}, "
                               f"deeper than while {'closing' if phase == 'approach' else 'opening'}: "
                               f"{bound * 1000:.1f} mm)", tl.task_at(t)["task"])
                        c = res.collisions.setdefault(key, PairRecord())
                        if d > c.depth:
                            c.depth, c.time, c.where = d, t, tl.where(t)
                    elif d > rec.depth:
                        rec.depth, rec.time, rec.where = d, t, f"{tl.where(t)}, hand {part}"
                # The hand on what it grasps, not in it (issue 20, item 2): while closing,
                # holding and opening no part deeper than the penetration tolerance.
                if rec.depth > PENETRATION_TOL:
                    key = (f"the hand ({rec.where.rsplit(', ', 1)[-1]})",
                           f"{self.items[obj].kind} {obj} (grasped: deeper than its surface)", h.grasp.index)
                    c = res.collisions.setdefault(key, PairRecord())
                    c.depth, c.time, c.where = rec.depth, rec.time, rec.where

    def final_pose(self, name):
        p, q = self.body_pose(self.dd, name)
        return p, quat_matrix(q)

    def judge_objects(self, res, initial, release_gap, grasp_gap, art_track, wipe_track):
        tl, items, dd = self.timeline, self.items, self.dd
        mujoco.mj_kinematics(self.md, dd)
        handled = set()
        for h in tl.holds:
            obj = h.object
            it = items[obj]
            gg = grasp_gap.get(obj, math.inf)
            if it.kind == "object" and self.t.hand.articulation is None:
                res.notes.append(f"{obj}: fingers not articulated, the grasp's contact is not checked")
            elif it.kind == "object" and gg > GRASP_REACH:
                res.object_failure(obj, f"{obj}: at the grasp ({h.start:.3f} s) the closed hand is {gg * 1000:.1f} mm "
                                    "from it: it closes on nothing")
            elif it.kind != "object" and gg > HANDLE_REACH:
                res.object_failure(obj, f"{obj}: at the grasp ({h.start:.3f} s) the tool frame is {gg * 1000:.1f} mm "
                                    "from the handle: it closes on nothing")
            elif it.kind != "object":
                res.notes.append(f"{obj}: the tool frame is {gg * 1000:.1f} mm from the handle at the grasp")
            if h.release is None:
                res.object_failure(obj, f"{obj} is still held at the end (no release)")
                continue
            res.notes.append(f"{obj}: held {h.start:.3f}..{h.end:.3f} s (until {h.how_end})")
            handled.add(obj)
            if it.kind == "object":
                self.judge_placed(res, h, initial, release_gap, wipe_track)
            else:
                self.judge_articulated(res, h, art_track.get(obj, []))
        for name, (p0, q0) in initial.items():
            if name in handled:
                continue
            p, r = self.final_pose(name)
            moved = float(np.linalg.norm(p - p0))
            tilt = math.acos(max(-1.0, min(1.0, float(quat_matrix(q0)[:, 2] @ r[:, 2]))))
            res.metrics.update({f"{name}.moved": moved, f"{name}.tilt": tilt})
            line = f"{name} (not handled): moved {moved * 1000:.1f} mm, tilted {math.degrees(tilt):.1f} deg"
            res.object_check(name, line)
            if moved > MOVE_TOL or tilt > TILT_TOL:
                res.object_failure(name, f"{name} was knocked: moved {moved * 1000:.1f} mm, tilted {math.degrees(tilt):.1f} deg"
                                    + self.touched_by(res, f"object {name}"))
        for it in items.values():
            if it.kind in ("drawer", "door") and it.name not in handled:
                qa = self.dyn[it.name][0]
                moved = abs(float(dd.qpos[qa]) - it.open)
                scale = 1.0 if it.kind == "drawer" else handle_radius(it)
                res.object_check(it.name, f"{it.name} (not handled): moved {moved * scale * 1000:.1f} mm")
                if moved * scale > MOVE_TOL:
                    res.object_failure(it.name, f"{it.name} was moved {moved * scale * 1000:.1f} mm"
                                        + self.touched_by(res, f"{it.kind} {it.name}"))

    @staticmethod
    def touched_by(res, label):
        """Who touched a scene item, first: the robot parts and held objects in contact with it."""
        hits = sorted((r.time, a, r.where) for (a, b, _), r in res.collisions.items() if b == label)
        if not hits:
            return " (by nothing of the robot: another object)"
        return f"; first touched by {hits[0][1]} at {hits[0][0]:.3f} s ({hits[0][2]})"

    def judge_placed(self, res, h, initial, release_gap, wipe_track):
        obj = h.object
        owner, n, last = self.place_target(h)
        p, r = self.final_pose(obj)
        _, da, _ = self.dyn[obj]
        v = np.linalg.norm(self.dd.qvel[da:da + 3])
        w = np.linalg.norm(self.dd.qvel[da + 3:da + 6])
        r0 = quat_matrix(initial[obj][1])
        tilt = math.acos(max(-1.0, min(1.0, float(r0[:, 2] @ r[:, 2]))))
        if owner is None:
            res.object_failure(obj, f"{obj} is released after `{last.keyword if last else 'nothing'}`, not after a place or wipe: "
                                "it is dropped")
            return
        expected = self.expected_position(h, last)
        err = float(np.linalg.norm(p - expected))
        gap = self.gap(self.md, self.dd, self.item_geoms[obj], self.target_geoms(owner))
        rel_owner, rel_gap, _ = release_gap.get(obj, (None, math.inf, None))
        res.metrics.update({f"{obj}.place_error": err, f"{obj}.gap": gap, f"{obj}.tilt": tilt,
                            f"{obj}.speed": float(v), f"{obj}.release_gap": rel_gap})
        line = (f"{obj} -> {owner}: ends {err * 1000:.1f} mm from its target {fmt_vec(expected)}, "
                f"gap {gap * 1000:.1f} mm, tilt {math.degrees(tilt):.1f} deg, speed {v * 1000:.1f} mm/s; "
                f"released {rel_gap * 1000:.1f} mm above it")
        res.object_check(obj, line)
        if rel_gap > SUPPORT_GAP:
            res.object_failure(obj, f"{obj} is released {rel_gap * 1000:.1f} mm above {owner} at {h.end:.3f} s "
                                f"({self.timeline.where(h.end)}): not yet placed")
        if err > PLACE_TOL:
            res.object_failure(obj, f"{obj} ends {err * 1000:.1f} mm from its target on {owner} (at {fmt_vec(p)}, "
                                f"target {fmt_vec(expected)})")
        if gap > SUPPORT_GAP:
            res.object_failure(obj, f"{obj} does not end on {owner} (gap {gap * 1000:.1f} mm)")
        if tilt > TILT_TOL:
            res.object_failure(obj, f"{obj} ends tilted {math.degrees(tilt):.1f} deg")
        if v > REST_SPEED or w > REST_SPIN:
            res.object_failure(obj, f"{obj} is not at rest at the end ({v * 1000:.1f} mm/s, {w:.2f} rad/s)")
        if last.kind == "wipe":
            rows = wipe_track.get(obj, [])
            if not rows:
                res.object_failure(obj, f"{obj}: the wipe happened while it was not held")
                return
            lift = max(g for _, _, g in rows)
            if lift > SUPPORT_GAP:
                t_l = max(rows, key=lambda r_: r_[2])[0]
                res.object_failure(obj, f"{obj} leaves {owner} by {lift * 1000:.1f} mm during the wipe at {t_l:.3f} s")
            for k, pt in enumerate(last.points):
                dmin = min(float(np.linalg.norm(c - pt)) for _, c, _ in rows)
                if dmin > PLACE_TOL:
                    res.object_failure(obj, f"{obj}: the wipe passes {dmin * 1000:.1f} mm from via point {k} {fmt_vec(pt)}")
            res.object_check(obj, f"{obj}: wipe keeps contact (largest gap {lift * 1000:.1f} mm)")

    def expected_position(self, h, last):
        """The held object's programmed centre after its last task before the release: the scene
        position, moved by each lift, set by each bring's last via point, then put down on the place
        target along its normal (or the wipe's last via point)."""
        obj = self.items[h.object]
        pos = obj.pos.copy()
        for task in self.timeline.tasks[h.grasp.index + 1:h.release.index]:
            if task.kind == "ptg11":
                pos = pos + task.direction / np.linalg.norm(task.direction) * task.distance
            elif task.kind in ("ptg12", "wipe"):
                pos = task.points[-1].copy()
            elif task.kind == "ptg13":
                owner, n, _ = self.place_target(h)
                level = surface_level(self.items, task.surface, n)
                pos = pos + n * (level + obj.shape.extent(obj.rot, -n) - n @ pos)
        return pos

    def judge_articulated(self, res, h, rows):
        it = self.items[h.object]
        qa = self.dyn[h.object][0]
        tasks = self.timeline.tasks[h.grasp.index + 1:h.release.index]
        expected = it.open
        u = it.axis / np.linalg.norm(it.axis)
        for task in tasks:
            if it.kind == "drawer" and task.kind == "ptg3":
                expected += task.distance * float(task.direction @ u)
            elif it.kind == "door" and task.kind == "ptg5":
                expected += task.angle * float(task.direction @ u)
            else:
                res.object_failure(it.name, f"{it.name}: task {task.index} `{task.keyword}` while holding a {it.kind}")
        final = float(self.dd.qpos[qa])
        scale = 1.0 if it.kind == "drawer" else handle_radius(it)
        unit = "mm" if it.kind == "drawer" else "deg"
        conv = (lambda x: x * 1000) if it.kind == "drawer" else math.degrees
        drift = max((d for _, d, _ in rows), default=0.0)
        lo, hi = (0.0, it.travel) if it.kind == "drawer" else (it.lower, it.upper)
        s_min = min((s for _, _, s in rows), default=final)
        s_max = max((s for _, _, s in rows), default=final)
        res.metrics.update({f"{it.name}.opening": final, f"{it.name}.commanded": expected, f"{it.name}.drift": drift})
        res.object_check(it.name, f"{it.name}: opening ends {conv(final):.1f} {unit} (commanded {conv(expected):.1f} {unit}), "
                           f"the hand leaves its {'rails' if it.kind == 'drawer' else 'arc'} by at most {drift * 1000:.1f} mm")
        if abs(final - expected) * scale > PLACE_TOL:
            res.object_failure(it.name, f"{it.name} ends at {conv(final):.1f} {unit}, commanded {conv(expected):.1f} {unit}")
        if drift > JOINT_DRIFT:
            t_d = max(rows, key=lambda r_: r_[1])[0]
            res.object_failure(it.name, f"the hand leaves {it.name}'s {'rails' if it.kind == 'drawer' else 'arc'} by "
                                f"{drift * 1000:.1f} mm at {t_d:.3f} s: it would jam or let go")
        if (lo - s_min) * scale > PLACE_TOL or (s_max - hi) * scale > PLACE_TOL:
            res.object_failure(it.name, f"{it.name} is driven outside its range [{conv(lo):.1f}, {conv(hi):.1f}] {unit} "
                                f"(reaches {conv(s_min):.1f}..{conv(s_max):.1f})")


def handle_at(it, state):
    """Where a drawer's or door's handle is at joint state `state` (the scene gives it closed)."""
    if it.kind == "drawer":
        return it.handle + it.axis / np.linalg.norm(it.axis) * state
    return it.hinge_at + axis_angle(it.axis, state) @ (it.handle - it.hinge_at)


def handle_radius(it):
    u = it.axis / np.linalg.norm(it.axis)
    r = it.handle - it.hinge_at
    return max(float(np.linalg.norm(r - (r @ u) * u)), 1e-3)


def surface_level(items, name, n):
    """n . p of the face `name` presents along n (a surface plane: its offset; an object or
    fixture: its face along n where the scene puts it)."""
    it = items[name]
    if it.kind == "surface":
        return float(it.offset * (it.normal @ n) / np.linalg.norm(it.normal))
    # an object or fixture: where the scene puts it (a target that was knocked is its own failure)
    return float(n @ it.pos) + it.shape.extent(it.rot, n)


def pose_matrix(pose):
    p, q = pose
    return transform(p, quat_matrix(q))


def twist(a, b, dt):
    """MuJoCo free-joint velocity (world linear, body-frame angular) from pose a to pose b."""
    lin = (b[:3, 3] - a[:3, 3]) / dt
    dr = a[:3, :3].T @ b[:3, :3]
    ang = rotation_angle(dr)
    if ang < 1e-12:
        w = np.zeros(3)
    else:
        w = np.array([dr[2, 1] - dr[1, 2], dr[0, 2] - dr[2, 0], dr[1, 0] - dr[0, 1]]) * ang / (2 * math.sin(ang))
    # a's frame and b's differ by a tiny rotation; express in b's frame approximately
    return np.concatenate([lin, w / dt])


def geom_extent(m, d, g, u):
    """max u . x over geom g (placed by d)."""
    c = d.geom_xpos[g]
    r = d.geom_xmat[g].reshape(3, 3)
    l = r.T @ u
    s = m.geom_size[g]
    typ = m.geom_type[g]
    if typ == mujoco.mjtGeom.mjGEOM_BOX:
        e = float(np.abs(l) @ s)
    elif typ == mujoco.mjtGeom.mjGEOM_CYLINDER:
        e = float(s[0] * math.hypot(l[0], l[1]) + s[1] * abs(l[2]))
    elif typ == mujoco.mjtGeom.mjGEOM_CAPSULE:
        e = float(s[1] * abs(l[2]) + s[0])
    elif typ == mujoco.mjtGeom.mjGEOM_SPHERE:
        e = float(s[0])
    elif typ == mujoco.mjtGeom.mjGEOM_ELLIPSOID:
        e = float(np.linalg.norm(s * l))
    else:
        raise ReplayError(f"geom type {typ} has no extent rule")
    return float(c @ u) + e


# ---------------------------------------------------------------------------------------------
# Running cases

def replay(doc, program_text, robot_dir, name="case", extra_scene="", verbose=False):
    program = parse_program(program_text, extra_scene)
    target = load_target(robot_dir)
    rp = Replay(target, program, doc)
    return rp.run(name, verbose)


def compile_case(lfoc, example, robot):
    proc = subprocess.run([lfoc, "compile", "--target", str(REPO / "robots" / robot), str(example)],
                          capture_output=True, text=True, cwd=REPO)
    if proc.returncode != 0:
        raise ReplayError(f"lfoc compile failed (exit {proc.returncode}): " + proc.stderr.strip()[-800:])
    return json.loads(proc.stdout)


def report(res: Result, verbose=False, out=sys.stdout):
    status = "PASS" if res.ok else "FAIL"
    worst = sorted(res.collisions.items(), key=lambda kv: -kv[1].depth)
    bad = [(k, r) for k, r in worst if r.depth > PENETRATION_TOL]
    head = f"{status} {res.name} ({res.seconds:.1f} s)"
    if bad:
        (a, b, _), r = bad[0]
        head += f": deepest {a} in {b} {r.depth * 1000:.1f} mm at {r.time:.3f} s"
    print(head, file=out)
    for f in res.failures:
        print(f"    - {f}", file=out)
    if verbose:
        for line in res.objects:
            print(f"    objects: {line}", file=out)
        for (a, b, _), r in sorted(res.allowed.items(), key=lambda kv: -kv[1].depth):
            print(f"    allowed: {a} / {b}: {r.depth * 1000:.1f} mm at {r.time:.3f} s ({r.where})", file=out)
        for (a, b, _), r in worst:
            if r.depth <= PENETRATION_TOL:
                print(f"    within tolerance: {a} / {b}: {r.depth * 1000:.1f} mm at {r.time:.3f} s", file=out)
        for n in res.notes:
            print(f"    note: {n}", file=out)
    out.flush()


def table(results, out=sys.stdout):
    """A markdown table of the findings: per case, per scene body and task, the deepest collision
    (part, depth, time) and the other parts in it too."""
    print("| case | verdict | collisions > 2 mm: scene body, task: deepest part, depth, time (other parts) | other failures |",
          file=out)
    print("|---|---|---|---|", file=out)
    for res in results:
        groups = {}
        for (a, b, task), r in res.collisions.items():
            if r.depth > PENETRATION_TOL:
                groups.setdefault((b, task), []).append((r.depth, a, r))
        rows = []
        for (b, task), hits in sorted(groups.items(), key=lambda kv: -max(h[0] for h in kv[1])):
            hits.sort(key=lambda h: -h[0])
            d, a, r = hits[0]
            others = f" (+{len(hits) - 1} more parts)" if len(hits) > 1 else ""
            rows.append(f"{b}, {r.where}: {a} {d * 1000:.1f} mm at {r.time:.2f} s{others}")
        other = [f for f in res.failures if " mm into " not in f]
        print(f"| {res.name} | {'PASS' if res.ok else 'FAIL'} | {'<br>'.join(rows) or '-'} | "
              f"{'<br>'.join(other) or '-'} |", file=out)


def _num(x, digits):
    """A JSON number at fixed precision; a non-finite value (an unmeasured gap) is null."""
    return round(float(x), digits) if math.isfinite(x) else None


def _penetration(key, r):
    (part, body, _), _ = key, r
    return {"part": part, "body": body, "depth_mm": _num(r.depth * 1000, 2), "time_s": _num(r.time, 3),
            "task": r.where}


def case_record(res: Result, example, robot):
    """One case of `--json`: the verdict, the deepest penetration of a part that may not touch what
    it touches (any depth; `null` when nothing did), every such contact deeper than the tolerance,
    the object checks and every failure. Deterministic: no timings, fixed precision, sorted."""
    worst = sorted(res.collisions.items(), key=lambda kv: (-kv[1].depth, kv[0][0], kv[0][1], kv[1].time))
    names = sorted(set(res.object_checks) | set(res.object_failures) | {k.split(".", 1)[0] for k in res.metrics})
    objects = [{"object": n, "pass": not res.object_failures.get(n),
                "metrics": {k.split(".", 1)[1]: _num(v, 6) for k, v in sorted(res.metrics.items())
                            if k.split(".", 1)[0] == n},
                "checks": res.object_checks.get(n, []), "failures": res.object_failures.get(n, [])}
               for n in names]
    return {"case": res.name, "example": example, "robot": robot, "pass": res.ok, "replayed": res.replayed,
            "deepest": _penetration(*worst[0]) if worst else None,
            "collisions": [_penetration(k, r) for k, r in worst if r.depth > PENETRATION_TOL],
            "objects": objects, "failures": res.failures}


def write_json(path, records):
    doc = {"format": "lfoc.replay/1", "penetration_tol_mm": PENETRATION_TOL * 1000,
           "passed": sum(r["pass"] for r in records), "failed": sum(not r["pass"] for r in records),
           "cases": records}
    Path(path).write_text(json.dumps(doc, indent=2, allow_nan=False) + "\n")


# Exit statuses: 0 every case passes, 1 some case fails, 2 usage, 3 the replay cannot run on this
# machine (mujoco is not importable, or the upstream reference files are absent): the Rust wrapper
# skips on 3, or fails when CI is set.
EXIT_CANNOT_RUN = 3


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--lfoc", help="the lfoc binary: compile every examples/*.lfo on every bundled robot")
    ap.add_argument("--only", action="append", help="an example name (e.g. shelf) or name/robot; repeatable")
    ap.add_argument("--robots", default=",".join(ROBOTS))
    ap.add_argument("--trajectory", help="replay this compiled JSON instead (with --program and --target)")
    ap.add_argument("--program", help="the program the trajectory was compiled from")
    ap.add_argument("--target", help="the robot directory (robots/<name>)")
    ap.add_argument("--extra-scene", default="", help="more scene items for the replay only (planted obstacles)")
    ap.add_argument("--hand-model", choices=["articulated", "envelope"], default="articulated",
                    help="articulated fingers (default) or the hand file's static open-posture envelope")
    ap.add_argument("--reference", metavar="DIR",
                    help=f"the upstream reference folder, holding robots/ (default: ${reference_hands.REFERENCE_ENV}, "
                         f"else {reference_hands.DEFAULT_REFERENCE})")
    ap.add_argument("--json", metavar="FILE", help="also write the results as JSON (format lfoc.replay/1)")
    ap.add_argument("-v", "--verbose", action="store_true")
    ap.add_argument("--table", action="store_true", help="also print a markdown table of the findings")
    args = ap.parse_args(argv)
    global HAND_MODEL
    HAND_MODEL = args.hand_model
    reference_hands.set_reference(args.reference)
    if mujoco is None:
        print(f"replay: cannot import mujoco ({MUJOCO_IMPORT_ERROR}); pip install mujoco", file=sys.stderr)
        return EXIT_CANNOT_RUN
    cases = []
    if args.trajectory:
        if not (args.program and args.target):
            ap.error("--trajectory needs --program and --target")
        cases.append((Path(args.program).stem, Path(args.target).name,
                      lambda: json.loads(Path(args.trajectory).read_text()), Path(args.program), Path(args.target)))
    elif args.lfoc:
        for ex in sorted((REPO / "examples").glob("*.lfo")):
            for robot in args.robots.split(","):
                name = f"{ex.stem}/{robot}"
                if args.only and not any(o in (ex.stem, name) for o in args.only):
                    continue
                cases.append((ex.stem, robot, (lambda ex=ex, robot=robot: compile_case(args.lfoc, ex, robot)), ex,
                              REPO / "robots" / robot))
    else:
        ap.error("give --lfoc BIN or --trajectory FILE")
    if not cases:
        print("replay: no case matches --only", file=sys.stderr)
        return 2
    try:
        # before compiling anything: a target whose hand needs the upstream reference, absent here
        for robot_dir in sorted({str(c[4]) for c in cases}):
            try:
                load_target(robot_dir)
            except ReplayError:
                pass  # reported by its cases
    except ReferenceMissing as e:
        print(f"replay: cannot run here: {e}", file=sys.stderr)
        return EXIT_CANNOT_RUN
    passed = failed = 0
    results, records = [], []
    t0 = time.monotonic()
    for example, robot, get_doc, program, robot_dir in cases:
        name = f"{example}/{robot}"
        try:
            doc = get_doc()
            res = replay(doc, program.read_text(), robot_dir, name, args.extra_scene, args.verbose)
        except ReplayError as e:
            res = Result(name, failures=[f"cannot replay: {e}"], replayed=False)
        report(res, args.verbose)
        results.append(res)
        records.append(case_record(res, example, robot))
        if res.ok:
            passed += 1
        else:
            failed += 1
    if args.table:
        table(results)
    if args.json:
        write_json(args.json, records)
    print(f"replay: {len(cases)} cases in {time.monotonic() - t0:.1f} s")
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
