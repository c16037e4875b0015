// The dashboard page: follows the live episode through /api/events (one frame per report
// period), or shows a past run from the monitor's SQLite log. Every number comes from the
// monitor's JSON (libs/dashboard/json_view.cpp); charts are uPlot's.
'use strict';

const CLASSES = [
  { key: 'av', label: 'AV', color: '#1b9e77' },
  { key: 'human', label: 'human', color: '#d95f02' },
  { key: 'all', label: 'total', color: '#444444' },
];
const IDM_COLOR = '#7570b3';

const state = {
  selected: '',    // '' follows the live episode, else a stored episode id
  episodeId: null, // whose points the charts hold
  points: [],      // point_json objects of that episode, in tick order
  baseline: null,  // idm_baseline of that episode's scenario, or null
  frames: 0,
};

const $ = (id) => document.getElementById(id);
const fmt = (x, digits = 1) => (x === null || x === undefined || Number.isNaN(x) ? '–' : Number(x).toFixed(digits));

async function getJson(path) {
  const res = await fetch(path, { cache: 'no-store' });
  const body = await res.json();
  if (!res.ok) throw new Error(`${path}: ${res.status} ${body.error || ''}`);
  return body;
}

// ---- charts ---------------------------------------------------------------------------------

function makeChart(elementId, yLabel, extraSeries = []) {
  const el = $(elementId);
  const series = [{ label: 'simulated time (s)' }];
  for (const c of CLASSES) series.push({ label: c.label, stroke: c.color, width: 2, spanGaps: true });
  for (const s of extraSeries) series.push(s);
  const opts = {
    width: Math.max(el.clientWidth, 300),
    height: 240,
    scales: { x: { time: false } },
    series,
    axes: [{ label: 'simulated time (s)' }, { label: yLabel }],
    legend: { live: true },
  };
  return { el, plot: new uPlot(opts, series.map(() => []), el) };
}

const charts = {};

function setChart(chart, xs, columns) {
  chart.plot.setData([xs, ...columns]);
  // What the browser test reads: the newest time drawn and how many points each series has.
  const last = xs.length ? xs[xs.length - 1] : '';
  chart.el.dataset.latestTime = last;
  chart.el.dataset.points = xs.length;
  CLASSES.forEach((c, i) => {
    const values = columns[i].filter((v) => v !== null && v !== undefined);
    chart.el.dataset[`${c.key}Points`] = values.length;
    chart.el.dataset[`${c.key}Max`] = values.length ? Math.max(...values) : '';
  });
}

function column(key, field) {
  return state.points.map((p) => (p.classes[key] ? p.classes[key][field] : null));
}

function perVehicle(key) {
  return state.points.map((p) => {
    const c = p.classes[key];
    return c && c.whole_trips > 0 ? c.whole_trip_co2_g / c.whole_trips : null;
  });
}

// Per tick between consecutive points: differences of the cumulative counts.
function perTick(field) {
  return state.points.map((p, i) => {
    if (i === 0) return null;
    const q = state.points[i - 1];
    const ticks = p.tick - q.tick;
    return ticks > 0 ? (p[field] - q[field]) / ticks : null;
  });
}

function redraw() {
  const xs = state.points.map((p) => p.time_s);
  setChart(charts.rate, xs, CLASSES.map((c) => column(c.key, 'co2_rate_g_per_s')));
  setChart(charts.cumulative, xs, CLASSES.map((c) => column(c.key, 'co2_g')));
  const idm = state.baseline ? xs.map(() => state.baseline.co2_g_per_veh) : xs.map(() => null);
  setChart(charts.perVehicle, xs, [...CLASSES.map((c) => perVehicle(c.key)), idm]);
  const missed = perTick('commands_missed');
  const stale = perTick('commands_stale_spat');
  charts.health.plot.setData([xs, missed, stale]);
  charts.health.el.dataset.latestTime = xs.length ? xs[xs.length - 1] : '';
  $('baseline-note').textContent = state.baseline
    ? `· IDM baseline of ${state.baseline.scenario_id}: ${fmt(state.baseline.co2_g_per_veh)} g/veh (eco-eval, studied approach)`
    : '· no IDM baseline known for this scenario';
}

