#!/usr/bin/env python3
"""Self-tests of the physics replay (tests/replay/README.md, "Self-tests").

The replay is only worth its verdicts if it (1) reads what it models correctly and (2) bites: a
trajectory with a planted fault must fail. The planted faults edit the compiled JSON (a release
moved earlier) or the replay's scene only (an obstacle in the carry's path), never the compiled
program, so they test the replay and not the compiler.

Run:  LFOC=path/to/lfoc python3 -m unittest tests/replay/test_replay.py -v
      (LFOC defaults to target/release/lfoc or target/debug/lfoc when one exists)
"""

import copy
import contextlib
import io
import json
import math
import os
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import reference_hands as H  # noqa: E402
import replay as R  # noqa: E402

REPO = R.REPO


def lfoc_binary():
    for cand in (os.environ.get("LFOC"), REPO / "target" / "release" / "lfoc", REPO / "target" / "debug" / "lfoc"):
        if cand and Path(cand).exists():
            return str(cand)
    return None


_CACHE = {}


def compiled(example, robot):
    key = (example, robot)
    if key not in _CACHE:
        lfoc = lfoc_binary()
        if lfoc is None:
            raise unittest.SkipTest("no lfoc binary: set LFOC")
        _CACHE[key] = R.compile_case(lfoc, REPO / "examples" / f"{example}.lfo", robot)
    return copy.deepcopy(_CACHE[key])


def run(example, robot, doc=None, extra_scene=""):
    doc = compiled(example, robot) if doc is None else doc
    text = (REPO / "examples" / f"{example}.lfo").read_text()
    return R.replay(doc, text, REPO / "robots" / robot, f"{example}/{robot}", extra_scene)


def needs_mujoco(cls):
    return unittest.skipIf(R.mujoco is None, f"mujoco not importable: {R.MUJOCO_IMPORT_ERROR}")(cls)


# ---------------------------------------------------------------------------------------------
# Planted faults

def plant_early_release(doc, new_start, points=True, events=True):
    """Move the release's opening (the last posture event to `open`) to start at `new_start`,
    keeping its duration: in `hand_postures` (events) and in the points' finger joints (points),
    which then move from the grasp posture to open in that window and stay open after it."""
    doc = copy.deepcopy(doc)
    ev = [e for e in doc["hand_postures"] if e["to"] == "open"][-1]
    dur = ev["end_time"] - ev["start_time"]
    if points:
        hand = R.load_hand(REPO / "stdlib" / "hands" / f"{doc['hand']}.toml")
        names = doc["joint_names"]
        a = np.array([hand.postures[ev["from"]][n] for n in doc["hand_joints"]])
        b = np.array([hand.postures[ev["to"]][n] for n in doc["hand_joints"]])
        cols = [names.index(n) for n in doc["hand_joints"]]
        for p in doc["points"]:
            if p["time"] < new_start:
                continue
            s = min(1.0, (p["time"] - new_start) / dur)
            f = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
            df = (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4) / dur if s < 1 else 0.0
            ddf = (60 * s - 180 * s ** 2 + 120 * s ** 3) / dur ** 2 if s < 1 else 0.0
            for k, c in enumerate(cols):
                p["positions"][c] = float(a[k] + (b[k] - a[k]) * f)
                p["velocities"][c] = float((b[k] - a[k]) * df)
                p["accelerations"][c] = float((b[k] - a[k]) * ddf)
    if events:
        ev["start_time"], ev["end_time"] = new_start, new_start + dur
    return doc


