// report.html's script (issue 30): sortable tables, the per-scenario comparison of two rows and the
// charts, drawn by the Chart.js vendored at build time. Everything it shows comes from #mdp-data.
(function () {
  'use strict';
  const data = JSON.parse(document.getElementById('mdp-data').textContent);
  const report = (window.mdpReport = { data: data, charts: {} });
  const hasCharts = typeof window.Chart === 'function';
  const colours = ['#d9480f', '#1c7ed6', '#2b8a3e', '#862e9c', '#e67700', '#0b7285', '#c2255c', '#5c940d'];

  // --- sortable tables: a click on a heading sorts by that column (again: the other way) -----
  function cellValue(tr, col) {
    const td = tr.cells[col];
    const v = td ? td.getAttribute('data-v') : null;
    if (v === null) return td ? td.textContent.trim() : '';
    return v === '' ? NaN : parseFloat(v);
  }
  function order(a, b, dir) {
    if (typeof a === 'number' && typeof b === 'number') {
      if (isNaN(a) || isNaN(b)) return isNaN(a) - isNaN(b);  // unknown last, either way
      return dir * (a - b);
    }
    return dir * String(a).localeCompare(String(b));
  }
  function markGroups(table) {
    let previous = null;
    for (const r of table.tBodies[0].rows) {
      r.classList.toggle('first-of-kind', table.dataset.grouped === 'true' && previous !== null && r.dataset.group !== previous);
      previous = r.dataset.group;
    }
  }
  function sortTable(table, col, dir) {
    const body = table.tBodies[0];
    const rows = Array.from(body.rows);
    const grouped = table.dataset.grouped === 'true';
    rows.sort(function (x, y) {
      if (grouped && x.dataset.group !== y.dataset.group) return +x.dataset.group - +y.dataset.group;
      const c = col < 0 ? 0 : order(cellValue(x, col), cellValue(y, col), dir);
      return c !== 0 ? c : +x.dataset.order - +y.dataset.order;
    });
    for (const r of rows) body.appendChild(r);
    Array.from(table.tHead.rows[0].cells).forEach(function (th, i) {
      th.setAttribute('aria-sort', i === col ? (dir > 0 ? 'ascending' : 'descending') : 'none');
    });
    table.dataset.sortCol = col;
    table.dataset.sortDir = dir;
    markGroups(table);
  }
  for (const table of document.querySelectorAll('table.sortable')) {
    Array.from(table.tBodies[0].rows).forEach(function (r, i) { r.dataset.order = i; });
    table.dataset.sortCol = -1;
    table.dataset.sortDir = 1;
    Array.from(table.tHead.rows[0].cells).forEach(function (th, i) {
      th.title = 'sort by this column';
      th.addEventListener('click', function () {
        const first = th.dataset.type === 'text' ? 1 : -1;  // numbers: largest first
        sortTable(table, i, +table.dataset.sortCol === i ? -table.dataset.sortDir : first);
      });
    });
    markGroups(table);
  }
  const groupBox = document.getElementById('group-by-kind');
  if (groupBox) {
    groupBox.addEventListener('change', function () {
      const t = document.getElementById('results-table');
      t.dataset.grouped = groupBox.checked ? 'true' : 'false';
      sortTable(t, +t.dataset.sortCol, +t.dataset.sortDir);
    });
  }

  function chart(id, config) {
    if (!hasCharts) return null;
    if (report.charts[id]) report.charts[id].destroy();
    config.options = Object.assign({ animation: false, responsive: true, maintainAspectRatio: false }, config.options);
    report.charts[id] = new window.Chart(document.getElementById(id), config);
    return report.charts[id];
  }
  function el(tag, text, attrs) {
    const e = document.createElement(tag);
    if (text !== undefined) e.textContent = text;
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    return e;
  }
  function fmt(v) { return Number.isFinite(v) ? Number(v.toPrecision(5)).toString() : '—'; }

  // --- compare: two rows' per-scenario differences, sorted or against a start variable -------
  function perScenario() {
    const pickA = document.getElementById('pick-a');
    if (!pickA) return;
    const pickB = document.getElementById('pick-b');
    const pickF = document.getElementById('pick-figure');
    const pickX = document.getElementById('pick-x');
    const rows = data.rows;
    function update() {
      const a = +pickA.value, b = +pickB.value, f = pickF.value, x = pickX.value;
      const va = data.scenario_values[f][a], vb = data.scenario_values[f][b];
      const items = va.map(function (v, i) {
        return { i: i, a: v, b: vb[i], d: v - vb[i], x: x === '' ? i : data.starts.values[x][i] };
      });
      if (x === '') items.sort(function (p, q) { return q.d - p.d || p.i - q.i; });
      else items.sort(function (p, q) { return p.x - q.x || p.i - q.i; });
      let above = 0, below = 0, sum = 0;
      for (const it of items) { above += it.d > 0; below += it.d < 0; sum += it.d; }
      const nameA = rows[a].name, nameB = rows[b].name;
      document.getElementById('diff-summary').textContent =
        f + ' of ' + nameA + ' minus ' + nameB + ': mean ' + fmt(sum / items.length) + '; above 0 on ' + above +
        ', below on ' + below + ', equal on ' + (items.length - above - below) + ' of ' + items.length + ' test scenarios' +
        (f === data.rank_by ? ' (the objective: higher is better).' : '.');
      const head = document.querySelector('#diff-table thead tr');
      head.replaceChildren(el('th', 'scenario'), el('th', x === '' ? 'rank' : data.starts.names[x]),
        el('th', nameA), el('th', nameB), el('th', 'difference'));
      const body = document.querySelector('#diff-table tbody');
      body.replaceChildren.apply(body, items.map(function (it, k) {
        const tr = el('tr');
        for (const v of [it.i, x === '' ? k + 1 : it.x, it.a, it.b, it.d]) tr.appendChild(el('td', fmt(v)));
        return tr;
      }));
      for (const tr of document.querySelectorAll('#results-table tbody tr')) {
        tr.classList.toggle('pick-a', +tr.dataset.row === a);
        tr.classList.toggle('pick-b', +tr.dataset.row === b);
      }
      const points = items.map(function (it, k) { return { x: x === '' ? k + 1 : it.x, y: it.d, scenario: it.i }; });
      chart('diff-chart', {
        type: x === '' ? 'bar' : 'scatter',
        data: { datasets: [{ label: nameA + ' − ' + nameB, data: points,
          backgroundColor: points.map(function (p) { return p.y >= 0 ? colours[0] : colours[1]; }) }] },
        options: { parsing: true, scales: {
          x: { type: 'linear', title: { display: true, text: x === '' ? 'test scenarios, largest difference first' : data.starts.names[x] } },
          y: { title: { display: true, text: 'difference of ' + f } } },
          plugins: { tooltip: { callbacks: { label: function (c) { return 'scenario ' + c.raw.scenario + ': ' + fmt(c.raw.y); } } } } }
      });
    }
    for (const s of [pickA, pickB, pickF, pickX]) s.addEventListener('change', update);
    let next = 'a';  // a click on a results row picks it, A and B in turn
    for (const tr of document.querySelectorAll('#results-table tbody tr')) {
      tr.cells[0].addEventListener('click', function () {
        (next === 'a' ? pickA : pickB).value = tr.dataset.row;
        next = next === 'a' ? 'b' : 'a';
        update();
      });
    }
    update();
  }

  // --- sweep: a figure over the grid, one line per value of the other axes --------------------
  function sweepChart() {
    const pick = document.getElementById('sweep-figure');
    if (!pick || !data.axes.length) return;
    function update() {
      const f = pick.value, axis = data.axes[0].key;
      const lines = {};
      for (const p of data.points) {
        const rest = data.axes.slice(1).map(function (a) { return a.key + '=' + p.setting[a.key]; }).join(', ') || f;
        (lines[rest] = lines[rest] || []).push({ x: +p.setting[axis], y: p[f], ci: p[f + '_ci95'] });
      }
      const sets = Object.keys(lines).map(function (k, i) {
        return { label: k, data: lines[k].sort(function (p, q) { return p.x - q.x; }), borderColor: colours[i % 8],
          backgroundColor: colours[i % 8], showLine: true };
      });
      chart('sweep-chart', { type: 'scatter', data: { datasets: sets }, options: { scales: {
        x: { type: data.axes[0].log ? 'logarithmic' : 'linear', title: { display: true, text: axis } },
        y: { title: { display: true, text: f } } } } });
    }
    pick.addEventListener('change', update);
    update();
  }

  // --- tune: the search's rungs, each setting's score against its training episodes -----------
  function tuneChart() {
    if (!data.trials || !data.trials.length || !document.getElementById('tune-chart')) return;
    const bySetting = {};
    for (const t of data.trials) if (t.score !== null) (bySetting[t.setting] = bySetting[t.setting] || []).push({ x: t.episodes, y: t.score });
    const sets = Object.keys(bySetting).map(function (s) {
      const best = +s === data.best;
      return { label: 'setting ' + s + (best ? ' (chosen)' : ''), data: bySetting[s], showLine: true,
        borderColor: best ? colours[0] : '#9aa5b1', backgroundColor: best ? colours[0] : '#9aa5b1', borderWidth: best ? 3 : 1 };
    });
    chart('tune-chart', { type: 'scatter', data: { datasets: sets }, options: { plugins: { legend: { display: false } },
      scales: { x: { type: 'logarithmic', title: { display: true, text: 'training episodes (rung)' } },
        y: { title: { display: true, text: data.score_figure || 'score' } } } } });
  }

  // --- fit: the best cost after each evaluation ------------------------------------------------
  function fitChart() {
    const h = data.cost_history;
    if (!h || !h.length || !document.getElementById('fit-cost-chart')) return;
    const positive = h.every(function (c) { return c > 0; });
    chart('fit-cost-chart', { type: 'line', data: { labels: h.map(function (c, i) { return i + 1; }),
      datasets: [{ label: 'best cost', data: h, borderColor: colours[0], pointRadius: 0, borderWidth: 2 }] },
      options: { animation: false, plugins: { legend: { display: false } }, scales: {
        x: { title: { display: true, text: 'evaluation' }, ticks: { maxTicksLimit: 12 } },
        y: { type: positive ? 'logarithmic' : 'linear', title: { display: true, text: 'best cost so far' } } } } });
  }

  perScenario();
  sweepChart();
  tuneChart();
  fitChart();
  document.body.dataset.readyMs = String(performance.now());  // (for tests/report/report_pages.py measure)
  document.body.dataset.ready = 'true';
})();
