// fuzzynav GUI: the map editor, planner front end and live robot view.
// Plain JavaScript, no build step, no outside network. The server owns the
// shared state (scene, plan, run); this page edits a local copy of the scene
// and sends it with "plan" / "run" / "export_toml". See docs/gui.md.
"use strict";

(() => {
  const $ = (id) => document.getElementById(id);
  const map = $("map");
  const ctx = map.getContext("2d");
  const chart = $("chart");
  const cctx = chart.getContext("2d");

  // ---------------------------------------------------------------- state
  const state = {
    scene: null,          // {name, arena, obstacles, start, goal, planner}
    plan: null,           // {points, length, grown, planner, millis}
    run: { running: false, pods: [], track_width: 0.205, frames: [], summary: null },
    planners: [],
    controllers: [],
    selected: -1,         // index into scene.obstacles
    tool: "select",
    draft: null,          // shape being drawn
    showGrown: false,
  };
  // View: screen = (world - origin) * scale, y flipped.
  const view = { scale: 60, ox: 0, oy: 0, fitted: false };

  // ------------------------------------------------------------ websocket
  let ws = null;
  let retry = 0;
  function connect() {
    const proto = location.protocol === "https:" ? "wss:" : "ws:";
    ws = new WebSocket(`${proto}//${location.host}/ws${location.search}`);
    ws.onopen = () => { retry = 0; setConn("connected", "ok"); };
    ws.onclose = () => {
      setConn("disconnected — retrying", "bad");
      retry = Math.min(retry + 1, 5);
      setTimeout(connect, 400 * retry);
    };
    ws.onmessage = (ev) => {
      let msg;
      try { msg = JSON.parse(ev.data); } catch (e) { return; }
      onMessage(msg);
    };
  }
  function send(msg) {
    if (!ws || ws.readyState !== WebSocket.OPEN) {
      showError("Not connected to the server.");
      return false;
    }
    ws.send(JSON.stringify(msg));
    return true;
  }
  function setConn(text, cls) {
    const el = $("conn");
    el.textContent = text;
    el.className = "conn " + (cls || "");
  }

  function onMessage(msg) {
    switch (msg.type) {
      case "snapshot":
        state.planners = msg.planners;
        state.controllers = msg.controllers;
        state.plan = msg.plan;
        state.run = msg.run;
        $("robot-name").textContent = "robot: " + msg.robot;
        fillPlanners();
        setScene(msg.scene);
        updatePlanFacts();
        updateRunFacts();
        break;
      case "scene":
        setScene(msg.scene);
        state.plan = null;
        // A run belongs to the scene it was driven in: a new scene clears
        // its trail, strip charts and outcome (a run still going keeps on).
        if (!state.run.running) {
          state.run = { running: false, pods: [], track_width: state.run.track_width, frames: [], summary: null };
        }
        updatePlanFacts();
        updateRunFacts();
        break;
      case "plan":
        // (No clearError here: a broadcast may arrive after this page's
        // own error reply; errors clear on the user's next action.)
        state.plan = msg.plan;
        updatePlanFacts();
        break;
      case "run_started":
        state.run = { running: true, pods: msg.pods, track_width: msg.track_width, frames: [], summary: null };
        updateRunFacts();
        break;
      case "telemetry": {
        const frames = state.run.frames;
        const last = frames.length ? frames[frames.length - 1].cycle : -1;
        if (msg.frame.cycle > last) frames.push(msg.frame);
        updateRunFacts();
        break;
      }
      case "frames": {
        // The trail so far, in pieces after a snapshot (oldest first).
        const frames = state.run.frames;
        for (const f of msg.frames) {
          const last = frames.length ? frames[frames.length - 1].cycle : -1;
          if (f.cycle > last) frames.push(f);
        }
        updateRunFacts();
        break;
      }
      case "run_finished":
        state.run.running = false;
        state.run.summary = msg.summary;
        updateRunFacts();
        break;
      case "toml":
        download(msg.name, msg.text);
        break;
      case "fuzzy":
        showFuzzy(msg);
        break;
      case "error":
        if (msg.request === "fuzzy") {
          const el = $("fuzzy-error");
          el.textContent = msg.message;
          el.hidden = false;
        } else {
          showError(msg.message, msg.request);
        }
        break;
    }
    redraw();
  }

  // Errors show as a toast at the top of the window, where the user is
  // looking whatever the panel's scroll, until the next action or a click.
  function showError(message, request) {
    const el = $("error");
    const what = { plan: "Planning failed", run: "Run failed", import_toml: "Could not load the scenario",
      export_toml: "Could not save the scenario", stop: "Stop" }[request] || "Error";
    el.textContent = onceEach(`${what}: ${message}`);
    el.hidden = false;
  }
  function clearError() { $("error").hidden = true; $("error").textContent = ""; }

  // "a: b: a: c" → "a: b: c": each clause of a message said once (a
  // prefix here and the server's own message may say the same thing).
  function onceEach(text) {
    const seen = new Set();
    return text.split(": ").filter((clause) => {
      const key = clause.trim().toLowerCase();
      if (seen.has(key)) return false;
      seen.add(key);
      return true;
    }).join(": ");
  }

  // ------------------------------------------------------------ scene I/O
  function setScene(scene) {
    state.scene = scene;
    state.selected = -1;
    state.draft = null;
    $("scene-name").textContent = scene.name;
    $("arena-w").value = scene.arena.max[0];
    $("arena-h").value = scene.arena.max[1];
    document.title = `fuzzynav — ${scene.name}`;
    if (state.planners.includes(scene.planner)) $("planner").value = scene.planner;
    if (!view.fitted) { fit(); view.fitted = true; }
    updateSelection();
  }
  function currentScene() {
    const s = state.scene;
    s.planner = $("planner").value || s.planner;
    return s;
  }
  function fillPlanners() {
    const sel = $("planner");
    sel.innerHTML = "";
    for (const p of state.planners) {
      const o = document.createElement("option");
      o.value = p; o.textContent = p;
      sel.appendChild(o);
    }
    const fc = $("fuzzy-controller");
    fc.innerHTML = "";
    for (const c of state.controllers) {
      const o = document.createElement("option");
      o.value = c; o.textContent = c;
      fc.appendChild(o);
    }
  }
  function download(name, text, type = "text/plain") {
    const a = document.createElement("a");
    a.href = URL.createObjectURL(new Blob([text], { type }));
    a.download = name;
    document.body.appendChild(a);
    a.click();
    setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 0);
  }

  // ------------------------------------------------------------ geometry
  const toScreen = (p) => [(p[0] - view.ox) * view.scale, map.clientHeight - (p[1] - view.oy) * view.scale];
  const toWorld = (sx, sy) => [sx / view.scale + view.ox, (map.clientHeight - sy) / view.scale + view.oy];
  const snap = (p) => $("snap").checked ? p.map((v) => Math.round(v * 10) / 10) : p;
  const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1]);

  function fit() {
    if (!state.scene) return;
    const a = state.scene.arena;
    const w = map.clientWidth || 800, h = map.clientHeight || 600;
    const pad = 40;
    const sx = (w - 2 * pad) / (a.max[0] - a.min[0]);
    const sy = (h - 2 * pad) / (a.max[1] - a.min[1]);
    view.scale = Math.max(5, Math.min(sx, sy));
    view.ox = a.min[0] - (w / view.scale - (a.max[0] - a.min[0])) / 2;
    view.oy = a.min[1] - (h / view.scale - (a.max[1] - a.min[1])) / 2;
  }
  function zoomAt(factor, sx, sy) {
    const before = toWorld(sx, sy);
    view.scale = Math.max(5, Math.min(2000, view.scale * factor));
    const after = toWorld(sx, sy);
    view.ox += before[0] - after[0];
    view.oy += before[1] - after[1];
    redraw();
  }

  function pointInPolygon(p, pts) {
    let inside = false;
    for (let i = 0, j = pts.length - 1; i < pts.length; j = i++) {
      const [xi, yi] = pts[i], [xj, yj] = pts[j];
      if ((yi > p[1]) !== (yj > p[1]) && p[0] < ((xj - xi) * (p[1] - yi)) / (yj - yi) + xi) inside = !inside;
    }
    return inside;
  }
  function hitObstacle(p) {
    const obs = state.scene.obstacles;
    for (let i = obs.length - 1; i >= 0; i--) {
      const s = obs[i].shape;
      if (s.kind === "circle" ? dist(p, s.center) <= s.radius : pointInPolygon(p, s.points)) return i;
    }
    return -1;
  }
  function translate(shape, dx, dy) {
    if (shape.kind === "circle") shape.center = [shape.center[0] + dx, shape.center[1] + dy];
    else shape.points = shape.points.map(([x, y]) => [x + dx, y + dy]);
  }
  function rectPoints(a, b) {
    const x0 = Math.min(a[0], b[0]), x1 = Math.max(a[0], b[0]);
    const y0 = Math.min(a[1], b[1]), y1 = Math.max(a[1], b[1]);
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
  }
  const newMapped = () => $("new-mapped").checked;
  const round3 = (p) => p.map((v) => Math.round(v * 1000) / 1000);

  // ------------------------------------------------------------ tools
  const hints = {
    select: "Click an obstacle to select it, drag to move it (or the start / goal). Drag empty space to pan.",
    rect: "Drag from one corner to the opposite corner.",
    circle: "Drag from the centre out to the rim.",
    polygon: "Click each vertex; double-click, Enter or click the first vertex to close. Esc cancels.",
    start: "Click to place the start; drag to set its heading.",
    goal: "Click to place the goal.",
  };
  function setTool(tool) {
    state.tool = tool;
    state.draft = null;
    for (const b of document.querySelectorAll(".tool")) {
      const on = b.dataset.tool === tool;
      b.classList.toggle("active", on);
      b.setAttribute("aria-pressed", String(on));
    }
    $("hint").textContent = hints[tool];
    redraw();
  }
  for (const b of document.querySelectorAll(".tool")) b.addEventListener("click", () => setTool(b.dataset.tool));

  function updateSelection() {
    const has = state.selected >= 0;
    $("delete").disabled = !has;
    $("toggle-mapped").disabled = !has;
    updateList();
  }

  // The obstacle list: the keyboard's way to select, flip and delete.
  function updateList() {
    const ul = $("obstacle-list");
    ul.innerHTML = "";
    if (!state.scene) return;
    $("obstacle-count").textContent = String(state.scene.obstacles.length);
    state.scene.obstacles.forEach((o, i) => {
      const li = document.createElement("li");
      li.className = i === state.selected ? "selected" : "";
      li.dataset.testid = `obstacle-${i}`;
      const sw = document.createElement("i");
      sw.className = "sw " + (o.mapped ? "mapped" : "unmapped");
      const name = document.createElement("button");
      name.type = "button";
      name.className = "name";
      const what = o.shape.kind === "circle" ? `circle r ${o.shape.radius.toFixed(2)} m` : `polygon, ${o.shape.points.length} vertices`;
      name.textContent = `${o.id || "new"} · ${what}`;
      name.setAttribute("aria-pressed", String(i === state.selected));
      name.addEventListener("click", () => select(i === state.selected ? -1 : i));
      const flip = document.createElement("button");
      flip.type = "button";
      flip.textContent = o.mapped ? "mapped" : "unmapped";
      flip.title = "Mark mapped / unmapped";
      flip.addEventListener("click", () => { o.mapped = !o.mapped; updateList(); redraw(); });
      const del = document.createElement("button");
      del.type = "button";
      del.textContent = "✕";
      del.setAttribute("aria-label", `Delete ${o.id || "obstacle " + (i + 1)}`);
      del.addEventListener("click", () => { state.scene.obstacles.splice(i, 1); select(-1); });
      li.append(sw, name, flip, del);
      ul.appendChild(li);
    });
  }

  // Start and goal as numbers, kept in step with the map.
  function syncPoseInputs() {
    if (!state.scene) return;
    const s = state.scene, set = (id, v) => { if (document.activeElement !== $(id)) $(id).value = v; };
    set("start-x", s.start.x.toFixed(2));
    set("start-y", s.start.y.toFixed(2));
    set("start-theta", ((s.start.theta * 180) / Math.PI).toFixed(1));
    set("goal-x", s.goal[0].toFixed(2));
    set("goal-y", s.goal[1].toFixed(2));
  }
  for (const id of ["start-x", "start-y", "start-theta", "goal-x", "goal-y"]) {
    $(id).addEventListener("change", (ev) => {
      const v = Number(ev.target.value);
      if (!state.scene || !isFinite(v)) { syncPoseInputs(); return; }
      const s = state.scene;
      if (id === "start-x") s.start.x = v;
      else if (id === "start-y") s.start.y = v;
      else if (id === "start-theta") s.start.theta = (v * Math.PI) / 180;
      else if (id === "goal-x") s.goal = [v, s.goal[1]];
      else s.goal = [s.goal[0], v];
      redraw();
    });
  }
  function select(i) { state.selected = i; updateSelection(); redraw(); }
  function deleteSelected() {
    if (state.selected < 0) return;
    state.scene.obstacles.splice(state.selected, 1);
    select(-1);
  }
  function toggleSelected() {
    if (state.selected < 0) return;
    const o = state.scene.obstacles[state.selected];
    o.mapped = !o.mapped;
    updateList();
    redraw();
  }
  $("delete").addEventListener("click", deleteSelected);
  $("toggle-mapped").addEventListener("click", toggleSelected);

  let drag = null; // {kind, start(world), last(world), screen, moved}
  function eventPos(ev) {
    const r = map.getBoundingClientRect();
    return [ev.clientX - r.left, ev.clientY - r.top];
  }
  map.addEventListener("contextmenu", (ev) => ev.preventDefault());
  map.addEventListener("pointerdown", (ev) => {
    if (!state.scene) return;
    map.focus();
    map.setPointerCapture(ev.pointerId);
    const [sx, sy] = eventPos(ev);
    const w = toWorld(sx, sy);
    if (ev.button === 1 || ev.button === 2) { drag = { kind: "pan", screen: [sx, sy] }; return; }
    const p = snap(w);
    switch (state.tool) {
      case "select": {
        if (dist(toScreen([state.scene.start.x, state.scene.start.y]), [sx, sy]) < 10) { drag = { kind: "start", last: p }; break; }
        if (dist(toScreen(state.scene.goal), [sx, sy]) < 10) { drag = { kind: "goal", last: p }; break; }
        const i = hitObstacle(w);
        select(i);
        drag = i >= 0 ? { kind: "move", last: p } : { kind: "pan", screen: [sx, sy] };
        break;
      }
      case "rect": drag = { kind: "rect", start: p }; state.draft = { kind: "polygon", points: rectPoints(p, p) }; break;
      case "circle": drag = { kind: "circle", start: p }; state.draft = { kind: "circle", center: p, radius: 0 }; break;
      case "start":
        state.scene.start = { x: p[0], y: p[1], theta: state.scene.start.theta };
        drag = { kind: "heading", start: p };
        break;
      case "goal": state.scene.goal = p; break;
      case "polygon": {
        if (!state.draft) state.draft = { kind: "polygon", points: [p], open: true };
        else {
          const pts = state.draft.points;
          if (pts.length >= 3 && dist(toScreen(pts[0]), [sx, sy]) < 8) { closePolygon(); break; }
          const lastPt = pts[pts.length - 1];
          if (dist(lastPt, p) > 1e-9) pts.push(p);
        }
        break;
      }
    }
    redraw();
  });
  map.addEventListener("pointermove", (ev) => {
    if (!state.scene) return;
    const [sx, sy] = eventPos(ev);
    const w = toWorld(sx, sy);
    $("cursor").textContent = `x ${w[0].toFixed(2)} m   y ${w[1].toFixed(2)} m`;
    if (state.tool === "polygon" && state.draft) { state.draft.hover = snap(w); redraw(); }
    if (!drag) return;
    const p = snap(w);
    switch (drag.kind) {
      case "pan":
        view.ox -= (sx - drag.screen[0]) / view.scale;
        view.oy += (sy - drag.screen[1]) / view.scale;
        drag.screen = [sx, sy];
        break;
      case "move": {
        const o = state.scene.obstacles[state.selected];
        if (o) translate(o.shape, p[0] - drag.last[0], p[1] - drag.last[1]);
        drag.last = p;
        break;
      }
      case "start": state.scene.start.x = p[0]; state.scene.start.y = p[1]; break;
      case "goal": state.scene.goal = p; break;
      case "rect": state.draft.points = rectPoints(drag.start, p); break;
      case "circle": state.draft.radius = dist(drag.start, p); break;
      case "heading":
        if (dist(drag.start, w) > 0.05) state.scene.start.theta = Math.atan2(w[1] - drag.start[1], w[0] - drag.start[0]);
        break;
    }
    redraw();
  });
  map.addEventListener("pointerup", () => {
    if (!drag) return;
    const d = state.draft;
    if (drag.kind === "rect" && d) {
      const [a, , c] = d.points;
      if (Math.abs(c[0] - a[0]) > 0.02 && Math.abs(c[1] - a[1]) > 0.02) addObstacle({ kind: "polygon", points: d.points.map(round3) });
      state.draft = null;
    } else if (drag.kind === "circle" && d) {
      if (d.radius > 0.02) addObstacle({ kind: "circle", center: round3(d.center), radius: Math.round(d.radius * 1000) / 1000 });
      state.draft = null;
    }
    drag = null;
    redraw();
  });
  map.addEventListener("dblclick", () => { if (state.tool === "polygon") closePolygon(); });
  map.addEventListener("wheel", (ev) => {
    ev.preventDefault();
    const [sx, sy] = eventPos(ev);
    zoomAt(Math.exp(-ev.deltaY * 0.0015), sx, sy);
  }, { passive: false });

  function closePolygon() {
    const d = state.draft;
    if (!d || d.kind !== "polygon") return;
    // A double-click adds the same vertex twice: drop repeats.
    const pts = d.points.filter((p, i, a) => i === 0 || dist(p, a[i - 1]) > 1e-9);
    state.draft = null;
    if (pts.length >= 3) addObstacle({ kind: "polygon", points: pts.map(round3) });
    else $("hint").textContent = "A polygon needs at least three vertices.";
    redraw();
  }
  function addObstacle(shape) {
    state.scene.obstacles.push({ mapped: newMapped(), shape });
    select(state.scene.obstacles.length - 1);
  }

  document.addEventListener("keydown", (ev) => {
    if (ev.target.closest && ev.target.closest("input, select, textarea, dialog")) return;
    const keys = { v: "select", r: "rect", c: "circle", p: "polygon", s: "start", g: "goal" };
    if (ev.key === "Escape") { state.draft = null; redraw(); }
    else if (ev.key === "Enter" && state.tool === "polygon") closePolygon();
    else if (ev.key === "Delete" || ev.key === "Backspace") { deleteSelected(); ev.preventDefault(); }
    else if (ev.key === "m") toggleSelected();
    else if (ev.key === "+" || ev.key === "=") zoomAt(1.25, map.clientWidth / 2, map.clientHeight / 2);
    else if (ev.key === "-") zoomAt(0.8, map.clientWidth / 2, map.clientHeight / 2);
    else if (ev.key.startsWith("Arrow")) {
      // Arrow keys pan by a tenth of the view.
      const dx = { ArrowLeft: -1, ArrowRight: 1 }[ev.key] || 0, dy = { ArrowDown: -1, ArrowUp: 1 }[ev.key] || 0;
      view.ox += (dx * map.clientWidth) / 10 / view.scale;
      view.oy += (dy * map.clientHeight) / 10 / view.scale;
      ev.preventDefault();
      redraw();
    }
    else if (keys[ev.key] && !ev.ctrlKey && !ev.metaKey) setTool(keys[ev.key]);
  });
  $("zoom-in").addEventListener("click", () => zoomAt(1.25, map.clientWidth / 2, map.clientHeight / 2));
  $("zoom-out").addEventListener("click", () => zoomAt(0.8, map.clientWidth / 2, map.clientHeight / 2));
  $("zoom-fit").addEventListener("click", () => { fit(); redraw(); });

  // ------------------------------------------------------------ buttons
  $("error").addEventListener("click", clearError);
  $("plan").addEventListener("click", () => { clearError(); send({ type: "plan", scene: currentScene() }); });
  $("run").addEventListener("click", () => {
    clearError();
    send({ type: "run", scene: currentScene(), speed: Number($("speed").value), profile: $("profile").value });
  });
  $("stop").addEventListener("click", () => send({ type: "stop" }));
  $("export-run").addEventListener("click", () => {
    // Column names as in `run`'s trajectory.csv where they mean the same
    // (docs/outputs.md).
    const head = "cycle,t_s,est_x_m,est_y_m,est_theta_rad,true_x_m,true_y_m,true_theta_rad,k,s,v,a_deg,d_cm,mode,segment,collisions," +
      (state.run.pods.map((_, i) => `sonar${i}`).join(","));
    const rows = state.run.frames.map((f) => [
      f.cycle, f.t, f.pose.x, f.pose.y, f.pose.theta,
      f.true_pose ? f.true_pose.x : "", f.true_pose ? f.true_pose.y : "", f.true_pose ? f.true_pose.theta : "",
      f.k, f.s, f.v, f.a, f.d, f.mode, f.segment, f.collisions, ...f.sonar,
    ].join(","));
    download(`${(state.scene && state.scene.name || "run").replace(/[^A-Za-z0-9_-]/g, "_")}-telemetry.csv`, [head, ...rows].join("\n") + "\n", "text/csv");
  });
  $("save").addEventListener("click", () => send({ type: "export_toml", scene: currentScene() }));
  for (const [id, k] of [["arena-w", 0], ["arena-h", 1]]) {
    $(id).addEventListener("change", (ev) => {
      const v = Number(ev.target.value);
      if (state.scene && isFinite(v) && v >= 1 && v <= 200) { state.scene.arena.max[k] = v; redraw(); }
      else if (state.scene) ev.target.value = state.scene.arena.max[k];
    });
  }
  $("show-grown").addEventListener("change", (ev) => { state.showGrown = ev.target.checked; redraw(); });
  $("planner").addEventListener("change", () => { if (state.scene) state.scene.planner = $("planner").value; });
  $("load-file").addEventListener("change", async (ev) => {
    const file = ev.target.files[0];
    if (!file) return;
    clearError();
    if (file.size > 200 * 1024) { showError(`${file.name} is larger than 200 KiB`, "import_toml"); return; }
    send({ type: "import_toml", name: file.name, text: await file.text() });
    view.fitted = false;
    ev.target.value = "";
  });

  function fmt(v, digits, unit) { return v == null || !isFinite(v) ? "—" : `${v.toFixed(digits)}${unit}`; }
  function updatePlanFacts() {
    const p = state.plan;
    $("path-length").textContent = p ? fmt(p.length, 2, " m") : "—";
    $("path-points").textContent = p ? String(p.points.length) : "—";
    $("plan-time").textContent = p ? fmt(p.millis, 1, " ms") : "—";
  }
  function updateRunFacts() {
    const r = state.run;
    const f = r.frames.length ? r.frames[r.frames.length - 1] : null;
    $("run").disabled = r.running;
    $("profile").disabled = r.running;
    $("stop").disabled = !r.running;
    $("plan").disabled = r.running;
    $("export-run").disabled = !r.frames.length;
    const mode = $("mode");
    mode.textContent = f ? f.mode : "—";
    mode.className = "badge " + (f ? f.mode : "");
    $("run-time").textContent = f ? fmt(f.t, 1, " s") : "—";
    $("run-segment").textContent = f ? String(f.segment + 1) : "—";
    $("run-collisions").textContent = f ? String(f.collisions) : (r.summary ? String(r.summary.collisions) : "—");
    const s = r.summary;
    $("run-outcome").textContent = r.running ? "running" : s ? s.outcome : "—";
    $("run-detail").textContent = s
      ? `${s.detail}${s.detail ? " · " : ""}${fmt(s.distance, 2, " m")} driven in ${fmt(s.time, 1, " s")}, ${fmt(s.goal_error, 2, " m")} from the goal`
      : "";
    if (s) $("run-collisions").textContent = String(s.collisions);
  }

  // ------------------------------------------------------------ drawing
  function resize() {
    const dpr = window.devicePixelRatio || 1;
    for (const [c, g] of [[map, ctx], [chart, cctx]]) {
      c.width = Math.round(c.clientWidth * dpr);
      c.height = Math.round(c.clientHeight * dpr);
      g.setTransform(dpr, 0, 0, dpr, 0, 0);
    }
    if (!view.fitted && state.scene) { fit(); view.fitted = true; }
    redraw();
  }
  window.addEventListener("resize", resize);

  let pending = false;
  function redraw() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => { pending = false; syncPoseInputs(); drawMap(); drawChart(); });
  }

  const css = (name) => getComputedStyle(document.documentElement).getPropertyValue(name).trim();
  function pathOf(shape) {
    ctx.beginPath();
    if (shape.kind === "circle") {
      const [cx, cy] = toScreen(shape.center);
      ctx.arc(cx, cy, shape.radius * view.scale, 0, 2 * Math.PI);
    } else {
      shape.points.forEach((p, i) => { const [x, y] = toScreen(p); i ? ctx.lineTo(x, y) : ctx.moveTo(x, y); });
      if (!shape.open) ctx.closePath();
    }
  }
  let hatch = null;
  function hatchPattern() {
    if (hatch) return hatch;
    const c = document.createElement("canvas");
    c.width = c.height = 8;
    const g = c.getContext("2d");
    g.fillStyle = "#fff3e6"; g.fillRect(0, 0, 8, 8);
    g.strokeStyle = css("--unmapped"); g.lineWidth = 2;
    g.beginPath(); g.moveTo(0, 8); g.lineTo(8, 0); g.stroke();
    hatch = ctx.createPattern(c, "repeat");
    return hatch;
  }

  function drawMap() {
    const W = map.clientWidth, H = map.clientHeight;
    ctx.clearRect(0, 0, W, H);
    if (!state.scene) return;
    const s = state.scene;
    // Grid: 1 m lines (the thesis figures' grid), labelled.
    const [wx0, wy0] = toWorld(0, H), [wx1, wy1] = toWorld(W, 0);
    const step = view.scale < 12 ? 5 : 1;
    ctx.lineWidth = 1;
    ctx.font = "11px system-ui, sans-serif";
    ctx.fillStyle = "#8a96a3";
    for (let x = Math.ceil(wx0 / step) * step; x <= wx1; x += step) {
      const [sx] = toScreen([x, 0]);
      ctx.strokeStyle = x === 0 ? "#b7c2cd" : "#e6ebf0";
      ctx.beginPath(); ctx.moveTo(Math.round(sx) + 0.5, 0); ctx.lineTo(Math.round(sx) + 0.5, H); ctx.stroke();
      ctx.fillText(`${x}`, sx + 3, 12);
    }
    for (let y = Math.ceil(wy0 / step) * step; y <= wy1; y += step) {
      const [, sy] = toScreen([0, y]);
      ctx.strokeStyle = y === 0 ? "#b7c2cd" : "#e6ebf0";
      ctx.beginPath(); ctx.moveTo(0, Math.round(sy) + 0.5); ctx.lineTo(W, Math.round(sy) + 0.5); ctx.stroke();
      ctx.fillText(`${y}`, 3, sy - 3);
    }
    // Arena.
    const [ax0, ay0] = toScreen(s.arena.min), [ax1, ay1] = toScreen(s.arena.max);
    ctx.strokeStyle = "#3d4b5c"; ctx.lineWidth = 2;
    ctx.strokeRect(ax0, ay1, ax1 - ax0, ay0 - ay1);

    // Grown obstacles, on demand.
    if (state.showGrown && state.plan) {
      ctx.fillStyle = "rgba(31, 111, 235, 0.08)";
      ctx.strokeStyle = "rgba(31, 111, 235, 0.55)";
      ctx.setLineDash([5, 4]); ctx.lineWidth = 1;
      for (const g of state.plan.grown) { pathOf({ kind: "polygon", points: g }); ctx.fill(); ctx.stroke(); }
      const [b0, b1] = state.plan.free_bounds, [fx0, fy0] = toScreen(b0), [fx1, fy1] = toScreen(b1);
      ctx.strokeRect(fx0, fy1, fx1 - fx0, fy0 - fy1);
      ctx.setLineDash([]);
    }
    // Obstacles.
    s.obstacles.forEach((o, i) => {
      pathOf(o.shape);
      ctx.fillStyle = o.mapped ? css("--mapped") : hatchPattern();
      ctx.fill();
      ctx.lineWidth = i === state.selected ? 3 : 1.5;
      ctx.strokeStyle = i === state.selected ? css("--accent") : (o.mapped ? "#1d2733" : css("--unmapped"));
      ctx.stroke();
    });
    // Moving obstacles (from the file; where they are now during a run).
    const lastFrame = state.run.frames.length ? state.run.frames[state.run.frames.length - 1] : null;
    const moving = lastFrame && lastFrame.moving ? lastFrame.moving : (s.moving || []);
    for (const m of moving) {
      pathOf(m);
      ctx.fillStyle = "rgba(147, 51, 234, 0.18)"; ctx.fill();
      ctx.setLineDash([4, 3]); ctx.strokeStyle = "#7e22ce"; ctx.lineWidth = 1.5; ctx.stroke(); ctx.setLineDash([]);
    }
    // Draft.
    if (state.draft) {
      const d = state.draft;
      const shape = d.kind === "polygon" && d.open ? { ...d, points: d.hover ? [...d.points, d.hover] : d.points } : d;
      pathOf(shape);
      ctx.setLineDash([6, 4]); ctx.strokeStyle = css("--accent"); ctx.lineWidth = 2; ctx.stroke(); ctx.setLineDash([]);
      if (d.kind === "polygon") for (const p of d.points) { const [x, y] = toScreen(p); ctx.fillStyle = css("--accent"); ctx.fillRect(x - 3, y - 3, 6, 6); }
    }
    // Planned path with its way-points and length.
    if (state.plan && state.plan.points.length) {
      const pts = state.plan.points;
      ctx.strokeStyle = css("--path"); ctx.lineWidth = 2.5; ctx.lineJoin = "round";
      ctx.beginPath();
      pts.forEach((p, i) => { const [x, y] = toScreen(p); i ? ctx.lineTo(x, y) : ctx.moveTo(x, y); });
      ctx.stroke();
      ctx.fillStyle = "#fff";
      for (const p of pts) { const [x, y] = toScreen(p); ctx.beginPath(); ctx.arc(x, y, 3.5, 0, 7); ctx.fill(); ctx.stroke(); }
      const mid = pts[Math.floor((pts.length - 1) / 2)], nxt = pts[Math.min(pts.length - 1, Math.floor((pts.length - 1) / 2) + 1)];
      const [lx, ly] = toScreen([(mid[0] + nxt[0]) / 2, (mid[1] + nxt[1]) / 2]);
      label(`${state.plan.length.toFixed(2)} m`, lx + 8, ly - 8, css("--path"));
    }
    drawRun();
    // Start pose and goal.
    const st = s.start, [sx, sy] = toScreen([st.x, st.y]);
    ctx.save(); ctx.translate(sx, sy); ctx.rotate(-st.theta);
    ctx.fillStyle = "#16a34a"; ctx.strokeStyle = "#0b5d2a"; ctx.lineWidth = 1.5;
    ctx.beginPath(); ctx.moveTo(14, 0); ctx.lineTo(-8, 8); ctx.lineTo(-4, 0); ctx.lineTo(-8, -8); ctx.closePath(); ctx.fill(); ctx.stroke();
    ctx.restore();
    const [gx, gy] = toScreen(s.goal);
    ctx.strokeStyle = "#c62828"; ctx.lineWidth = 2.5;
    ctx.beginPath(); ctx.arc(gx, gy, 8, 0, 7); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(gx - 12, gy); ctx.lineTo(gx + 12, gy); ctx.moveTo(gx, gy - 12); ctx.lineTo(gx, gy + 12); ctx.stroke();
  }

  function label(text, x, y, color) {
    ctx.font = "600 12px system-ui, sans-serif";
    const w = ctx.measureText(text).width;
    ctx.fillStyle = "rgba(255,255,255,0.9)"; ctx.fillRect(x - 4, y - 13, w + 8, 18);
    ctx.fillStyle = color; ctx.fillText(text, x, y);
  }

  // The thesis's figures: the robot drawn every cycle as a segment as wide
  // as its tracks, perpendicular to its heading, centred on its position.
  function drawRun() {
    const r = state.run, frames = r.frames;
    if (!frames.length) return;
    const half = (r.track_width || 0.205) / 2;
    // Ground truth, thin dotted (simulator only).
    if (frames[0].true_pose) {
      ctx.strokeStyle = "rgba(29, 39, 51, 0.45)"; ctx.lineWidth = 1; ctx.setLineDash([2, 3]);
      ctx.beginPath();
      frames.forEach((f, i) => { const [x, y] = toScreen([f.true_pose.x, f.true_pose.y]); i ? ctx.lineTo(x, y) : ctx.moveTo(x, y); });
      ctx.stroke(); ctx.setLineDash([]);
    }
    ctx.lineWidth = 1.5;
    for (const f of frames) {
      const p = f.pose, nx = -Math.sin(p.theta) * half, ny = Math.cos(p.theta) * half;
      const [x0, y0] = toScreen([p.x + nx, p.y + ny]), [x1, y1] = toScreen([p.x - nx, p.y - ny]);
      ctx.strokeStyle = f.mode === "avoiding" ? css("--avoid") : css("--trail");
      ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
    }
    const f = frames[frames.length - 1];
    const pose = f.true_pose || f.pose;
    // The map matcher's uncertainty round the estimate: a 2-sigma ellipse,
    // dashed where the estimate is the odometry's alone.
    if (f.ellipse) {
      const e = f.ellipse, [ex, ey] = toScreen([f.pose.x, f.pose.y]);
      ctx.save(); ctx.translate(ex, ey); ctx.rotate(-e.angle);
      ctx.strokeStyle = e.source === "map" ? "rgba(39, 174, 96, 0.9)" : "rgba(142, 68, 173, 0.9)";
      ctx.lineWidth = 1.5; ctx.setLineDash(e.source === "odometry" ? [4, 3] : []);
      ctx.beginPath();
      ctx.ellipse(0, 0, Math.max(2, 2 * e.major * view.scale), Math.max(2, 2 * e.minor * view.scale), 0, 0, 2 * Math.PI);
      ctx.stroke(); ctx.setLineDash([]); ctx.restore();
    }
    // Sonar cones: from each pod, shaded by the raw reading (255 = near).
    r.pods.forEach((pod, i) => {
      const rd = f.sonar[i];
      if (rd === undefined) return;
      const c = Math.cos(pose.theta), sn = Math.sin(pose.theta);
      const px = pose.x + pod.x * c - pod.y * sn, py = pose.y + pod.x * sn + pod.y * c;
      const dir = pose.theta + pod.direction;
      const range = sonarRange(rd, pod.max_range);
      const [ox, oy] = toScreen([px, py]);
      const a0 = -(dir + pod.beam_width / 2), a1 = -(dir - pod.beam_width / 2);
      const near = rd / 255;
      ctx.fillStyle = `rgba(${Math.round(60 + 180 * near)}, ${Math.round(130 - 80 * near)}, 200, ${0.10 + 0.25 * near})`;
      ctx.beginPath(); ctx.moveTo(ox, oy); ctx.arc(ox, oy, range * view.scale, a0, a1); ctx.closePath(); ctx.fill();
      ctx.strokeStyle = "rgba(60, 80, 120, 0.35)"; ctx.lineWidth = 1; ctx.stroke();
      const [tx, ty] = toScreen([px + Math.cos(dir) * (range + 0.12), py + Math.sin(dir) * (range + 0.12)]);
      ctx.font = "11px system-ui, sans-serif"; ctx.fillStyle = "#334155";
      ctx.fillText(String(rd), tx - 8, ty + 4);
    });
    // The robot body.
    const [bx, by] = toScreen([pose.x, pose.y]);
    ctx.save(); ctx.translate(bx, by); ctx.rotate(-pose.theta);
    const L = 0.30 * view.scale, Wd = (r.track_width || 0.205) * view.scale;
    ctx.fillStyle = f.collisions ? "rgba(198, 40, 40, 0.85)" : f.touching ? "rgba(217, 130, 43, 0.9)" : "rgba(22, 163, 74, 0.85)";
    ctx.strokeStyle = "#0f2e1a"; ctx.lineWidth = 1.5;
    ctx.fillRect(-L / 2, -Wd / 2, L, Wd); ctx.strokeRect(-L / 2, -Wd / 2, L, Wd);
    ctx.beginPath(); ctx.moveTo(0, 0); ctx.lineTo(L / 2 + 6, 0); ctx.stroke();
    ctx.restore();
  }

  // Rough inverse of the thesis's table 1, for drawing only: 255 up to
  // 0.62 m, about linear to ~6 at 1.67 m, nothing beyond.
  function sonarRange(reading, maxRange) {
    if (reading >= 255) return 0.62;
    if (reading <= 6) return maxRange || 2;
    const t = (255 - reading) / (255 - 6);
    return Math.min(maxRange || 2, 0.62 + t * (1.67 - 0.62));
  }

  // Strip charts of K, S and V against time.
  function drawChart() {
    const W = chart.clientWidth, H = chart.clientHeight;
    cctx.clearRect(0, 0, W, H);
    const frames = state.run.frames;
    const series = [
      { key: "k", name: "K", lo: 0, hi: 1, color: "#9333ea" },
      { key: "s", name: "S", lo: -90, hi: 90, color: "#1f6feb" },
      { key: "v", name: "V", lo: 0, hi: 32, color: "#16a34a" },
    ];
    const left = 44, right = 12, top = 8, gap = 8;
    const h = (H - top - 18 - gap * (series.length - 1)) / series.length;
    const tEnd = frames.length ? Math.max(frames[frames.length - 1].t, 10) : 10;
    const tStart = Math.max(0, tEnd - 120);
    const tx = (t) => left + ((t - tStart) / (tEnd - tStart)) * (W - left - right);
    cctx.font = "11px system-ui, sans-serif";
    series.forEach((s, i) => {
      const y0 = top + i * (h + gap);
      const ty = (v) => y0 + h - ((Math.max(s.lo, Math.min(s.hi, v)) - s.lo) / (s.hi - s.lo)) * h;
      cctx.fillStyle = "#f7f9fb"; cctx.fillRect(left, y0, W - left - right, h);
      cctx.strokeStyle = "#dde3ea"; cctx.strokeRect(left + 0.5, y0 + 0.5, W - left - right - 1, h - 1);
      if (s.lo < 0) { cctx.beginPath(); cctx.moveTo(left, ty(0)); cctx.lineTo(W - right, ty(0)); cctx.stroke(); }
      cctx.fillStyle = s.color; cctx.font = "600 12px system-ui, sans-serif"; cctx.fillText(s.name, 8, y0 + h / 2 + 4);
      cctx.fillStyle = "#8a96a3"; cctx.font = "10px system-ui, sans-serif";
      cctx.fillText(String(s.hi), 22, y0 + 9); cctx.fillText(String(s.lo), 22, y0 + h - 1);
      cctx.strokeStyle = s.color; cctx.lineWidth = 1.5;
      cctx.beginPath();
      let started = false;
      for (const f of frames) {
        if (f.t < tStart) continue;
        const x = tx(f.t), y = ty(f[s.key]);
        started ? cctx.lineTo(x, y) : cctx.moveTo(x, y);
        started = true;
      }
      cctx.stroke();
    });
    cctx.fillStyle = "#8a96a3";
    for (let t = Math.ceil(tStart / 10) * 10; t <= tEnd; t += 10) cctx.fillText(`${t} s`, tx(t) - 8, H - 4);
  }

  // ------------------------------------------------------------ fuzzy viewer
  $("open-fuzzy").addEventListener("click", () => {
    $("fuzzy").showModal();
    requestFuzzy();
  });
  $("fuzzy-controller").addEventListener("change", () => requestFuzzy(false));
  $("fuzzy-x").addEventListener("change", () => requestFuzzy(true));
  $("fuzzy-y").addEventListener("change", () => requestFuzzy(true));
  function requestFuzzy(withAxes) {
    $("fuzzy-error").hidden = true;
    const c = $("fuzzy-controller").value;
    if (!c) {
      $("fuzzy-error").textContent = "The server has no fuzzy controllers to show.";
      $("fuzzy-error").hidden = false;
      return;
    }
    const msg = { type: "fuzzy", controller: c, resolution: 41 };
    const x = Number($("fuzzy-x").value), y = Number($("fuzzy-y").value);
    if (withAxes === true && x !== y) msg.axes = [x, y];
    send(msg);
  }
  function fillAxes(msg) {
    for (const [id, k] of [["fuzzy-x", 0], ["fuzzy-y", 1]]) {
      const sel = $(id);
      sel.innerHTML = "";
      msg.inputs.forEach((v, i) => {
        const o = document.createElement("option");
        o.value = String(i); o.textContent = v.name;
        sel.appendChild(o);
      });
      sel.value = String(msg.axes[k]);
      sel.disabled = msg.inputs.length < 2;
    }
  }
  const palette = ["#1f6feb", "#16a34a", "#d9822b", "#9333ea", "#c62828", "#0891b2", "#ca8a04", "#db2777", "#475569"];
  function showFuzzy(msg) {
    fillAxes(msg);
    const body = $("fuzzy-body");
    body.innerHTML = "";
    const add = (title, cls) => {
      const fig = document.createElement("figure");
      const cap = document.createElement("figcaption");
      cap.textContent = title;
      const c = document.createElement("canvas");
      if (cls) c.className = cls;
      fig.append(cap, c);
      body.appendChild(fig);
      const dpr = window.devicePixelRatio || 1;
      c.width = c.clientWidth * dpr; c.height = c.clientHeight * dpr;
      const g = c.getContext("2d"); g.setTransform(dpr, 0, 0, dpr, 0, 0);
      return [g, c.clientWidth, c.clientHeight];
    };
    for (const v of [...msg.inputs, ...msg.outputs]) {
      const [g, W, H] = add(`${v.name}  [${v.range[0]}, ${v.range[1]}]`);
      const l = 30, r = 10, t = 30, b = 20;
      const X = (x) => l + ((x - v.range[0]) / (v.range[1] - v.range[0] || 1)) * (W - l - r);
      const Y = (m) => t + (1 - m) * (H - t - b);
      g.strokeStyle = "#dde3ea"; g.strokeRect(l, t, W - l - r, H - t - b);
      g.fillStyle = "#8a96a3"; g.font = "10px system-ui, sans-serif";
      g.fillText("1", 18, t + 4); g.fillText("0", 18, H - b);
      g.fillText(String(v.range[0]), l, H - 6); g.fillText(String(v.range[1]), W - r - 20, H - 6);
      v.terms.forEach((term, i) => {
        g.strokeStyle = palette[i % palette.length]; g.lineWidth = 2; g.beginPath();
        term.points.forEach(([x, m], j) => (j ? g.lineTo(X(x), Y(m)) : g.moveTo(X(x), Y(m))));
        g.stroke();
        const peak = term.points.reduce((a, p) => (p[1] > a[1] ? p : a), term.points[0] || [0, 0]);
        g.fillStyle = palette[i % palette.length]; g.font = "600 10px system-ui, sans-serif";
        // Labels alternate between two rows so neighbours do not collide.
        const tw = g.measureText(term.name).width;
        g.fillText(term.name, Math.min(W - r - tw, Math.max(l, X(peak[0]) - tw / 2)), i % 2 ? t - 4 : t - 16);
      });
    }
    for (const s of msg.surfaces) {
      const held = msg.inputs.filter((_, i) => !msg.axes.includes(i)).map((v) => v.name);
      const note = held.length ? `; ${held.join(", ")} at mid-range` : "";
      const [g, W, H] = add(`${s.z} over ${s.x} (→)${s.y ? ` and ${s.y} (↑)` : ""}${note}`, "surface");
      const l = 40, r = 60, t = 10, b = 24;
      const cw = (W - l - r) / s.xs.length, ch = (H - t - b) / s.ys.length;
      const [z0, z1] = s.z_range;
      const color = (z) => {
        if (z === null || !isFinite(z)) return "#c9ced6"; // no rule fired
        const u = Math.max(0, Math.min(1, (z - z0) / (z1 - z0 || 1)));
        // blue → white → orange diverging scale
        const a = [31, 111, 235], m = [247, 249, 251], c = [217, 130, 43];
        const [p, q, k] = u < 0.5 ? [a, m, u * 2] : [m, c, (u - 0.5) * 2];
        return `rgb(${p.map((v, i) => Math.round(v + (q[i] - v) * k)).join(",")})`;
      };
      s.values.forEach((row, j) => row.forEach((z, i) => {
        g.fillStyle = color(z);
        g.fillRect(l + i * cw, t + (s.ys.length - 1 - j) * ch, Math.ceil(cw), Math.ceil(ch));
      }));
      g.fillStyle = "#5f6b7a"; g.font = "10px system-ui, sans-serif";
      g.fillText(String(s.xs[0]), l, H - 8); g.fillText(String(s.xs[s.xs.length - 1]), W - r - 24, H - 8);
      g.fillText(String(s.ys[0]), 4, H - b); g.fillText(String(s.ys[s.ys.length - 1]), 4, t + 8);
      for (let k = 0; k <= 10; k++) { g.fillStyle = color(z0 + ((z1 - z0) * k) / 10); g.fillRect(W - r + 14, t + (10 - k) * ((H - t - b) / 11), 14, (H - t - b) / 11 + 1); }
      g.fillStyle = "#5f6b7a"; g.fillText(String(z1), W - r + 32, t + 8); g.fillText(String(z0), W - r + 32, H - b);
    }
  }

  // ------------------------------------------------------------ test hook
  // Stable, read-only helpers for the browser tests and for scripting the
  // page from the console: map world metres to client pixels and back.
  window.fuzzynav = {
    toClient(p) {
      const r = map.getBoundingClientRect();
      const [x, y] = toScreen(p);
      return { x: r.left + x, y: r.top + y };
    },
    scene: () => JSON.parse(JSON.stringify(state.scene)),
    plan: () => state.plan,
    frames: () => state.run.frames.length,
    modes: () => [...new Set(state.run.frames.map((f) => f.mode))],
    times: () => state.run.frames.map((f) => [f.cycle, f.t]),
  };

  setTool("select");
  resize();
  connect();
})();