def plant_preshape_grasp(doc):
    """Hold the first grasp's fingers at the hand file's preshape (the named grasp posture, which
    closes past any real object) from the end of its posture event to the start of the
    release's, as lfoc did before it stopped each finger on the object (issue 20, item 2)."""
    doc = copy.deepcopy(doc)
    close = [e for e in doc["hand_postures"] if e["to"] != "open"][0]
    opening = [e for e in doc["hand_postures"] if e["to"] == "open" and e["start_time"] >= close["end_time"]][0]
    hand = R.load_hand(REPO / "stdlib" / "hands" / f"{doc['hand']}.toml")
    names = doc["joint_names"]
    cols = [names.index(n) for n in doc["hand_joints"]]
    want = [hand.postures[close["to"]][n] for n in doc["hand_joints"]]
    for p in doc["points"]:
        if close["end_time"] <= p["time"] <= opening["start_time"]:
            for k, c in enumerate(cols):
                p["positions"][c] = float(want[k])
                p["velocities"][c] = 0.0
                p["accelerations"][c] = 0.0
    return doc


def segment_start(doc, kind, step=None, last=False):
    segs = [s for s in doc["segments"] if s["task_kind"] == kind and (step is None or s["step"] == step)]
    return (segs[-1] if last else segs[0])["start_time"]


def vias(example):
    prog = R.parse_program((REPO / "examples" / f"{example}.lfo").read_text())
    return [p for t in prog.tasks if t.kind == "ptg12" for p in t.points]


def first_via(example):
    return vias(example)[0]


# ---------------------------------------------------------------------------------------------

class ParsingTests(unittest.TestCase):
    def test_every_example_and_test_program_parses(self):
        files = sorted((REPO / "examples").glob("*.lfo")) + sorted((REPO / "tests" / "data" / "compile").glob("*.lfo"))
        self.assertGreaterEqual(len(files), 6)
        for f in files:
            p = R.parse_program(f.read_text())
            self.assertIn("table", p.items, f)
            self.assertTrue(p.tasks, f)

    def test_scene_values(self):
        p = R.parse_program((REPO / "examples" / "shelf.lfo").read_text())
        shelf, cup = p.items["shelf"], p.items["cup"]
        self.assertEqual(shelf.kind, "fixture")
        np.testing.assert_allclose(shelf.shape.size, [0.12, 0.25, 0.01])
        np.testing.assert_allclose(shelf.pos, [0.09, 0.075, 0.18])
        np.testing.assert_allclose(cup.shape.size, [0.035, 0.12])
        self.assertEqual(cup.on, "table")
        self.assertEqual([t.kind for t in p.tasks], ["grasp", "ptg11", "ptg12", "ptg12", "ptg12", "ptg13", "release"])
        np.testing.assert_allclose(p.tasks[4].points[0], [0.09, 0.08, 0.3])
        self.assertEqual(p.tasks[5].surface, "shelf")
        np.testing.assert_allclose(p.tasks[5].surface_axis, [0, 0, 1])
        d = R.parse_program((REPO / "examples" / "drawer.lfo").read_text()).items["drawer"]
        np.testing.assert_allclose(d.axis, [-1, 0, 0])
        self.assertAlmostEqual(d.travel, 0.10)
        np.testing.assert_allclose(d.handle, [0.15, -0.08, 0.05])
        door = R.parse_program((REPO / "examples" / "door.lfo").read_text()).items["door"]
        np.testing.assert_allclose(door.axis, [0, 0, -1])
        np.testing.assert_allclose(door.hinge_at, [0.15, 0, 0.125])
        self.assertAlmostEqual(door.upper, math.pi / 2)

    def test_units_and_language_reference_forms(self):
        items = R.parse_scene_items(
            "a = surface plane -x 15 cm; b = object box(10mm, 2 cm, .03 m) at (1, 2, 3) cm yaw 30 deg upright +z;"
            "c = object cylinder(r: 3 cm, h 20 cm) at (0, 0, 0.1) on a;"
            "d = object superquadric(a 3 cm, b 3 cm, c 3 cm, e1 1, e2 1) at (0, 0.05, 0.03);"
            "e = door box(2 cm, 20 cm, 25 cm) at (0.14, 0, 0.125) hinge -z at (0.14, 0.1, 0.125) "
            "range 0 deg to 90 deg open 10 deg handle (0.125, -0.08, 0.15);")
        np.testing.assert_allclose(items["a"].normal, [-1, 0, 0])
        self.assertAlmostEqual(items["a"].offset, 0.15)
        np.testing.assert_allclose(items["b"].shape.size, [0.01, 0.02, 0.03])
        np.testing.assert_allclose(items["b"].pos, [0.01, 0.02, 0.03])
        self.assertAlmostEqual(items["b"].yaw, math.radians(30))
        self.assertEqual(items["d"].shape.kind, "ellipsoid")
        self.assertAlmostEqual(items["e"].open, math.radians(10))

    def test_unsupported_scene_items_are_errors(self):
        bad = {
            "x = object torus(r 1 cm, h 2 cm) at (0, 0, 0);": "unknown shape",
            "x = object superquadric(a 3 cm, b 3 cm, c 3 cm, e1 0.5, e2 1) at (0, 0, 0);": "superquadric",
            "x = fixture box(1 cm, 1 cm, 1 cm) at (0, 0, 0) spin 3 deg;": "unexpected `spin`",
            "x = pedestal box(1 cm, 1 cm, 1 cm) at (0, 0, 0);": "unknown scene item kind",
            "x = object box(1 cm, 1 cm, 1) at (0, 0, 0);": "needs a unit",
            "x = drawer box(1 cm, 1 cm, 1 cm) at (0, 0, 0) rails -x handle (0, 0, 0);": "missing travel",
            "x = object box(1 cm, 1 cm, 1 cm) at (0, 0, 0) on y;": "names nothing",
        }
        for text, msg in bad.items():
            with self.assertRaises(R.ReplayError, msg=text) as cm:
                R.parse_scene_items(text)
            self.assertIn(msg, str(cm.exception), text)

    @needs_mujoco
    def test_a_scene_that_starts_interpenetrating_is_an_error(self):
        doc = compiled("place_on_plate", "fetch")
        text = (REPO / "examples" / "place_on_plate.lfo").read_text()
        with self.assertRaises(R.ReplayError) as cm:
            R.replay(doc, text, REPO / "robots" / "fetch",
                     extra_scene="planted = object box(4 cm, 4 cm, 4 cm) at (0.05, 0.1, 0.02) on table;")
        self.assertIn("object plate and object planted 15.0 mm inside each other", str(cm.exception))

    def test_holes_and_unknown_tasks_are_errors(self):
        base = "scene { table = surface plane +z 0 m; box = object box(1 cm, 1 cm, 1 cm) at (0, 0, 0.005) on table; }\n"
        for tail, msg in {"grasp box passive; ptg11 up hole(d);": "hole", "pour box;": "unknown task"}.items():
            with self.assertRaises(R.ReplayError) as cm:
                R.parse_program(base + tail)
            self.assertIn(msg, str(cm.exception))


