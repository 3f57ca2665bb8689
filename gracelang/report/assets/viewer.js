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
  const text = window.gracePanel;  // panel.js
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
        // with a grasp selected, the others of its set fade; else the best STRONG shown are opaque
        const calm = !state.selected || state.selected.set !== v;
        const strong = active || (calm && item.group.visible && visible++ < STRONG);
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
      tip.innerHTML = text.summary(hit.set.set, hit.index);
      tip.style.left = event.clientX + 14 + "px";
      tip.style.top = event.clientY + 14 + "px";
    }
  });
  renderer.domElement.addEventListener("click", (event) => {
    const hit = pick(event);
    if (hit) select(hit.set, hit.index);
    else if (state.selected) {  // a click on nothing clears the selection
      state.selected = null;
      document.getElementById("detail").innerHTML = text.HINT;
      restyle();
    }
  });

  function select(v, index) {
    state.selected = { set: v, index };
    document.getElementById("detail").innerHTML = text.detail(v.set, index);
    restyle();
  }

  function drawLegend() {
    const scale = {
      mode: state.colour, ramp: RDYLBU, low: uLow, high: uHigh, pass: PASS, fail: FAIL,
      levels: [...Array(nLevels + 1).keys()].map((lv) => "#" + levelColour(lv).getHexString()),
    };
    document.getElementById("legend").innerHTML = text.legend(scale, data.cloud.legend);
  }

  function buildPanel() {
    panel.innerHTML = text.panel(data, nLevels);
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
    if (views.length > 1) view.insertAdjacentHTML("beforeend", text.setLabels(sets.map((s) => s.name)));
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