// ---- numbers and tables ---------------------------------------------------------------------

function showEpisode(ep, status) {
  $('episode-id').textContent = ep ? ep.episode_id : '–';
  $('scenario-id').textContent = ep ? ep.scenario_id || '–' : '–';
  $('episode-status').textContent = status || '–';
  $('sim-time').textContent = ep ? `${fmt(ep.time_s ?? ep.last_time_s)} s` : '–';
}

function showPoint(point) {
  const c = (k) => (point && point.classes[k]) || {};
  const split = (field, digits, scale = 1) =>
    `AV ${fmt(c('av')[field] / scale, digits)} · human ${fmt(c('human')[field] / scale, digits)}`;
  $('kpi-rate').textContent = fmt(c('all').co2_rate_g_per_s, 2);
  $('kpi-rate-split').textContent = split('co2_rate_g_per_s', 2);
  $('kpi-cum').textContent = fmt(c('all').co2_g / 1000, 3);
  $('kpi-cum-split').textContent = split('co2_g', 3, 1000);
  $('kpi-vehicles').textContent = fmt(c('all').vehicles_in_network, 0);
  $('kpi-vehicles-split').textContent = split('vehicles_in_network', 0);
  const n = c('all').vehicles_in_network;
  $('kpi-av-share').textContent = n > 0 ? `${fmt((100 * c('av').vehicles_in_network) / n, 1)} %` : '–';
  $('kpi-speed').textContent = fmt(c('all').mean_speed_m_s, 2);
  $('kpi-speed-split').textContent = split('mean_speed_m_s', 2);
  const first = state.points[0];
  const finished = c('all').vehicles_finished;
  if (point && first && point.time_s > first.time_s) {
    const rate = ((finished - first.classes.all.vehicles_finished) * 3600) / (point.time_s - first.time_s);
    $('kpi-throughput').textContent = `${fmt(rate, 0)} veh/h`;
  } else {
    $('kpi-throughput').textContent = '–';
  }
  $('kpi-throughput-split').textContent = `vehicles finished ${fmt(finished, 0)}` +
    (state.baseline ? ` · IDM ${fmt(state.baseline.throughput_veh_h, 0)} veh/h (studied approach)` : '');
}

function fillTable(id, rows) {
  const body = $(id).querySelector('tbody');
  body.replaceChildren(...rows.map((cells) => {
    const tr = document.createElement('tr');
    for (const cell of cells) {
      const td = document.createElement('td');
      if (typeof cell === 'object' && cell !== null) {
        td.textContent = cell.text;
        if (cell.cls) td.className = cell.cls;
      } else {
        td.textContent = cell;
      }
      tr.appendChild(td);
    }
    return tr;
  }));
}

function showApproaches(approaches) {
  fillTable('approaches', (approaches || []).map((a) => [
    a.name, a.kind, fmt(a.vehicles_in_network, 0), fmt(a.vehicles_finished, 0),
    fmt(a.co2_rate_g_per_s, 2), fmt(a.co2_g, 1), fmt(a.mean_speed_m_s, 2)]));
}

function showHealth(frame) {
  fillTable('services', (frame.services || []).map((s) => [
    s.name,
    { text: s.up ? 'up' : 'down', cls: s.up ? 'up' : 'down' },
    s.last_seen_s === null ? (s.topic ? 'never' : 'now') : `${fmt(s.last_seen_s, 1)} s ago`,
    fmt(s.samples, 0), s.topic || '(this monitor)']));
  const l = frame.lockstep || {};
  $('policy').textContent = l.policy ? `${l.policy} v${l.policy_version}` : '–';
  $('lockstep').textContent = l.episode_id
    ? `Tick ${l.tick}: ${l.commands_applied} commands applied, ${l.commands_missed} missed (each fell back to ` +
      `the simulator's fallback controller), ${l.commands_stale_spat} on stale SPaT; last ` +
      `${fmt(l.missed_per_tick, 2)} missed and ${fmt(l.stale_spat_per_tick, 2)} stale per tick.`
    : 'No clock from the simulator yet.';
}