class InterpolationTests(unittest.TestCase):
    def test_quintic_hermite_reproduces_a_quintic(self):
        rng = np.random.default_rng(7)
        c = rng.normal(size=(6, 3))                      # 3 joints, degree 5
        f = lambda t, d=0: sum(c[k] * math.prod(range(k - d + 1, k + 1)) * t ** (k - d)
                               for k in range(d, 6))
        times = [0.0, 0.013, 0.05, 0.07, 0.11, 0.2]
        doc = {"format": "lfoc.trajectory/1", "joint_names": ["a", "b", "c"],
               "points": [{"time": t, "positions": list(f(t)), "velocities": list(f(t, 1)),
                           "accelerations": list(f(t, 2))} for t in times]}
        tr = R.Trajectory(doc)
        ts = np.linspace(0, 0.2, 97)
        q, v = tr.sample(ts)
        np.testing.assert_allclose(q, np.array([f(t) for t in ts]), atol=1e-12)
        np.testing.assert_allclose(v, np.array([f(t, 1) for t in ts]), atol=1e-9)


@needs_mujoco
class ModelTests(unittest.TestCase):
    def test_forward_kinematics_matches_the_reference_oracles(self):
        import mujoco
        oracle = json.loads(H.reference_file("robots/fk_oracles.json", "The FK oracles").read_text())
        prog = R.parse_program("scene { table = surface plane +z 0 m; }")
        for robot in ("fetch", "nextage"):
            tg = R.load_target(REPO / "robots" / robot)
            b = R.ModelBuilder(tg, prog, cut=None)
            m = mujoco.MjModel.from_xml_string(b.build())
            d = mujoco.MjData(m)
            base = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"L:{tg.base}")
            for config, links in oracle["arms"][robot].items():
                for link, ref in links.items():
                    body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"L:{link}")
                    if body < 0:
                        continue  # gripper_link: a frame without geometry, not modelled
                    for n, q in zip(tg.chain_joints, ref["q"]):
                        d.qpos[m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"J:{n}")]] = q
                    mujoco.mj_kinematics(m, d)
                    base_from = R.inv(Replay_xform(d, base)) @ Replay_xform(d, body)
                    np.testing.assert_allclose(base_from[:3, 3], ref["pos"], atol=1e-9, err_msg=f"{robot} {config} {link}")
                    x, y, z, w = ref["quat_xyzw"]
                    self.assertLess(R.rotation_angle(R.quat_matrix([w, x, y, z]).T @ base_from[:3, :3]), 1e-6)
            # the hand: fingertips in the mount frame (rh_forearm) for the notes' configurations
            hand = oracle["shadow_hand_lite"]
            configs = {"open": {}, "pack": hand["pack"], "test_h": hand["test"]}
            mount = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "H:mount")
            for config, q in configs.items():
                for n in tg.hand.joint_order:
                    d.qpos[m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"J:{n}")]] = q.get(n, 0.0)
                mujoco.mj_kinematics(m, d)
                for frame, (link, off) in {"rh_palm": ("H:rh_palm", 0.0), "rh_fftip": ("F:rh_ffdistal", 0.026),
                                           "rh_mftip": ("F:rh_mfdistal", 0.026), "rh_rftip": ("F:rh_rfdistal", 0.026),
                                           "rh_thtip": ("F:rh_thdistal", 0.0275)}.items():
                    body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, link)
                    pose = R.inv(Replay_xform(d, mount)) @ Replay_xform(d, body) @ R.transform((0, 0, off))
                    np.testing.assert_allclose(pose[:3, 3], hand["results"][config][frame]["pos"], atol=1e-6,
                                               err_msg=f"{robot} hand {config} {frame}")

    def test_penetration_depths_of_primitives(self):
        """MuJoCo's contact depth for the pairs the replay meets (box, capsule, cylinder, sphere
        against a box), against the analytic depth."""
        import mujoco
        cases = [("box", "0.05 0.03 0.02", "0 0 0.013", 0.007),      # bottom face 7 mm under z = 0
                 ("capsule", "0.02 0.05", "0 0 0.015", 0.005),       # lying along x (quat below)
                 ("cylinder", "0.035 0.06", "0 0 0.052", 0.008),     # upright
                 ("cylinder", "0.035 0.06", "0 0 0.031", 0.004),     # lying on its side
                 ("sphere", "0.011", "0 0 0.002", 0.009)]
        for kind, size, pos, depth in cases:
            quat = "0.7071068 0 0.7071068 0" if (kind == "capsule" or pos.endswith("0.031")) else "1 0 0 0"
            xml = f"""<mujoco><option><flag filterparent="disable"/></option><worldbody>
              <geom type="box" size="5 5 5" pos="0 0 -5"/>
              <body pos="{pos}" quat="{quat}"><freejoint/><geom type="{kind}" size="{size}"/></body>
            </worldbody></mujoco>"""
            m = mujoco.MjModel.from_xml_string(xml)
            d = mujoco.MjData(m)
            mujoco.mj_forward(m, d)
            got = max(-d.contact[i].dist for i in range(d.ncon))
            self.assertAlmostEqual(got, depth, delta=2e-4, msg=f"{kind} {pos}")

    def test_the_table_is_cut_at_the_front_of_the_stand(self):
        doc = compiled("place_on_plate", "fetch")
        rp = R.Replay(R.load_target(REPO / "robots" / "fetch"),
                      R.parse_program((REPO / "examples" / "place_on_plate.lfo").read_text()), doc)
        toward, front = rp.cut["table"]
        np.testing.assert_allclose(toward, [1, 0, 0], atol=1e-12)
        self.assertAlmostEqual(front, -0.55 + 0.29, places=9)      # the base cylinder's front
        rp = R.Replay(R.load_target(REPO / "robots" / "nextage"),
                      R.parse_program((REPO / "examples" / "place_on_plate.lfo").read_text()),
                      compiled("place_on_plate", "nextage"))
        toward, front = rp.cut["table"]
        np.testing.assert_allclose(toward, np.array([0.525, -0.12, 0]) / math.hypot(0.525, 0.12), atol=1e-12)
        # the stand box (WAIST, centre x -0.1829, half 0.2937 x 0.2939), its corner along `toward`
        corner = np.array([-0.525 - 0.1829, 0.12, 0]) @ toward + 0.2937 * toward[0] + 0.2939 * -toward[1]
        self.assertAlmostEqual(front, corner, places=6)


