// lfoc preview page: draws the `lfoc.preview/1` document embedded in this file (docs/preview.md).
// three.js (global THREE) draws the robot and the scene, uPlot (global uPlot) the plots. The page
// loads nothing: every byte it needs is in this file.
(function () {
  "use strict";

  const marks = { start: performance.now() };
  const doc = JSON.parse(document.getElementById("lfoc-preview").textContent);
  const traj = doc.trajectory;
  const points = traj.points;
  const times = points.map((p) => p.time);
  const duration = traj.summary.duration;
  const armCount = traj.arm_joints.length;
  const BACKGROUND = 0xe9edf2;
  const TASK_COLOURS = ["#2563c9", "#0f8b8d", "#7c5cd6", "#c2410c", "#2f855a", "#b7791f", "#9d174d", "#4b5563"];
  const taskColour = (i) => TASK_COLOURS[i % TASK_COLOURS.length];
  const api = { ready: false, firstFrameMs: null, background: [0xe9, 0xed, 0xf2], marks };
  marks.parsed = performance.now();
  window.lfocPreview = api;

  // ---------------------------------------------------------------------------------------
  // Time: the index of the point at or before t, and the fraction to the next.

  function locate(t) {
    let lo = 0, hi = times.length - 1;
    if (t <= times[0]) return [0, 0];
    if (t >= times[hi]) return [hi, 0];
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid;
    }
    return [lo, (t - times[lo]) / (times[lo + 1] - times[lo])];
  }

  const segmentAt = (t) => {
    let found = traj.segments[0];
    for (const s of traj.segments) if (s.start_time <= t && (s.end_time > s.start_time || s.index === 0)) found = s;
    return found;
  };
  const taskAt = (t) => {
    const s = segmentAt(t);
    return s ? s.task : 0;
  };

  // ---------------------------------------------------------------------------------------
  // The 3-D view.

  const canvas = document.getElementById("scene");
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  marks.renderer = performance.now();
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(BACKGROUND);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 50);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x6b7280, 1.7));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(1.5, -1.0, 3.0);
  scene.add(sun);
  const fill = new THREE.DirectionalLight(0xffffff, 0.5);
  fill.position.set(-2.0, 1.5, 1.0);
  scene.add(fill);

  const COLOURS = {
    stand: 0x59616d, link: 0xc5ccd6, hand: 0xe29a36,
    surface: 0xd9c7a3, fixture: 0xa87f52, articulated: 0x8c6a45,
    objects: [0xd64545, 0x3b82c4, 0x3a9d6b, 0xe0b431, 0x8b5cf6, 0x0d9488],
  };

  function geometryOf(s) {
    switch (s.type) {
      case "box": return new THREE.BoxGeometry(s.size[0], s.size[1], s.size[2]);
      case "cylinder": return new THREE.CylinderGeometry(s.radius, s.radius, s.length, 36).rotateX(Math.PI / 2);
      case "capsule": return new THREE.CapsuleGeometry(s.radius, s.length, 6, 24).rotateX(Math.PI / 2);
      case "sphere": return new THREE.SphereGeometry(s.radius, 24, 16);
      case "superquadric": return superquadric(s.semi_axes, s.e1, s.e2);
      case "mesh": {
        const g = new THREE.BufferGeometry();
        g.setAttribute("position", new THREE.Float32BufferAttribute(s.positions, 3));
        g.setIndex(s.triangles);
        g.computeVertexNormals();
        return g;
      }
      default: return null;
    }
  }

  // The surface x = a·c(η)^e1·c(ω)^e2, y = b·c(η)^e1·s(ω)^e2, z = c·s(η)^e1 with signed powers.
  function superquadric(a, e1, e2) {
    const p = (v, e) => Math.sign(v) * Math.pow(Math.abs(v), e);
    const rows = 24, cols = 48, pos = [], index = [];
    for (let i = 0; i <= rows; i++) {
      const eta = -Math.PI / 2 + (Math.PI * i) / rows;
      for (let j = 0; j <= cols; j++) {
        const om = -Math.PI + (2 * Math.PI * j) / cols;
        pos.push(a[0] * p(Math.cos(eta), e1) * p(Math.cos(om), e2),
          a[1] * p(Math.cos(eta), e1) * p(Math.sin(om), e2), a[2] * p(Math.sin(eta), e1));
      }
    }
    for (let i = 0; i < rows; i++) for (let j = 0; j < cols; j++) {
      const k = i * (cols + 1) + j;
      index.push(k, k + 1, k + cols + 1, k + 1, k + cols + 2, k + cols + 1);
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(pos, 3));
    g.setIndex(index);
    g.computeVertexNormals();
    return g;
  }

  function colourOf(body, objectIndex) {
    if (body.kind === "hand") return COLOURS.hand;
    if (body.kind === "link") {
      const track = doc.tracks[body.track];
      return track.pose ? COLOURS.stand : COLOURS.link;
    }
    if (body.kind === "object") return COLOURS.objects[objectIndex % COLOURS.objects.length];
    if (body.kind === "surface") return COLOURS.surface;
    if (body.kind === "fixture") return COLOURS.fixture;
    return COLOURS.articulated;
  }

  const edgeMaterial = new THREE.LineBasicMaterial({ color: 0x1f2937, transparent: true, opacity: 0.28 });
  const groups = [];
  const byLabel = new Map();
  let objectCount = 0;
  for (const body of doc.bodies) {
    const group = new THREE.Group();
    group.name = body.label;
    const colour = colourOf(body, body.kind === "object" ? objectCount++ : 0);
    const material = new THREE.MeshLambertMaterial({ color: colour });
    for (const s of body.shapes) {
      const g = geometryOf(s);
      if (!g) continue;
      const mesh = new THREE.Mesh(g, material);
      mesh.position.set(s.pose[0], s.pose[1], s.pose[2]);
      mesh.quaternion.set(s.pose[3], s.pose[4], s.pose[5], s.pose[6]);
      // Outlines where faces meet at an edge: boxes and the rims of cylinders.
      if (s.type === "box" || s.type === "cylinder") mesh.add(new THREE.LineSegments(new THREE.EdgesGeometry(g, 35), edgeMaterial));
      group.add(mesh);
    }
    scene.add(group);
    const entry = { body, group, material, base: new THREE.Color(colour) };
    groups.push(entry);
    byLabel.set(body.label, entry);
  }

  marks.bodies = performance.now();
  // Poses of every track at t: linear in position, normalised linear in the quaternion.
  const trackPose = doc.tracks.map(() => ({ p: new THREE.Vector3(), q: new THREE.Quaternion() }));
  const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
  function placeTracks(t) {
    const [i, f] = locate(t);
    doc.tracks.forEach((track, k) => {
      const out = trackPose[k];
      if (track.pose) {
        const a = track.pose;
        out.p.set(a[0], a[1], a[2]);
        out.q.set(a[3], a[4], a[5], a[6]);
        return;
      }
      const a = track.poses, o = 7 * i, n = f > 0 ? 7 * (i + 1) : o;
      out.p.set(a[o] + f * (a[n] - a[o]), a[o + 1] + f * (a[n + 1] - a[o + 1]), a[o + 2] + f * (a[n + 2] - a[o + 2]));
      qa.set(a[o + 3], a[o + 4], a[o + 5], a[o + 6]);
      qb.set(a[n + 3], a[n + 4], a[n + 5], a[n + 6]);
      out.q.copy(qa).slerp(qb, f);
    });
  }

  // The tool: its path over the whole motion and a small frame at its current pose.
  const toolTrack = doc.tracks.findIndex((t) => t.name === "tool");
  const pathPositions = [];
  if (toolTrack >= 0 && doc.tracks[toolTrack].poses) {
    const a = doc.tracks[toolTrack].poses;
    for (let o = 0; o < a.length; o += 7) pathPositions.push(a[o], a[o + 1], a[o + 2]);
  }
  const pathGeometry = new THREE.BufferGeometry();
  pathGeometry.setAttribute("position", new THREE.Float32BufferAttribute(pathPositions, 3));
  const toolPath = new THREE.Line(pathGeometry, new THREE.LineBasicMaterial({ color: 0x2563c9, transparent: true, opacity: 0.75 }));
  scene.add(toolPath);
  const toolFrame = new THREE.AxesHelper(0.06);
  scene.add(toolFrame);
  const guardedPositions = [];
  for (const g of traj.guarded) for (const s of g.steps) guardedPositions.push(...s.pose.position);
  const guardedGeometry = new THREE.BufferGeometry();
  guardedGeometry.setAttribute("position", new THREE.Float32BufferAttribute(guardedPositions, 3));
  const guardedDots = new THREE.Points(guardedGeometry, new THREE.PointsMaterial({ color: 0xd14343, size: 5, sizeAttenuation: false }));
  scene.add(guardedDots);

  // The floor under the robot and a camera that frames everything but the surfaces' slabs.
  placeTracks(0);
  applyPoses();
  // The camera frames where things happen: the moving links, the scene's bodies on the
  // surfaces and the tool path (not the robot's stand, nor the surfaces' slabs).
  const box = new THREE.Box3();
  const still = (g) => doc.tracks[g.body.track].pose && (g.body.kind === "link" || g.body.kind === "hand");
  for (const g of groups) if (g.body.kind !== "surface" && !still(g)) box.expandByObject(g.group);
  const everything = new THREE.Box3();
  for (const g of groups) if (g.body.kind !== "surface") everything.expandByObject(g.group);
  for (let o = 0; o < pathPositions.length; o += 3) box.expandByPoint(new THREE.Vector3(pathPositions[o], pathPositions[o + 1], pathPositions[o + 2]));
  const floorZ = everything.min.z;
  const floor = new THREE.GridHelper(4, 40, 0xb4bcc8, 0xcfd5dd);
  floor.rotateX(Math.PI / 2);
  floor.position.set(Math.round(box.getCenter(new THREE.Vector3()).x * 10) / 10, 0, floorZ - 0.001);
  scene.add(floor);

  const controls = new THREE.OrbitControls(camera, canvas);
  controls.addEventListener("change", requestRender);
  function resetView() {
    const centre = box.getCenter(new THREE.Vector3());
    const radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 0.3);
    const dir = new THREE.Vector3(1.0, -1.1, 0.75).normalize();
    const dist = radius / Math.sin((camera.fov * Math.PI) / 360) * 0.95;
    camera.position.copy(centre).addScaledVector(dir, dist);
    controls.target.copy(centre);
    controls.update();
    requestRender();
  }

  function applyPoses() {
    for (const g of groups) {
      const pose = trackPose[g.body.track];
      g.group.position.copy(pose.p);
      g.group.quaternion.copy(pose.q);
    }
    if (toolTrack >= 0) {
      toolFrame.position.copy(trackPose[toolTrack].p);
      toolFrame.quaternion.copy(trackPose[toolTrack].q);
    }
  }

  function resize() {
    const r = canvas.parentElement.getBoundingClientRect();
    renderer.setSize(r.width, r.height, false);
    camera.aspect = r.width / Math.max(r.height, 1);
    camera.updateProjectionMatrix();
    requestRender();
  }

  // ---------------------------------------------------------------------------------------
  // State and the frame loop.

  const state = { t: 0, playing: false, speed: 1, last: null, task: -1 };
  let pending = false;
  function requestRender() {
    if (!pending) {
      pending = true;
      requestAnimationFrame(frame);
    }
  }
  function frame(now) {
    pending = false;
    if (state.playing) {
      if (state.last !== null) state.t = Math.min(duration, state.t + ((now - state.last) / 1000) * state.speed);
      state.last = now;
      if (state.t >= duration) setPlaying(false);
    }
    update();
    if (api.firstFrameMs === null) marks.beforeRender = performance.now();
    renderer.render(scene, camera);
    if (api.firstFrameMs === null) marks.rendered = performance.now();
    if (state.playing) requestRender();
    if (api.firstFrameMs === null) {
      // The first frame has been drawn; the next animation frame comes after it is shown.
      requestAnimationFrame(() => {
        api.firstFrameMs = performance.now();
        buildPlots();
        api.ready = true;
      });
      api.firstFrameMs = -1;
    }
  }

  // The clearance against the scene and within the robot (docs/preview.md).
  const clearance = doc.clearance;
  const KINDS = [
    { key: "scene", name: "robot ↔ scene", stroke: "#2563c9", fill: "rgba(37, 99, 201, 0.07)", ink: "#7c2d12", dot: "#c2410c" },
    { key: "robot", name: "robot ↔ itself", stroke: "#7c8594", fill: null, ink: "#374151", dot: "#6b7280" },
  ];
  function clearanceAt(t) {
    const [i] = locate(t);
    return KINDS.map((k) => {
      const series = clearance[k.key], d = series.distance[i];
      if (d === null || d === undefined) return null;
      return { kind: k, d, exact: series.exact[i], pair: clearance.pairs[series.pair[i]] };
    });
  }

  const NEAR = 0.01;
  const highlight = new THREE.Color(0xff7a1a);
  function update() {
    const t = state.t;
    placeTracks(t);
    applyPoses();
    const seg = segmentAt(t);
    const held = heldAt(seg);
    const cs = clearanceAt(t);
    for (const g of groups) {
      g.material.color.copy(g.base);
      g.material.emissive.setHex(0x000000);
    }
    if (held && byLabel.has(held)) byLabel.get(held).material.emissive.setHex(0x2a2000);
    for (const c of cs) if (c && c.d < NEAR) for (const label of c.pair) {
      const g = byLabel.get(label);
      if (g) g.material.color.lerp(highlight, 0.55);
    }
    slider.value = String(t);
    clock.textContent = `${t.toFixed(3)} / ${duration.toFixed(3)} s`;
    playhead.style.left = `${(100 * t) / duration}%`;
    const task = seg ? seg.task : 0;
    if (task !== state.task) {
      state.task = task;
      taskItems.forEach((li, i) => li.classList.toggle("current", i === task));
      taskBlocks.forEach((b, i) => b.classList.toggle("current", i === task));
      const li = taskItems[task];
      if (li) li.scrollIntoView({ block: "nearest" });
    }
    const tk = doc.tasks[task];
    const lines = [
      `<span class="task">${esc(tk ? tk.keyword : "")}</span> line ${tk ? tk.line : "?"} · segment ${seg.index}: ${esc(seg.task_kind)}/${esc(seg.step)} (${seg.motion})`,
      `t = ${t.toFixed(3)} s` + (held ? ` · holding ${esc(held)}` : ""),
    ];
    for (const c of cs) if (c) lines.push(`<span class="${c.d < NEAR ? "near" : ""}">${c.kind.name}: ${c.exact ? "" : "≥ "}${(1000 * c.d).toFixed(1)} mm, ${esc(c.pair[0])} ↔ ${esc(c.pair[1])}</span>`);
    now.innerHTML = lines.join("<br>");
    for (const p of plots) p.cursor(t);
  }

  // What the hand holds in a segment, as the collision check attaches it.
  function heldAt(seg) {
    return seg ? doc.held[seg.index] : null;
  }

  const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]);

  function seek(t) {
    state.t = Math.max(0, Math.min(duration, t));
    state.last = null;
    requestRender();
  }
  function setPlaying(on) {
    if (on && state.t >= duration) state.t = 0;
    state.playing = on;
    state.last = null;
    play.textContent = on ? "❚❚ Pause" : "▶ Play";
    requestRender();
  }

  // ---------------------------------------------------------------------------------------
  // Panels: facts, tasks, choices, the time line.

  const $ = (id) => document.getElementById(id);
  const slider = $("slider"), clock = $("clock"), play = $("play"), playhead = $("playhead"), now = $("now");
  slider.max = String(duration);
  slider.addEventListener("input", () => { setPlaying(false); seek(parseFloat(slider.value)); });
  play.addEventListener("click", () => setPlaying(!state.playing));
  $("speed").addEventListener("change", (e) => { state.speed = parseFloat(e.target.value); });
  $("reset-view").addEventListener("click", resetView);
  $("show-path").addEventListener("change", (e) => { toolPath.visible = e.target.checked; guardedDots.visible = e.target.checked; requestRender(); });
  document.addEventListener("keydown", (e) => {
    if (e.target && (e.target.tagName === "SELECT" || e.target.tagName === "INPUT") && e.key !== " ") return;
    const step = e.shiftKey ? 0.2 : 0.02;
    if (e.key === " ") { setPlaying(!state.playing); e.preventDefault(); }
    else if (e.key === "ArrowRight") { setPlaying(false); seek(state.t + step); e.preventDefault(); }
    else if (e.key === "ArrowLeft") { setPlaying(false); seek(state.t - step); e.preventDefault(); }
    else if (e.key === "Home") { setPlaying(false); seek(0); }
    else if (e.key === "End") { setPlaying(false); seek(duration); }
  });

  const mm = (m) => `${(1000 * m).toFixed(1)} mm`;
  const deg = (r) => `${((r * 180) / Math.PI).toFixed(1)}°`;
  const minimum = traj.clearance.minimum;
  $("facts").innerHTML = [
    ["target", doc.target], ["hand", traj.hand], ["duration", `${duration.toFixed(2)} s`],
    ["tasks", doc.tasks.length], ["closest", minimum ? `${mm(minimum.distance)}` : "—"],
  ].map(([k, v]) => `<span>${k} <b>${esc(v)}</b></span>`).join("");

  const taskList = $("tasks");
  const taskItems = doc.tasks.map((t) => {
    const li = document.createElement("li");
    li.dataset.task = String(t.index);
    li.style.setProperty("--swatch", taskColour(t.index));
    li.innerHTML = `<div class="head"><span class="kw">${esc(t.keyword)}</span><span class="line-no">line ${t.line}</span>` +
      `<span class="span">${t.start_time.toFixed(2)}–${t.end_time.toFixed(2)} s</span></div>` +
      `<div class="text">${esc(t.text)}</div>` + (t.comment ? `<div class="comment">${esc(t.comment)}</div>` : "");
    li.addEventListener("click", () => { setPlaying(false); seek(t.start_time); });
    taskList.appendChild(li);
    return li;
  });

  const sum = traj.summary, choice = traj.choice;
  const startNames = ["0 — the demonstration's Labanotation box (or mid-range)"];
  const facts = [
    ["target", `${esc(doc.target)} with ${esc(traj.hand)}`],
    ["start variant", esc(startNames[choice.start] || `${choice.start} — seed ${choice.start} of the fixed sequence`)],
    ...choice.grasps.map((g) => [`grasp, line ${g.line}`,
      `roll ${deg(g.roll)} about the approach axis${g.equivalent ? " (a symmetry: the same grasp)" : " (another grasp, same approach)"}`]),
    ["Labanotation", sum.laban_respected ? "respected by the first configuration" : "not respected (or no hint)"],
    ["duration", `${sum.duration.toFixed(3)} s, ${sum.points} points, ${sum.waypoints} waypoints`],
    ["max deviation", `${mm(sum.max_cartesian_deviation.position)}, ${deg(sum.max_cartesian_deviation.orientation)} from the Cartesian path`],
    ["closest", minimum ? `${mm(minimum.distance)} between ${esc(minimum.between[0])} and ${esc(minimum.between[1])} at ${minimum.time.toFixed(3)} s (task ${minimum.task})` : "no pair checked"],
    ["guarded", `${traj.guarded.length} descent(s), ${traj.guarded.map((g) => `${g.steps.length} × ${mm(g.step)}`).join(", ")}`],
  ];
  $("choices").innerHTML = facts.map(([k, v]) => `<dt>${k}</dt><dd>${v}</dd>`).join("");

  const track = $("track");
  const pct = (t) => `${(100 * t) / duration}%`;
  const taskBlocks = doc.tasks.map((t) => {
    const b = document.createElement("div");
    b.className = "task-block";
    b.style.left = pct(t.start_time);
    b.style.width = pct(Math.max(t.end_time - t.start_time, 0));
    b.style.setProperty("--swatch", taskColour(t.index));
    b.textContent = t.keyword;
    b.title = `${t.keyword} (line ${t.line}): ${t.start_time.toFixed(3)}–${t.end_time.toFixed(3)} s`;
    b.addEventListener("click", (e) => { e.stopPropagation(); setPlaying(false); seek(t.start_time); });
    track.appendChild(b);
    return b;
  });
  for (const g of traj.guarded) {
    const d = document.createElement("div");
    d.className = "guarded";
    d.style.left = pct(g.start_time);
    d.style.width = pct(g.end_time - g.start_time);
    d.title = `guarded descent (segment ${g.segment}): ${g.steps.length} goals of ${mm(g.step)}, stop on ${g.stop.condition}`;
    track.appendChild(d);
  }
  for (const p of traj.hand_postures) {
    const d = document.createElement("div");
    d.className = "posture";
    d.style.left = pct(p.start_time);
    d.title = `hand ${p.from} → ${p.to}, ${p.start_time.toFixed(3)}–${p.end_time.toFixed(3)} s`;
    track.appendChild(d);
  }
  for (const c of traj.clearance.segments) {
    if (c.distance === null) continue;
    const d = document.createElement("div");
    d.className = "minimum";
    d.style.left = pct(c.time);
    d.title = `segment ${c.segment}: ${mm(c.distance)} between ${c.between[0]} and ${c.between[1]} at ${c.time.toFixed(3)} s`;
    track.appendChild(d);
  }
  track.addEventListener("click", (e) => {
    const r = track.getBoundingClientRect();
    setPlaying(false);
    seek(((e.clientX - r.left) / r.width) * duration);
  });

  const legend = $("legend");
  legend.innerHTML = [
    ["robot", "#" + COLOURS.link.toString(16)], ["hand", "#" + COLOURS.hand.toString(16)],
    ["closest pair < 10 mm", "#ff7a1a"], ["tool path", "#2563c9"], ["guarded goals", "#d14343"],
  ].map(([n, c]) => `<span style="--swatch:${c}">${n}</span>`).join("");

  // ---------------------------------------------------------------------------------------
  // Plots (built after the first frame, so that the scene shows first).

  const plots = [];
  function bandsPlugin() {
    return {
      hooks: {
        drawClear: [(u) => {
          const ctx = u.ctx, top = u.bbox.top, h = u.bbox.height;
          ctx.save();
          ctx.fillStyle = "rgba(209, 67, 67, 0.12)";
          for (const g of traj.guarded) {
            const x0 = u.valToPos(g.start_time, "x", true), x1 = u.valToPos(g.end_time, "x", true);
            ctx.fillRect(x0, top, Math.max(x1 - x0, 1), h);
          }
          ctx.fillStyle = "rgba(124, 58, 237, 0.08)";
          for (const p of traj.hand_postures) {
            const x0 = u.valToPos(p.start_time, "x", true), x1 = u.valToPos(p.end_time, "x", true);
            ctx.fillRect(x0, top, Math.max(x1 - x0, 1), h);
          }
          ctx.restore();
        }],
      },
    };
  }
  function cursorLine(u, host) {
    const line = document.createElement("div");
    line.className = "cursor-t";
    u.over.appendChild(line);
    u.over.addEventListener("click", (e) => {
      setPlaying(false);
      seek(u.posToVal(e.offsetX, "x"));
    });
    return { cursor: (t) => { line.style.left = `${u.valToPos(t, "x")}px`; }, u, host };
  }
  const limitSeries = (label) => ({ label, stroke: "#d14343", width: 1, dash: [5, 4], points: { show: false } });

  function buildPlots() {
    const width = (el) => Math.max(el.getBoundingClientRect().width, 200);
    const host = $("clearance-plot");
    const dmm = KINDS.map((k) => clearance[k.key].distance.map((d) => (d === null ? null : 1000 * d)));
    const finite = dmm.flat().filter((d) => d !== null);
    const lo = Math.min(0, ...finite) - 2;
    // Up to 30 cm: farther is far, and the curve runs along the top.
    const hi = Math.min(Math.max(...finite, 10) * 1.15, 3000 * clearance.exact_range);
    $("clearance-note").textContent =
      `smallest signed distance (mm) over the pairs the collision check looks at, against the scene and within the robot; exact below ${mm(clearance.exact_range)}, a lower bound above; labels: the closest pair at each minimum`;
    const minima = dmm.map(localMinima);
    const u = new uPlot({
      width: width(host) - 12, height: 210,
      cursor: { sync: { key: "lfoc" }, drag: { x: false, y: false } },
      legend: { live: true },
      // asinh: linear within ±5 mm, logarithmic beyond, so that a few millimetres near contact
      // and a clearance of 10 cm both read.
      scales: { x: { time: false }, y: { distr: 4, asinh: 5, range: [lo, hi] } },
      axes: [{ label: "time (s)", size: 36 }, { label: "mm (asinh scale)", size: 56 }],
      series: [
        { label: "t (s)", value: (u, v) => (v === null ? "—" : v.toFixed(3)) },
        ...KINDS.map((k) => ({
          label: k.name, stroke: k.stroke, width: 1.5, fill: k.fill || undefined, points: { show: false },
          value: (u, v, si, i) => (v === null || i === null ? "—" : `${v.toFixed(1)} mm ${pairText(k.key, i)}`),
        })),
        { label: "contact (1 mm)", stroke: "#c2410c", width: 1, dash: [3, 3], points: { show: false } },
      ],
      plugins: [bandsPlugin(), minimaPlugin(minima)],
    }, [times, ...dmm, times.map(() => 1)], host);
    plots.push(cursorLine(u, host));

    const grid = $("joint-grid");
    grid.innerHTML = `<div></div><div class="col-head">position</div><div class="col-head">velocity</div><div class="col-head">acceleration</div>`;
    doc.joints.forEach((j, k) => {
      const name = document.createElement("div");
      name.className = "joint-name";
      const unit = j.type === "prismatic" ? "m" : "rad";
      name.innerHTML = `${esc(j.name)}<small>${j.type}, ${unit}</small>`;
      grid.appendChild(name);
      const pos = points.map((p) => p.positions[k]);
      const vel = points.map((p) => p.velocities[k]);
      const acc = points.map((p) => p.accelerations[k]);
      const columns = [
        { data: pos, limits: j.lower === null ? null : [j.lower, j.upper], unit },
        { data: vel, limits: [-j.velocity, j.velocity], unit: `${unit}/s` },
        { data: acc, limits: [-j.acceleration, j.acceleration], unit: `${unit}/s²` },
      ];
      for (const col of columns) {
        const cell = document.createElement("div");
        cell.className = "plot";
        grid.appendChild(cell);
        const series = [{ label: "t" }, { label: col.unit, stroke: taskColour(k), width: 1.5 }];
        const data = [times, col.data];
        let range;
        if (col.limits) {
          series.push(limitSeries("limit"), limitSeries("limit"));
          data.push(times.map(() => col.limits[0]), times.map(() => col.limits[1]));
          const span = col.limits[1] - col.limits[0];
          range = [col.limits[0] - 0.06 * span, col.limits[1] + 0.06 * span];
        }
        const p = new uPlot({
          width: width(cell), height: 118,
          cursor: { sync: { key: "lfoc" }, drag: { x: false, y: false } },
          legend: { show: false },
          scales: { x: { time: false }, y: range ? { range } : {} },
          axes: [{ size: 22, font: "10px system-ui", ticks: { size: 3 } }, { size: 44, font: "10px system-ui", ticks: { size: 3 } }],
          series,
          plugins: [bandsPlugin()],
        }, data, cell);
        plots.push(cursorLine(p, cell));
      }
    });
    window.addEventListener("resize", () => {
      for (const p of plots) p.u.setSize({ width: width(p.host) - (p.host === host ? 12 : 0), height: p.u.height });
      requestRender();
    });
    for (const p of plots) p.cursor(state.t);
  }

  function pairText(kind, i) {
    const k = clearance[kind].pair[i];
    if (k === null || k === undefined) return "";
    const [a, b] = clearance.pairs[k];
    return `${a} ↔ ${b}`;
  }
  const shortName = (label) => label.replace(/^(link|object|surface|fixture|articulated fixture) "(.*)"$/, "$2");

  // Indices of the minima worth a label: the smallest value within ±0.4 s, in the range where
  // distances are exact, that the curve rises at least 1 mm above on each side within 1.5 s
  // (or that is the smallest of all).
  function localMinima(d) {
    const out = [];
    let lowest = -1;
    for (let i = 0; i < d.length; i++) if (d[i] !== null && (lowest < 0 || d[i] < d[lowest])) lowest = i;
    const rises = (i, step) => {
      for (let j = i + step; j >= 0 && j < d.length && Math.abs(times[j] - times[i]) <= 1.5; j += step) {
        if (d[j] === null || d[j] >= d[i] + 1) return true;
        if (d[j] < d[i]) return false;
      }
      return false;
    };
    for (let i = 0; i < d.length; i++) {
      if (d[i] === null || d[i] >= 1000 * clearance.exact_range) continue;
      let best = true;
      for (let j = i - 1; j >= 0 && times[i] - times[j] <= 0.4 && best; j--) if (d[j] !== null && d[j] <= d[i]) best = false;
      for (let j = i + 1; j < d.length && times[j] - times[i] <= 0.4 && best; j++) if (d[j] !== null && d[j] < d[i]) best = false;
      if (best && (i === lowest || (rises(i, -1) && rises(i, 1)))) out.push(i);
    }
    return out;
  }
  // Labels the minima of each series (`minima[k]`, indices into the points) with the pair,
  // on two rows where neighbours would overlap.
  function minimaPlugin(minima) {
    return {
      hooks: {
        draw: [(u) => {
          const ctx = u.ctx, px = uPlot.pxRatio || 1;
          ctx.save();
          ctx.font = `${11 * px}px system-ui, sans-serif`;
          ctx.textAlign = "center";
          const labels = [];
          minima.forEach((list, s) => { for (const i of list) labels.push([s, i]); });
          labels.sort((a, b) => a[1] - b[1]);
          const rows = [-Infinity, -Infinity];
          for (const [s, i] of labels) {
            const kind = KINDS[s], v = u.data[1 + s][i];
            const x = u.valToPos(times[i], "x", true), y = u.valToPos(v, "y", true);
            ctx.fillStyle = kind.dot;
            ctx.beginPath();
            ctx.arc(x, y, 3.2 * px, 0, 2 * Math.PI);
            ctx.fill();
            const [a, b] = clearance.pairs[clearance[kind.key].pair[i]];
            const text = `${shortName(a)} ↔ ${shortName(b)} ${v.toFixed(1)}`;
            const w = ctx.measureText(text).width;
            const left = u.bbox.left, right = u.bbox.left + u.bbox.width;
            const cx = Math.max(left + w / 2 + 2, Math.min(right - w / 2 - 2, x));
            const row = cx - w / 2 < rows[0] + 6 * px ? 1 : 0;
            rows[row] = cx + w / 2;
            ctx.fillStyle = kind.ink;
            ctx.fillText(text, cx, Math.max(y - (row === 0 ? 8 : 21) * px, u.bbox.top + 11 * px));
          }
          ctx.restore();
        }],
      },
    };
  }

  // ---------------------------------------------------------------------------------------
  // The test hooks: seek, the screen rectangle of a body, the background colour.

  api.duration = duration;
  api.seek = (t) => { setPlaying(false); seek(t); };
  api.time = () => state.t;
  api.playing = () => state.playing;
  api.currentTask = () => state.task;
  api.tasks = doc.tasks;
  // The rectangle (CSS px, page coordinates) that the bodies whose labels are given cover now.
  api.rect = (labels) => {
    placeTracks(state.t);
    applyPoses();
    scene.updateMatrixWorld(true);
    const b = new THREE.Box3();
    for (const l of labels) if (byLabel.has(l)) b.expandByObject(byLabel.get(l).group);
    if (b.isEmpty()) return null;
    const r = canvas.getBoundingClientRect();
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (let i = 0; i < 8; i++) {
      const v = new THREE.Vector3(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z).project(camera);
      const x = r.left + ((v.x + 1) / 2) * r.width, y = r.top + ((1 - v.y) / 2) * r.height;
      x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
    }
    const clip = (v, lo, hi) => Math.max(lo, Math.min(hi, v));
    return { x0: clip(x0, r.left, r.right), y0: clip(y0, r.top, r.bottom), x1: clip(x1, r.left, r.right), y1: clip(y1, r.top, r.bottom) };
  };
  api.labels = (kind) => doc.bodies.filter((b) => !kind || b.kind === kind).map((b) => b.label);
  api.movingLinks = () => doc.bodies.filter((b) => (b.kind === "link" || b.kind === "hand") && !doc.tracks[b.track].pose).map((b) => b.label);
  api.view = () => { const r = canvas.getBoundingClientRect(); return { x0: r.left, y0: r.top, x1: r.right, y1: r.bottom }; };

  window.addEventListener("resize", resize);
  resize();
  resetView();
  marks.built = performance.now();
})();