// ---- live and past runs ---------------------------------------------------------------------

async function loadEpisode(id) {
  const [episode, series] = await Promise.all([
    getJson(`api/episodes/${encodeURIComponent(id)}`),
    getJson(`api/episodes/${encodeURIComponent(id)}/series`),
  ]);
  state.episodeId = id;
  state.points = series.points;
  state.baseline = episode.idm_baseline;
  redraw();
  return episode;
}

async function onFrame(frame) {
  state.frames += 1;
  document.body.dataset.frames = state.frames;
  showHealth(frame);
  if (state.selected !== '' || !frame.episode) {
    if (!frame.episode && state.selected === '') showEpisode(null, 'waiting for an episode');
    return;
  }
  const ep = frame.episode;
  if (ep.episode_id !== state.episodeId) {
    await loadEpisode(ep.episode_id).catch(() => { state.episodeId = ep.episode_id; state.points = []; });
    refreshRuns();
  }
  state.baseline = frame.idm_baseline;
  const last = state.points[state.points.length - 1];
  if (frame.point && (!last || frame.point.tick > last.tick)) {
    state.points.push(frame.point);
    redraw();
  }
  showEpisode(ep, ep.open ? 'running' : 'ended');
  showPoint(frame.point);
  showApproaches(frame.approaches);
}

async function showPast(id) {
  const episode = await loadEpisode(id);
  showEpisode(episode, episode.status);
  showPoint(state.points[state.points.length - 1]);
  showApproaches(episode.approaches);
}

async function refreshRuns() {
  const { episodes } = await getJson('api/episodes?limit=50');
  const select = $('run-select');
  const keep = select.value;
  const options = [new Option('live: the running episode', '')];
  for (const e of episodes) {
    options.push(new Option(`${e.episode_id} (${e.status}, ${fmt(e.last_time_s, 0)} s, ${fmt(e.co2_g / 1000, 2)} kg)`, e.episode_id));
  }
  select.replaceChildren(...options);
  select.value = keep;
}

function connect() {
  const badge = $('connection');
  const events = new EventSource('api/events');
  events.addEventListener('frame', (e) => {
    badge.textContent = state.selected === '' ? 'live' : 'past run';
    badge.className = `badge ${state.selected === '' ? 'live' : 'past'}`;
    onFrame(JSON.parse(e.data));
  });
  // EventSource reconnects by itself; say so meanwhile. Frames sent while it was away are in
  // the database: forgetting the episode makes the next frame reload its whole series.
  events.onerror = () => {
    badge.textContent = 'reconnecting…';
    badge.className = 'badge down';
    if (state.selected === '') state.episodeId = null;
  };
}

function start() {
  charts.rate = makeChart('chart-rate', 'g/s');
  charts.cumulative = makeChart('chart-cumulative', 'g');
  charts.perVehicle = makeChart('chart-per-vehicle', 'g/vehicle',
    [{ label: 'IDM baseline', stroke: IDM_COLOR, width: 2, dash: [8, 4], spanGaps: true }]);
  const health = $('chart-health');
  charts.health = {
    el: health,
    plot: new uPlot({
      width: Math.max(health.clientWidth, 300), height: 240, scales: { x: { time: false } },
      series: [{ label: 'simulated time (s)' },
        { label: 'fell back / tick', stroke: '#c0392b', width: 2, spanGaps: true },
        { label: 'stale SPaT / tick', stroke: '#2980b9', width: 2, spanGaps: true }],
      axes: [{ label: 'simulated time (s)' }, { label: 'per tick' }],
    }, [[], [], []], health),
  };
  $('run-select').addEventListener('change', (e) => {
    state.selected = e.target.value;
    state.episodeId = null;
    if (state.selected !== '') showPast(state.selected);
  });
  refreshRuns();
  connect();
}

start();