class ReferenceHandTests(unittest.TestCase):
    """The Shadow Lite's fingers come from the upstream URDF at run time, changed as documented in
    reference_hands.py, and nothing else."""

    def test_the_fingers_are_upstream_with_the_documented_changes(self):
        u = R.load_hand(REPO / "stdlib" / "hands" / "shadow_lite.toml").articulation["urdf"]
        up = ET.parse(H.reference_file(H.SHADOW_LITE_SOURCE, "upstream")).getroot()
        self.assertEqual(u.root, "rh_palm")
        self.assertEqual(u.links["rh_palm"], [], "the palm's shapes are the hand file's")
        for j in up.findall("joint"):          # every joint below the palm, as upstream writes it
            if j.get("name") not in u.joints:
                continue
            o = j.find("origin")
            want = R.transform([float(v) for v in o.get("xyz").split()], R.rpy_matrix(*map(float, o.get("rpy").split())))
            np.testing.assert_array_equal(u.joints[j.get("name")].origin, want, j.get("name"))
        self.assertEqual(sorted(n for n, j in u.joints.items() if j.kind != "fixed"),
                         sorted(R.load_hand(REPO / "stdlib" / "hands" / "shadow_lite.toml").joints))
        self.assertNotIn("rh_fftip", u.links)      # frames without geometry are left out
        self.assertNotIn("rh_forearm", u.links)
        shapes = {l: [(c.kind, c.size, round(c.origin[2, 3], 6)) for c in cs] for l, cs in u.links.items()}
        for f in ("ff", "mf", "rf"):
            self.assertEqual(shapes[f"rh_{f}distal"], [("capsule", (0.009, 0.019), 0.0155)])   # z 0.006..0.025
            self.assertEqual(shapes[f"rh_{f}middle"], [("capsule", (0.007, 0.025), 0.0125)])   # cylinder + 2 spheres
            self.assertEqual(shapes[f"rh_{f}proximal"], [("cylinder", (0.007, 0.04), 0.025)])
        self.assertEqual(shapes["rh_thdistal"], [("capsule", (0.011, 0.02), 0.017)])          # z 0.007..0.027
        self.assertEqual([k for k, _, _ in shapes["rh_thmiddle"]], ["cylinder", "sphere", "cylinder"])

    def test_an_undocumented_mesh_is_an_error(self):
        up = ET.parse(H.reference_file(H.SHADOW_LITE_SOURCE, "upstream"))
        col = [l for l in up.getroot().findall("link") if l.get("name") == "rh_ffproximal"][0].find("collision")
        geom = col.find("geometry")
        geom.remove(geom[0])
        ET.SubElement(geom, "mesh", filename="package://sr_description/meshes/f_proximal.dae", scale="0.001 0.001 0.001")
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / H.SHADOW_LITE_SOURCE
            path.parent.mkdir(parents=True)
            up.write(path)
            H.set_reference(tmp)
            try:
                with self.assertRaises(R.ReplayError) as cm:
                    R.load_hand(REPO / "stdlib" / "hands" / "shadow_lite.toml")
            finally:
                H.set_reference(None)
        self.assertIn("link rh_ffproximal: collision mesh package://sr_description/meshes/f_proximal.dae has no "
                      "documented primitive", str(cm.exception))

    @unittest.skipIf(R.mujoco is None, "mujoco not importable")
    def test_without_the_reference_the_replay_stops_with_exit_3(self):
        err = io.StringIO()
        with tempfile.TemporaryDirectory() as tmp, contextlib.redirect_stderr(err):
            try:
                code = R.main(["--lfoc", "/nonexistent/lfoc", "--only", "shelf/fetch", "--reference", tmp])
            finally:
                H.set_reference(None)
        self.assertEqual(code, 3)
        self.assertIn("cannot run here: The Shadow Hand Lite's finger kinematics is read from the upstream "
                      "reference", err.getvalue())
        self.assertIn("LFOC_REFERENCE=DIR or --reference DIR", err.getvalue())


