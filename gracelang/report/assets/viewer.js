// gracelang report viewer: the scene cloud and the grasps of one set (or two, side by side),
// drawn with three.js from the JSON in #grace-data (written by gracelang/report/page.py).
// Renders on demand (after input), never in a loop; counts go into body data attributes so a
// headless browser can check the page (tests/report/test_browser.py).
(function () {
  "use strict";
  const body = document.body;
  const errors = window.graceErrors || [];  // filled by errors.js
  if (errors.length) {
    body.dataset.errors = String(errors.length);
    body.dataset.lastError = errors[errors.length - 1];
  }

  const data = JSON.parse(document.getElementById("grace-data").textContent);
  const view = document.getElementById("view");
  const panel = document.getElementById("panel");
  const tip = document.getElementById("tip");
  const sets = data.sets;
  const state = { colour: "U", level: "all", top: 0, selected: null, hover: null };
  // the initial view from the URL, e.g. report.html#colour=p:clear&level=2&top=10&select=3
  // (select=RANK in the first set, or SET:RANK)
  const hash = new URLSearchParams(location.hash.slice(1));
  for (const [key, value] of hash) {
    if (key === "colour" || key === "level") state[key] = value;
    if (key === "top") state.top = Number(value) || 0;
  }

  // ---- data decoding ------------------------------------------------------------------
  function decode(text, Type) {
    const bin = atob(text);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new Type(bytes.buffer);
  }
  const positions = decode(data.cloud.positions, Float32Array);
  const labels = decode(data.cloud.labels, Uint16Array);
  const legend = data.cloud.legend.map((e) => new THREE.Color(e.color));
  const colours = new Float32Array(labels.length * 3);
  for (let i = 0; i < labels.length; i++) legend[labels[i]].toArray(colours, 3 * i);

  // ---- colour scales ------------------------------------------------------------------
  const RDYLBU = ["#d73027", "#fc8d59", "#fee090", "#e0f3f8", "#91bfdb", "#4575b4"];
  const LEVELS = ["#d73027", "#fee08b", "#1a9850"];
  const PASS = "#1a9850", FAIL = "#d73027";
  const HINT = '<p class="hint">hover a grasp; click it (or a row) for its criteria</p>';
  const STRONG = 5;  // the best grasps drawn opaque; the rest faint, so the best stay visible
  const allU = sets.flatMap((s) => s.grasps.map((g) => g.U));
  const uLow = allU.length ? Math.min(...allU) : -1;
  const uHigh = Math.max(...allU, uLow + 1e-9);
  const nLevels = Math.max(1, ...sets.map((s) => s.levels.length));
  function ramp(t) {
    const x = Math.min(Math.max(t, 0), 1) * (RDYLBU.length - 1);
    const k = Math.min(Math.floor(x), RDYLBU.length - 2);
    return new THREE.Color(RDYLBU[k]).lerp(new THREE.Color(RDYLBU[k + 1]), x - k);
  }
  function levelColour(level) {  // red (no level holds) through yellow to green (all hold)
    const t = level / Math.max(nLevels, 1);
    const [a, b] = t < 0.5 ? [LEVELS[0], LEVELS[1]] : [LEVELS[1], LEVELS[2]];
    return new THREE.Color(a).lerp(new THREE.Color(b), t < 0.5 ? 2 * t : 2 * t - 1);
  }
  function graspColour(set, g) {
    if (state.colour === "U") return ramp((g.U - uLow) / (uHigh - uLow));
    if (state.colour === "level") return levelColour(g.level);
    const k = set.criteria.indexOf(state.colour.slice(2));
    return new THREE.Color(k >= 0 && g.p[k] > 0.5 ? PASS : FAIL);
  }

  // ---- three.js scene -----------------------------------------------------------------
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xf4f5f7);
  renderer.setScissorTest(true);
  view.appendChild(renderer.domElement);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 30);
  camera.up.set(0, 0, 1);
  camera.position.fromArray(data.view.eye);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.fromArray(data.view.target);
  controls.update();

  const cloudGeometry = new THREE.BufferGeometry();
  cloudGeometry.setAttribute("position", new THREE.BufferAttribute(positions, 3));
  cloudGeometry.setAttribute("color", new THREE.BufferAttribute(colours, 3));
  const cloudMaterial = new THREE.PointsMaterial({ size: data.cloud.point_size, vertexColors: true });

  function handMeshes(hand) {
    return hand.boxes.map((b) => {
      const geometry = new THREE.BoxGeometry(2 * b.half[0], 2 * b.half[1], 2 * b.half[2]);
      return { geometry, edges: new THREE.EdgesGeometry(geometry), center: b.center, name: b.name };
    });
  }

  const views = sets.map((set, s) => {
    const scene = new THREE.Scene();
    scene.add(new THREE.Points(cloudGeometry, cloudMaterial));
    scene.add(new THREE.AmbientLight(0xffffff, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.8);
    sun.position.set(0.4, -0.6, 1.0);
    scene.add(sun);
    const axes = new THREE.AxesHelper(0.05);
    axes.position.fromArray(data.view.target);
    const parts = handMeshes(set.hand);
    const grasps = set.grasps.map((g, i) => {
      const group = new THREE.Group();
      group.matrixAutoUpdate = false;
      group.matrix.set(...g.T);
      const palm = new THREE.MeshLambertMaterial({ transparent: true });
      const finger = new THREE.MeshLambertMaterial({ transparent: true });
      const edgeMaterial = new THREE.LineBasicMaterial({ color: 0x222222 });
      for (const part of parts) {
        const mesh = new THREE.Mesh(part.geometry, part.name === "palm" ? palm : finger);
        mesh.position.fromArray(part.center);
        mesh.userData = { set: s, index: i };
        mesh.renderOrder = set.grasps.length - i;  // the best drawn last, over the others
        const edges = new THREE.LineSegments(part.edges, edgeMaterial);
        edges.position.fromArray(part.center);
        group.add(mesh, edges);
      }
      scene.add(group);
      return { group, materials: [palm, finger], edgeMaterial, data: g };
    });
    return { set, scene, grasps };
  });

  function shown(g, i) {
    if (state.top && i >= state.top) return false;
    return state.level === "all" || g.level === Number(state.level);
  }

  function restyle() {
    for (const v of views) {
      let visible = 0;  // the best STRONG of the grasps shown are drawn opaque
      v.grasps.forEach((item, i) => {
        item.group.visible = shown(item.data, i);
        const active = [state.selected, state.hover].some((x) => x && x.set === v && x.index === i);
        // with a grasp selected, the others fade; else the best STRONG shown are opaque
        const strong = active || (!state.selected && item.group.visible && visible++ < STRONG);
        const [palm, finger] = item.materials;
        palm.opacity = active ? 0.8 : strong ? 0.4 : 0.12;  // the palm would hide the object
        finger.opacity = active ? 1.0 : strong ? 0.92 : 0.2;
        for (const m of item.materials) {
          m.color.copy(graspColour(v.set, item.data));
          m.depthWrite = strong && m === finger;
          m.emissive.setHex(active ? 0x333333 : 0x000000);
        }
        item.edgeMaterial.visible = strong;
        const row = panel.querySelector(`tr[data-set="${views.indexOf(v)}"][data-index="${i}"]`);
        if (row) row.classList.toggle("hidden", !item.group.visible);
        if (row) row.classList.toggle("selected", active && state.selected !== null);
      });
    }
    drawLegend();
    render();
  }

  function render() {
    const w = view.clientWidth, h = view.clientHeight, n = views.length;
    renderer.setSize(w, h, false);
    camera.aspect = w / n / h;
    const across = (40 * Math.PI) / 360;  // keep at least 40° across a narrow (side-by-side) view
    camera.fov = Math.max(45, (360 / Math.PI) * Math.atan(Math.tan(across) / camera.aspect));
    camera.updateProjectionMatrix();
    views.forEach((v, k) => {
      renderer.setViewport((k * w) / n, 0, w / n, h);
      renderer.setScissor((k * w) / n, 0, w / n, h);
      renderer.render(v.scene, camera);
    });
  }
  let pending = false;
  function requestRender() {
    if (!pending) {
      pending = true;
      requestAnimationFrame(() => { pending = false; render(); });
    }
  }
  controls.addEventListener("change", requestRender);
  window.addEventListener("resize", requestRender);

  // ---- picking --------------------------------------------------------------------------
  const raycaster = new THREE.Raycaster();
  function pick(event) {
    const rect = renderer.domElement.getBoundingClientRect();
    const n = views.length, width = rect.width / n;
    const k = Math.min(n - 1, Math.floor((event.clientX - rect.left) / width));
    const x = ((event.clientX - rect.left - k * width) / width) * 2 - 1;
    const y = -((event.clientY - rect.top) / rect.height) * 2 + 1;
    raycaster.setFromCamera(new THREE.Vector2(x, y), camera);
    const meshes = views[k].grasps.filter((g) => g.group.visible)
      .flatMap((g) => g.group.children.filter((c) => c.isMesh));
    const hit = raycaster.intersectObjects(meshes, false)[0];
    return hit ? { set: views[k], index: hit.object.userData.index } : null;
  }
  renderer.domElement.addEventListener("pointermove", (event) => {
    const hit = pick(event);
    const same = hit && state.hover && hit.set === state.hover.set && hit.index === state.hover.index;
    if (!same && (hit || state.hover)) { state.hover = hit; restyle(); }
    tip.hidden = !hit;
    if (hit) {
      tip.innerHTML = summary(hit.set.set, hit.index);
      tip.style.left = event.clientX + 14 + "px";
      tip.style.top = event.clientY + 14 + "px";
    }
  });
  renderer.domElement.addEventListener("click", (event) => {
    const hit = pick(event);
    if (hit) select(hit.set, hit.index);
    else if (state.selected) {  // a click on nothing clears the selection
      state.selected = null;
      document.getElementById("detail").innerHTML = HINT;
      restyle();
    }
  });

  function select(v, index) {
    state.selected = { set: v, index };
    document.getElementById("detail").innerHTML = detail(v.set, index);
    restyle();
  }

  // ---- text -----------------------------------------------------------------------------
  const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" }[c]));
  const outcomeText = (o) => (o ? (o.success ? "✔ " : "✘ ") + o.category : "not executed");
  function summary(set, i) {
    const g = set.grasps[i];
    return `<b>${esc(set.name)} #${g.rank}</b> U ${g.U.toFixed(3)} · level ${g.level}/${set.levels.length}` +
      `<br>${g.fails ? "fails first: <b>" + esc(g.fails) + "</b>" : "every level holds"}<br>${esc(outcomeText(g.outcome))}`;
  }
  function detail(set, i) {
    const g = set.grasps[i];
    const rows = set.levels.map((members, lv) => members.map((c) => {
      const p = g.p[set.criteria.indexOf(c)];
      return `<tr class="${p > 0.5 ? "pass" : "fail"}"><td>${lv + 1}</td><td>${esc(c)}</td>` +
        `<td>${p.toFixed(3)}</td><td>${c === g.fails ? "← first to fail" : ""}</td></tr>`;
    }).join("")).join("");
    const o = g.outcome;
    return `<h3>${esc(set.name)} grasp #${g.rank}</h3>` +
      `<p>U = ${g.U.toFixed(4)}; levels satisfied from the top: ${g.level} of ${set.levels.length}</p>` +
      `<table><tr><th>level</th><th>criterion</th><th>p</th><th></th></tr>${rows}</table>` +
      `<p>executed: <b>${esc(outcomeText(o))}</b>${o && o.detail ? "<br><small>" + esc(o.detail) + "</small>" : ""}</p>`;
  }

  function drawLegend() {
    const box = document.getElementById("legend");
    let scale;
    if (state.colour === "U") {
      scale = `<div class="ramp" style="background:linear-gradient(90deg,${RDYLBU.join(",")})"></div>` +
        `<div class="ends"><span>U ${uLow.toFixed(2)}</span><span>${uHigh.toFixed(2)}</span></div>`;
    } else if (state.colour === "level") {
      scale = [...Array(nLevels + 1).keys()].map((lv) =>
        `<span class="sw" style="background:#${levelColour(lv).getHexString()}"></span>${lv} `).join("") +
        "<small> levels satisfied</small>";
    } else {
      scale = `<span class="sw" style="background:${PASS}"></span>p &gt; 0.5 ` +
        `<span class="sw" style="background:${FAIL}"></span>fails (${esc(state.colour.slice(2))})`;
    }
    const points = data.cloud.legend.filter((e) => e.count > 0).map((e) =>
      `<div><span class="sw" style="background:${e.color}"></span>${esc(e.name)}</div>`).join("");
    box.innerHTML = `<div class="scale">${scale}</div><div class="points">${points}</div>`;
  }

  function buildPanel() {
    const meta = Object.entries(data.meta).map(([k, v]) => `<tr><td>${esc(k)}</td><td>${esc(v)}</td></tr>`).join("");
    const criteria = [...new Set(sets.flatMap((s) => s.criteria))];
    const options = ['<option value="U">utility U</option>', '<option value="level">level satisfied</option>']
      .concat(criteria.map((c) => `<option value="p:${esc(c)}">pass/fail: ${esc(c)}</option>`)).join("");
    const levelOptions = ['<option value="all">all levels</option>']
      .concat([...Array(nLevels + 1).keys()].map((lv) => `<option value="${lv}">level ${lv} only</option>`)).join("");
    const most = Math.max(...sets.map((s) => s.grasps.length));
    const tables = sets.map((set, s) => {
      const rows = set.grasps.map((g, i) =>
        `<tr data-set="${s}" data-index="${i}"><td>${g.rank}</td><td>${g.U.toFixed(3)}</td>` +
        `<td>${g.level}</td><td>${esc(g.fails || "–")}</td><td>${esc(g.outcome ? g.outcome.category : "–")}</td></tr>`).join("");
      return `<h3>${esc(set.name)}: ${set.grasps.length} of ${set.total} grasps` +
        (set.executed ? `, ${set.successes}/${set.executed} executed succeeded` : "") + "</h3>" +
        `<table class="grasps"><tr><th>#</th><th>U</th><th>level</th><th>fails first</th><th>outcome</th></tr>${rows}</table>`;
    }).join("");
    panel.innerHTML = `<h2>${esc(data.title)}</h2><table class="meta">${meta}</table>` +
      `<label>colour by <select id="colour">${options}</select></label>` +
      `<label>show <select id="level">${levelOptions}</select></label>` +
      `<label>best <input id="top" type="range" min="1" max="${most}" value="${most}"> <span id="topn">${most}</span></label>` +
      `<div id="legend"></div><p class="hint">drag: rotate · right-drag: pan · wheel: zoom</p><div id="detail">${HINT}</div>${tables}`;
    document.getElementById("colour").value = state.colour;
    document.getElementById("level").value = state.level;
    if (state.top) {
      document.getElementById("top").value = String(state.top);
      document.getElementById("topn").textContent = String(state.top);
    }
    document.getElementById("colour").onchange = (e) => { state.colour = e.target.value; restyle(); };
    document.getElementById("level").onchange = (e) => { state.level = e.target.value; restyle(); };
    document.getElementById("top").oninput = (e) => {
      state.top = Number(e.target.value);
      document.getElementById("topn").textContent = e.target.value;
      restyle();
    };
    panel.querySelectorAll("tr[data-set]").forEach((row) => {
      row.onclick = () => select(views[Number(row.dataset.set)], Number(row.dataset.index));
    });
    if (views.length > 1) {
      view.insertAdjacentHTML("beforeend", views.map((v, k) =>
        `<div class="setname" style="left:${(100 * k) / views.length}%">${esc(v.set.name)}</div>` +
        (k ? `<div class="divider" style="left:${(100 * k) / views.length}%"></div>` : "")).join(""));
    }
  }

  buildPanel();
  restyle();
  if (hash.has("select")) {
    const [s, rank] = hash.get("select").includes(":") ? hash.get("select").split(":") : [0, hash.get("select")];
    const v = views[Number(s)];
    if (v && v.grasps[Number(rank) - 1]) select(v, Number(rank) - 1);
  }
  window.graceReport = {
    data, views, camera, canvas: renderer.domElement, grasps: views.flatMap((v) => v.grasps), errors,
  };
  body.dataset.grasps = String(window.graceReport.grasps.length);
  body.dataset.graspsPerSet = views.map((v) => v.grasps.length).join(",");
  body.dataset.points = String(labels.length);
  body.dataset.webgl = renderer.getContext() ? "yes" : "no";
  body.dataset.readyMs = performance.now().toFixed(0);
  body.dataset.status = errors.length ? "error" : "ready";
})();
