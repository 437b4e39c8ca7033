// The dashboard page: polls /api/state once a second (DashboardState::Json) and redraws the
// charts and tables; the testbench panel appears when a frame or a manipulator is on the domain.
// The body's data-* attributes say what the page shows (state, points drawn, rows), so a
// headless browser's DOM dump can be checked.
'use strict';

const POLL_MS = 1000;
const charts = {};

// pointRadius: evaluation rounds are few and far apart, so each is drawn as a point too.
function lineChart(id, datasets, yTitle, xTitle, yMax, pointRadius = 0) {
  const scales = {
    x: {type: 'linear', title: {display: true, text: xTitle}},
    y: {title: {display: true, text: yTitle}, beginAtZero: true},
  };
  if (yMax !== undefined) scales.y.max = yMax;
  charts[id] = new Chart(document.getElementById(id), {
    type: 'line',
    data: {
      datasets: datasets.map(([label, color]) => ({
                               label,
                               data: [],
                               borderColor: color,
                               backgroundColor: color,
                               pointRadius,
                               borderWidth: 1.5,
                               spanGaps: false
                             }))
    },
    options: {
      animation: false,
      parsing: false,
      normalized: true,
      maintainAspectRatio: false,
      scales,
      plugins: {legend: {display: datasets.length > 1}}
    },
  });
}

lineChart(
    'chart-eval-steps', [['success (%)', '#2563eb']], 'success %', 'training env steps', 100, 2.5);
lineChart(
    'chart-eval-wall', [['success (%)', '#2563eb']], 'success %', 'wall time (min)', 100, 2.5);
lineChart(
    'chart-train-success', [['success (%)', '#059669']], 'success %', 'training env steps', 100);
lineChart(
    'chart-throughput', [['env steps/s', '#d97706'], ['updates/s', '#7c3aed']], 'per second',
    'wall time (min)');
lineChart('chart-replay', [['transitions', '#0891b2']], 'transitions', 'wall time (min)');
lineChart('chart-losses', [['critic', '#dc2626'], ['actor', '#4b5563']], 'loss', 'wall time (min)');
lineChart('chart-q', [['mean Q', '#9333ea']], 'Q', 'wall time (min)');

function points(xs, ys, scale = 1) {
  const out = [];
  for (let i = 0; i < xs.length && i < ys.length; i++) {
    if (xs[i] !== null && ys[i] !== null) out.push({x: xs[i], y: ys[i] * scale});
  }
  return out;
}

function setData(id, ...series) {
  const chart = charts[id];
  series.forEach((data, i) => {
    chart.data.datasets[i].data = data;
  });
  chart.update('none');
}

function cell(text, cls) {
  const td = document.createElement('td');
  td.textContent = text;
  if (cls) td.className = cls;
  return td;
}

const dash = (value, digits) => value === null || value === undefined ?
    '-' :
    (digits === undefined ? String(value) : value.toFixed(digits));

function percent(part, whole) {
  return whole > 0 ? (100 * part / whole).toFixed(1) + ' %' : '-';
}

function renderProcesses(rows) {
  const body = document.querySelector('#processes tbody');
  body.replaceChildren(...rows.map((p) => {
    const tr = document.createElement('tr');
    tr.dataset.role = p.role;
    if (p.state.startsWith('GONE')) tr.className = 'gone';
    tr.append(
        cell(p.role, 'text'), cell(p.id || '-'), cell(p.state, 'text'),
        cell(p.heartbeat_age_s === null ? '-' : p.heartbeat_age_s.toFixed(1) + ' s'),
        cell(dash(p.episodes)), cell(dash(p.env_steps_per_s, 1)), cell(dash(p.versions_behind)),
        cell(`${p.host || '?'} (${p.pid || '?'})`, 'text'));
    return tr;
  }));
}

function renderTable1(table) {
  const title = document.getElementById('table1-title');
  if (table.round === 0) {
    title.textContent = 'Table 1: no evaluation yet';
  } else {
    const of = table.round_episodes > 0 ? ` of ${table.round_episodes}` : '';
    title.textContent = `Table 1: evaluation round ${table.round}, ${table.episodes}${of} ` +
        `episodes (${table.source})`;
  }
  const body = document.querySelector('#table1 tbody');
  body.replaceChildren(...table.rows.map((r) => {
    const tr = document.createElement('tr');
    tr.dataset.branch = r.branch;
    if (r.branch === 'all') tr.className = 'all';
    tr.append(
        cell(r.branch, 'text'), cell(String(r.episodes)), cell(percent(r.success, r.episodes)),
        cell(percent(r.wrong_branch, r.episodes)), cell(percent(r.entanglement, r.episodes)),
        cell(percent(r.timeout, r.episodes)));
    return tr;
  }));
}