def Replay_xform(d, body):
    return R.Replay.xform(d, body)


@needs_mujoco
class CleanTrajectoryTests(unittest.TestCase):
    """The replay's object machinery (weld, release, settle) on unedited trajectories."""

    def test_place_on_plate_places_the_box_and_leaves_the_plate(self):
        for robot in ("fetch", "nextage"):
            res = run("place_on_plate", robot)
            self.assertFalse([f for f in res.failures if "box" in f or "plate" in f], res.failures)
            self.assertLess(res.metrics["box.place_error"], 0.005)
            self.assertLess(res.metrics["box.release_gap"], 0.001)
            self.assertLess(res.metrics["plate.moved"], 0.001)
            rec = json.loads(json.dumps(R.case_record(res, "place_on_plate", robot), allow_nan=False))
            self.assertEqual((rec["case"], rec["example"], rec["robot"]), (f"place_on_plate/{robot}", "place_on_plate", robot))
            self.assertEqual((rec["pass"], rec["replayed"], rec["collisions"], rec["failures"]), (True, True, [], []))
            objs = {o["object"]: o for o in rec["objects"]}
            self.assertEqual(sorted(objs), ["box", "plate"])
            self.assertTrue(objs["box"]["pass"] and objs["plate"]["pass"])
            self.assertLess(objs["box"]["metrics"]["place_error"], 0.005)
            self.assertTrue(objs["box"]["checks"][0].startswith("box -> plate: ends"), objs["box"])

    def test_shelf_places_the_cup_on_the_board(self):
        for robot in ("fetch", "nextage"):
            res = run("shelf", robot)
            self.assertFalse([f for f in res.failures if f.startswith("cup")], res.failures)
            self.assertLess(res.metrics["cup.place_error"], 0.005)
            self.assertLess(abs(res.metrics["cup.gap"]), 0.001)

    def test_drawer_and_door_follow_the_hand(self):
        with self.subTest("drawer/fetch"):
            try:
                res = run("drawer", "fetch")
            except R.ReplayError as e:
                # the compiler refuses the drawer today (KNOWN_UNREACHABLE in
                # crates/lfoc/tests/examples_compile.rs, which fails once it compiles again)
                self.assertIn("lfoc compile failed", str(e))
                self.skipTest(f"drawer/fetch does not compile, its replay is not checked: {str(e)[:200]}")
            self.assertAlmostEqual(res.metrics["drawer.commanded"], 0.10)
            self.assertAlmostEqual(res.metrics["drawer.opening"], 0.10, delta=0.003)
        res = run("door", "nextage")
        self.assertAlmostEqual(res.metrics["door.commanded"], math.radians(45))
        self.assertAlmostEqual(res.metrics["door.opening"], math.radians(45), delta=math.radians(1))


