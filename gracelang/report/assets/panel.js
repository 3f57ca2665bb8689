// gracelang report panel: the HTML of the side panel, the tooltip and the legend, built from
// the report's JSON (no three.js here); viewer.js wires it to the 3D view.
(function () {
  "use strict";
  const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" }[c]));
  const outcomeText = (o) => (o ? (o.success ? "✔ " : "✘ ") + o.category +
    (o.success ? (o.firm ? ", firm" : ", not firm") : "") : "not executed");
  const firmText = (o) => (o && o.success ? (o.firm ? "yes" : "no") : "–");
  const HINT = '<p class="hint">hover a grasp; click it (or a row) for its criteria</p>';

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
      `<p>executed: <b>${esc(outcomeText(o))}</b>${o && o.detail ? "<br><small>" + esc(o.detail) + "</small>" : ""}` +
      `${o && o.grip ? "<br><small>" + esc(o.grip) + "</small>" : ""}</p>`;
  }

  // scale: {mode: "U" | "level" | "p:NAME", ramp: [css colours], low, high, levels: [css per level],
  // pass, fail}
  function legend(scale, cloudLegend) {
    let html;
    const digits = Math.min(6, Math.max(2, 1 - Math.floor(Math.log10(scale.high - scale.low))));
    if (scale.mode === "U") {
      html = `<div class="ramp" style="background:linear-gradient(90deg,${scale.ramp.join(",")})"></div>` +
        `<div class="ends"><span>U ${scale.low.toFixed(digits)}</span><span>${scale.high.toFixed(digits)}</span></div>`;
    } else if (scale.mode === "level") {
      html = scale.levels.map((colour, lv) =>
        `<span class="sw" style="background:${colour}"></span>${lv} `).join("") + "<small> levels satisfied</small>";
    } else {
      html = `<span class="sw" style="background:${scale.pass}"></span>p &gt; 0.5 ` +
        `<span class="sw" style="background:${scale.fail}"></span>fails (${esc(scale.mode.slice(2))})`;
    }
    const points = cloudLegend.filter((e) => e.count > 0).map((e) =>
      `<div><span class="sw" style="background:${e.color}"></span>${esc(e.name)}</div>`).join("");
    return `<div class="scale">${html}</div><div class="points">${points}</div>`;
  }

  function graspTable(set, s) {
    const rows = set.grasps.map((g, i) =>
      `<tr data-set="${s}" data-index="${i}"><td>${g.rank}</td><td>${g.U.toFixed(3)}</td>` +
      `<td>${g.level}</td><td>${esc(g.fails || "–")}</td><td>${esc(g.outcome ? g.outcome.category : "–")}</td><td>${firmText(g.outcome)}</td></tr>`).join("");
    return `<h3>${esc(set.name)}: ${set.grasps.length} of ${set.total} grasps` +
      (set.executed ? `, ${set.successes}/${set.executed} executed succeeded (${set.firm} firm)` : "") + "</h3>" +
      `<table class="grasps"><tr><th>#</th><th>U</th><th>level</th><th>fails first</th><th>outcome</th><th>firm</th></tr>${rows}</table>`;
  }

  // The whole panel: title, run facts, the controls (ids colour, level, top, topn), legend,
  // detail and one table per set.
  function panel(data, nLevels) {
    const sets = data.sets;
    const meta = Object.entries(data.meta).map(([k, v]) => `<tr><td>${esc(k)}</td><td>${esc(v)}</td></tr>`).join("");
    const criteria = [...new Set(sets.flatMap((s) => s.criteria))];
    const options = ['<option value="U">utility U</option>', '<option value="level">level satisfied</option>']
      .concat(criteria.map((c) => `<option value="p:${esc(c)}">pass/fail: ${esc(c)}</option>`)).join("");
    const levelOptions = ['<option value="all">all levels</option>']
      .concat([...Array(nLevels + 1).keys()].map((lv) => `<option value="${lv}">level ${lv} only</option>`)).join("");
    const most = Math.max(...sets.map((s) => s.grasps.length));
    return `<h2>${esc(data.title)}</h2><table class="meta">${meta}</table>` +
      `<label>colour by <select id="colour">${options}</select></label>` +
      `<label>show <select id="level">${levelOptions}</select></label>` +
      `<label>best <input id="top" type="range" min="1" max="${most}" value="${most}"> <span id="topn">${most}</span></label>` +
      `<div id="legend"></div><p class="hint">drag: rotate · right-drag: pan · wheel: zoom</p>` +
      `<div id="detail">${HINT}</div>${sets.map(graspTable).join("")}`;
  }

  // Names over each side of a comparison, and a line between them.
  function setLabels(names) {
    return names.map((name, k) => {
      const left = (100 * k) / names.length;
      return `<div class="setname" style="left:${left}%">${esc(name)}</div>` +
        (k ? `<div class="divider" style="left:${left}%"></div>` : "");
    }).join("");
  }

  window.gracePanel = { HINT, summary, detail, legend, panel, setLabels };
})();