let shownFrame = null;
function renderTestbench(bench) {
  const panel = document.getElementById('testbench');
  panel.hidden = bench === null;
  if (bench === null) return;
  if (bench.frame_seq !== null && bench.frame_seq !== shownFrame) {
    document.getElementById('frame').src = `/api/frame.png?seq=${bench.frame_seq}`;
    shownFrame = bench.frame_seq;
  }
  const lines = [];
  if (bench.frame_seq !== null) lines.push(`frame ${bench.frame_seq}`);
  const t = bench.tracking;
  if (t) {
    lines.push(
        t.tip_valid ? `tracking: ${t.points} points, confidence ${t.confidence.toFixed(2)}` +
                (t.tip_branch ? `, tip in ${t.tip_branch}` : '') :
                                `tracking LOST: ${t.reason}`);
  }
  const m = bench.manipulator;
  if (m) {
    lines.push(
        `manipulator ${m.mode}${m.estop_latched ? ' (E-STOP latched)' : ''}` +
        `${m.operator_in_control ? ', operator in control' : ''}`);
    lines.push(
        `inserted ${m.inserted_mm.toFixed(1)} mm, rotation ${m.rotation_rad.toFixed(2)} rad`);
    lines.push(
        `speed ${m.translation_speed_mm_s.toFixed(2)} mm/s, ` +
        `${m.rotation_speed_rad_s.toFixed(2)} rad/s`);
    if (m.fault) lines.push(`FAULT: ${m.fault}`);
    if (m.reason) lines.push(`why not moving: ${m.reason}`);
  }
  document.getElementById('bench-state').textContent = lines.join('\n');
}

function render(state) {
  const m = state.metrics;
  const minutes = m.wall_s.map((s) => s / 60);
  const evals = state.evaluations;
  setData('chart-eval-steps', evals.map((e) => ({x: e.env_steps, y: 100 * e.success})));
  setData('chart-eval-wall', evals.map((e) => ({x: e.wall_s / 60, y: 100 * e.success})));
  setData('chart-train-success', points(m.env_steps, m.train_success, 100));
  setData('chart-throughput', points(minutes, m.env_steps_per_s), points(minutes, m.updates_per_s));
  setData('chart-replay', points(minutes, m.replay_transitions));
  setData('chart-losses', points(minutes, m.critic_loss), points(minutes, m.actor_loss));
  setData('chart-q', points(minutes, m.q_mean));
  renderProcesses(state.processes);
  renderTable1(state.table1);
  renderTestbench(state.testbench);

  const l = state.learner;
  const last = evals.length ?
      `, last evaluation ${(100 * evals[evals.length - 1].success).toFixed(1)} %` :
      '';
  document.getElementById('summary').textContent = l ?
      `domain ${state.domain}: ${l.env_steps} env steps, ${l.updates} updates, replay ` +
          `${l.replay_transitions}, policy v${l.policy_version}, ${l.live_actors} live actors${
              last}` :
      `domain ${state.domain}: no learner seen yet${last}` +
          (state.run_dir ? ` (history of ${state.run_dir})` : '');
  const body = document.body;
  body.dataset.state = 'live';
  body.dataset.metricsPoints = m.wall_s.length;
  body.dataset.evaluationPoints = evals.length;
  body.dataset.processes = state.processes.length;
  body.dataset.learner = l ? 'seen' : 'none';
  document.getElementById('connection').textContent = 'updated ' + new Date().toLocaleTimeString();
}

async function poll() {
  try {
    const response = await fetch('/api/state', {cache: 'no-store'});
    if (!response.ok) throw new Error(`HTTP ${response.status}`);
    render(await response.json());
  } catch (error) {
    document.body.dataset.state = 'disconnected';
    document.getElementById('connection').textContent =
        `no answer from gw-monitor serve (${error.message}); retrying`;
  }
  setTimeout(poll, POLL_MS);
}
poll();