@needs_mujoco
class PlantedFaultTests(unittest.TestCase):
    """Each planted fault must make the replay fail, for the planted reason."""

    def assertCaught(self, res, *needles):
        text = "\n".join(res.failures)
        self.assertFalse(res.ok)
        for n in needles:
            self.assertIn(n, text, f"expected a failure mentioning {n!r}; got:\n{text}")

    # (a) a release moved earlier: the object drops from height

    def test_release_at_the_start_of_the_place_is_caught(self):
        for robot in ("fetch", "nextage"):
            doc = compiled("place_on_plate", robot)
            bad = plant_early_release(doc, segment_start(doc, "ptg13"))
            res = run("place_on_plate", robot, bad)
            self.assertCaught(res, "box is released", "mm above plate")

    def test_release_during_the_carry_drops_the_object_off_target(self):
        doc = compiled("shelf", "fetch")
        bad = plant_early_release(doc, segment_start(doc, "ptg12", last=True))
        res = run("shelf", "fetch", bad)
        self.assertCaught(res, "cup is released")
        # dropped from 5 cm while moving: it lands off its target, or tipped, or not at rest
        landing = [f for f in res.failures if f.startswith(("cup ends", "cup does not end", "cup is not at rest"))]
        self.assertTrue(landing, res.failures)

    def test_release_moved_only_in_hand_postures_is_caught(self):
        doc = compiled("place_on_plate", "fetch")
        bad = plant_early_release(doc, segment_start(doc, "ptg13"), points=False)
        self.assertCaught(run("place_on_plate", "fetch", bad), "box is released")

    def test_fingers_opening_early_in_the_points_only_is_caught(self):
        doc = compiled("place_on_plate", "nextage")
        bad = plant_early_release(doc, segment_start(doc, "ptg13"), events=False)
        res = run("place_on_plate", "nextage", bad)
        self.assertCaught(res, "box is released")
        self.assertTrue(any("the fingers leave the grasp posture" in n for n in res.notes), res.notes)

    # (a') the fingers held at the preshape, inside what they grasp (issue 20, item 2)

    def test_fingers_closed_into_the_object_are_caught(self):
        for example in ("shelf", "place_on_plate"):
            doc = compiled(example, "fetch")
            res = run(example, "fetch", plant_preshape_grasp(doc))
            self.assertCaught(res, "grasped: deeper than its surface")

    # (b) an obstacle planted in the carry's path (the replay's scene only)

    def test_fixture_in_the_carry_path_is_caught(self):
        x, y, z = first_via("place_on_plate")
        res = run("place_on_plate", "fetch",
                  extra_scene=f"planted = fixture box(4 cm, 4 cm, 4 cm) at ({x}, {y}, {z});")
        self.assertCaught(res, "held object box is", "into fixture planted")
        rec = json.loads(json.dumps(R.case_record(res, "place_on_plate", "fetch"), allow_nan=False))
        self.assertFalse(rec["pass"])
        deepest = rec["deepest"]
        self.assertEqual((deepest["part"], deepest["body"]), ("held object box", "fixture planted"))
        self.assertGreater(deepest["depth_mm"], 2.0)
        self.assertIn("stg12/through", deepest["task"])
        self.assertEqual(rec["collisions"][0], deepest)
        self.assertTrue(all(c["depth_mm"] > 2.0 for c in rec["collisions"]))
        self.assertEqual(rec["failures"], res.failures)

    def test_object_in_the_carry_path_is_caught_and_knocked(self):
        # standing on the shelf board, on the carry between the second and third via points, where
        # the cup passes 5 cm above the board: the dynamics pushes it away (a free object in the way
        # is knocked, not penetrated), and the hand around the cup is what first touches it
        for robot in ("fetch", "nextage"):
            res = run("shelf", robot,
                      extra_scene="planted = object box(4 cm, 4 cm, 10 cm) at (0.07, 0.01, 0.235) on shelf;")
            # the first touch is the hand's or the held cup's, depending on the grasp the search chose
            self.assertCaught(res, "planted was knocked", "first touched by", "stg12/through")
            objs = {o["object"]: o for o in R.case_record(res, "shelf", robot)["objects"]}
            self.assertFalse(objs["planted"]["pass"])
            self.assertTrue(objs["planted"]["failures"][0].startswith("planted was knocked"), objs["planted"])
            self.assertGreater(objs["planted"]["metrics"]["moved"], 0.01)

    def test_a_place_pressing_into_its_target_is_caught(self):
        """The held object may touch its place target (a meant contact), not be driven into it: the
        replay's plate 1 cm taller than the compiled one, so the place lands 1 cm into it."""
        text = (REPO / "examples" / "place_on_plate.lfo").read_text().replace(
            "cylinder(r 8 cm, h 1.5 cm) at (0.05, 0.1, 0.0075)", "cylinder(r 8 cm, h 2.5 cm) at (0.05, 0.1, 0.0125)")
        self.assertIn("h 2.5 cm", text)
        doc = compiled("place_on_plate", "fetch")
        res = R.replay(doc, text, REPO / "robots" / "fetch", "place_on_plate/fetch, plate 1 cm higher")
        self.assertCaught(res, "held object box is", "into object plate (pressed deeper than the 5 mm")

    def test_held_object_against_an_arm_link_is_caught(self):
        """The held object is checked against the arm's links (not the hand that holds it): put the
        held cup, mid-carry, onto the forearm and look at what one check step records."""
        import mujoco
        doc = compiled("shelf", "fetch")
        prog = R.parse_program((REPO / "examples" / "shelf.lfo").read_text())
        rp = R.Replay(R.load_target(REPO / "robots" / "fetch"), prog, doc)
        t = (segment_start(doc, "ptg12") + segment_start(doc, "ptg12", last=True)) / 2
        self.assertIsNotNone(rp.timeline.held_at(t))
        q, _ = rp.traj.sample(np.array([t]))
        rp.dd.qpos[rp.robot_q] = q[0][rp.traj_cols]
        mujoco.mj_kinematics(rp.md, rp.dd)
        link = mujoco.mj_name2id(rp.md, mujoco.mjtObj.mjOBJ_BODY, "L:forearm_roll_link")
        qa = rp.dyn["cup"][0]
        rp.dd.qpos[qa:qa + 3] = rp.dd.xpos[link]
        rp.dd.qpos[qa + 3:qa + 7] = [1, 0, 0, 0]
        res = R.Result("probe")
        rp.check_step(t, rp.dd, res, {})
        pairs = {(a, b) for a, b, _ in res.collisions}
        self.assertIn(("link forearm_roll_link", "held object cup"), pairs)
        self.assertFalse([p for p in pairs if p[0].startswith("hand") and p[1] == "held object cup"], pairs)

    def test_obstacle_at_the_hand_is_caught(self):
        """Not only the held object: the hand itself against a planted fixture at its start."""
        import mujoco
        doc = compiled("door", "fetch")
        prog = R.parse_program((REPO / "examples" / "door.lfo").read_text())
        rp = R.Replay(R.load_target(REPO / "robots" / "fetch"), prog, doc)
        rp.dk.qpos[rp.robot_q] = np.array(doc["points"][0]["positions"])[rp.traj_cols]
        mujoco.mj_kinematics(rp.mk, rp.dk)
        x, y, z = rp.dk.xpos[rp.mount_body]
        res = run("door", "fetch", extra_scene=f"planted = fixture box(3 cm, 3 cm, 3 cm) at ({x}, {y}, {z});")
        self.assertCaught(res, "into fixture planted")


if __name__ == "__main__":
    try:
        R.load_hand(REPO / "stdlib" / "hands" / "shadow_lite.toml")
    except H.ReferenceMissing as e:
        print(f"test_replay: cannot run here: {e}", file=sys.stderr)
        sys.exit(R.EXIT_CANNOT_RUN)
    unittest.main()
