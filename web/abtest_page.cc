// The forced-choice test page.
#include "web/abtest_page.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "web/assets.h"
#include "web/page.h"

namespace exvis::web {
namespace {

// FNV-1a over the UTF-8 bytes, then MurmurHash3's finaliser: the page's hash32() in JavaScript.
uint32_t hash32(const std::string& text) {
  uint32_t h = 2166136261u;
  for (unsigned char c : text) {
    h ^= c;
    h *= 16777619u;
  }
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}

constexpr const char* kCss = R"CSS(
body { font-family: system-ui, sans-serif; margin: 1.5em; color: #222; }
.hidden { display: none; }
.faces { display: flex; gap: 2em; margin: 1em 0; }
.face { width: 420px; height: 420px; position: relative; border: 1px solid #ddd; }
button { font-size: 1.05em; padding: 0.5em 1.2em; margin-right: 1em; }
p.note { color: #555; max-width: 60em; }
)CSS";

constexpr const char* kBody = R"HTML(
<h1 id="title"></h1>
<div id="intro">
  <p class="note">Each of the following pairs shows the same sentence twice, side by side, without
  sound. One of the two is a real recording of the expression, the other was made by a computer
  from a neutral recording. Watch both as often as you like and say which one is the real
  recording. There are no right answers to look up: go by your impression.</p>
  <p><label>Your name or viewer number: <input id="viewer" type="text" value="viewer 1"></label></p>
  <button id="start">Start</button>
</div>
<div id="trial" class="hidden">
  <h2 id="progress"></h2>
  <div class="faces">
    <div class="face"><canvas id="left"></canvas></div>
    <div class="face"><canvas id="right"></canvas></div>
  </div>
  <button id="choose-left">Left is real</button><button id="choose-right">Right is real</button>
</div>
<div id="done" class="hidden">
  <h2>Thank you</h2>
  <p class="note">Download your answers and send the file to the person running the test.</p>
  <button id="download">Download answers</button>
</div>
)HTML";

constexpr const char* kScript = R"JS(
'use strict';
const data = window.EXVIS_DATA;
Chart.defaults.animation = false;
function hash32(text) {
  let h = 2166136261;
  for (const b of new TextEncoder().encode(text)) { h ^= b; h = Math.imul(h, 16777619); }
  h ^= h >>> 16; h = Math.imul(h, 0x85ebca6b); h ^= h >>> 13; h = Math.imul(h, 0xc2b2ae35); h ^= h >>> 16;
  return h >>> 0;
}
function realSide(viewer, pair) { return hash32(data.seed + ':' + viewer + ':' + pair) & 1 ? 'left' : 'right'; }
function shuffled(n, viewer) {
  let s = hash32(data.seed + ':' + viewer + ':order');
  const rand = () => {  // mulberry32
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  const order = Array.from({ length: n }, (_, i) => i);
  for (let i = n - 1; i > 0; --i) {
    const j = Math.floor(rand() * (i + 1));
    [order[i], order[j]] = [order[j], order[i]];
  }
  return order;
}
function faceChart(canvas) {
  return new Chart(canvas, {
    type: 'scatter',
    data: { datasets: [{ data: [], backgroundColor: '#555', pointRadius: data.points > 200 ? 1.2 : 3 }] },
    options: { maintainAspectRatio: false, plugins: { legend: { display: false }, tooltip: { enabled: false } },
               scales: { x: { ticks: { display: false }, grid: { display: false } },
                         y: { reverse: data.y_down, ticks: { display: false }, grid: { display: false } } } },
  });
}
const state = { viewer: '', order: [], at: 0, trials: [], shownAt: 0 };
let charts = null;
let playing = null;
function frameOf(take, t) {
  const f = Math.min(t, take.length - 1);
  return take[f];
}
function setRange(chart, r) {
  chart.options.scales.x.min = r.x0; chart.options.scales.x.max = r.x1;
  chart.options.scales.y.min = r.y0; chart.options.scales.y.max = r.y1;
}
function draw(chart, flat) {
  const pts = chart.data.datasets[0].data;
  pts.length = flat.length / 2;
  for (let i = 0; i < pts.length; ++i) pts[i] = { x: flat[2 * i], y: flat[2 * i + 1] };
  chart.update('none');
}
function showTrial() {
  const index = state.order[state.at];
  const pair = data.pairs[index];
  const side = realSide(state.viewer, index);
  const left = side === 'left' ? pair.real : pair.transformed;
  const right = side === 'left' ? pair.transformed : pair.real;
  document.getElementById('progress').textContent = 'Pair ' + (state.at + 1) + ' of ' + data.pairs.length;
  for (const c of [charts.left, charts.right]) setRange(c, pair.range);
  const frames = Math.max(left.length, right.length);
  const start = performance.now();
  const step = () => {
    const t = Math.floor((performance.now() - start) / 1000 * data.frame_rate) % (frames + 15);
    draw(charts.left, frameOf(left, t));
    draw(charts.right, frameOf(right, t));
    playing = requestAnimationFrame(step);
  };
  if (playing !== null) cancelAnimationFrame(playing);
  draw(charts.left, left[0]);
  draw(charts.right, right[0]);
  playing = requestAnimationFrame(step);
  state.shownAt = performance.now();
}
function begin(viewer) {
  state.viewer = viewer;
  state.order = shuffled(data.pairs.length, viewer);
  document.getElementById('intro').classList.add('hidden');
  document.getElementById('trial').classList.remove('hidden');
  if (!charts) charts = { left: faceChart(document.getElementById('left')), right: faceChart(document.getElementById('right')) };
  showTrial();
}
function answer(choice) {
  const index = state.order[state.at];
  const real = realSide(state.viewer, index);
  state.trials.push({ order: state.at, pair: index, name: data.pairs[index].name, real_side: real, choice,
                      correct: choice === real, seconds: (performance.now() - state.shownAt) / 1000 });
  state.at += 1;
  if (state.at < data.pairs.length) { showTrial(); return; }
  if (playing !== null) cancelAnimationFrame(playing);
  playing = null;
  document.getElementById('trial').classList.add('hidden');
  document.getElementById('done').classList.remove('hidden');
  window.EXVIS_DONE = true;
}
function answers() {
  return { exvis_abtest: 1, title: data.title, expression: data.expression, seed: data.seed,
           viewer: state.viewer, finished: new Date().toISOString(), trials: state.trials };
}
function download() {
  const blob = new Blob([JSON.stringify(answers(), null, 1) + '\n'], { type: 'application/json' });
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = 'answers-' + state.viewer.replace(/[^A-Za-z0-9_-]+/g, '_') + '.json';
  document.body.appendChild(a);
  a.click();
  a.remove();
}
document.getElementById('title').textContent = data.title;
document.getElementById('start').addEventListener('click', () => {
  const name = document.getElementById('viewer').value.trim();
  begin(name || 'anonymous');
});
document.getElementById('choose-left').addEventListener('click', () => answer('left'));
document.getElementById('choose-right').addEventListener('click', () => answer('right'));
document.getElementById('download').addEventListener('click', download);
window.exvisAnswers = answers;
const hashViewer = new URLSearchParams(location.hash.slice(1)).get('viewer');
if (hashViewer) begin(hashViewer);
window.EXVIS_READY = true;
)JS";

double rounded(double v) { return std::round(v * 1000.0) / 1000.0; }

}  // namespace

std::string real_side(uint64_t seed, const std::string& viewer, int pair) {
  return (hash32(std::to_string(seed) + ":" + viewer + ":" + std::to_string(pair)) & 1u) ? "left" : "right";
}

Status write_abtest_page(const std::filesystem::path& file, const AbTestInput& input) {
  const std::string where = file.string() + ": ";
  if (input.pairs.empty()) return invalid_input(where + "a forced-choice test needs at least one pair");
  const Eigen::Index width = input.pairs.front().real ? input.pairs.front().real->cols() : 0;
  nlohmann::json pairs = nlohmann::json::array();
  int points_drawn = 0;
  for (size_t i = 0; i < input.pairs.size(); ++i) {
    const AbTestPair& p = input.pairs[i];
    const std::string what = where + "pair " + std::to_string(i) + " '" + p.name + "': ";
    if (!p.real || !p.transformed) return invalid_input(what + "a take is missing");
    for (const Frames* f : {p.real, p.transformed}) {
      if (f->rows() == 0 || f->cols() == 0 || f->cols() % 3 != 0) return invalid_input(what + "a take is empty or not T x 3n");
      if (f->cols() != width) {
        return invalid_input(what + "takes of " + std::to_string(f->cols()) + " values a frame, expected " +
                             std::to_string(width));
      }
      if (f->rows() > input.max_frames) {
        return invalid_input(what + std::to_string(f->rows()) + " frames, more than the page's limit of " +
                             std::to_string(input.max_frames));
      }
      if (!f->allFinite()) return invalid_input(what + "a take has non-finite coordinates");
    }
    const int points = static_cast<int>(width / 3);
    const int stride = std::max(1, (points + input.max_points - 1) / std::max(1, input.max_points));
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
    auto take_json = [&](const Frames& f) {
      nlohmann::json frames = nlohmann::json::array();
      for (Eigen::Index t = 0; t < f.rows(); ++t) {
        nlohmann::json flat = nlohmann::json::array();
        for (int q = 0; q < points; q += stride) {
          const double x = f(t, 3 * q), y = f(t, 3 * q + 1);
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
          flat.push_back(rounded(x));
          flat.push_back(rounded(y));
        }
        frames.push_back(std::move(flat));
      }
      return frames;
    };
    nlohmann::json pj = {{"name", p.name}, {"real", take_json(*p.real)}, {"transformed", take_json(*p.transformed)}};
    // One square view for both takes of the pair, so neither is drawn bigger.
    const double half = 0.55 * std::max(x1 - x0, y1 - y0), cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    pj["range"] = {{"x0", cx - half}, {"x1", cx + half}, {"y0", cy - half}, {"y1", cy + half}};
    pairs.push_back(std::move(pj));
    points_drawn = (points + stride - 1) / stride;
  }
  nlohmann::json data = {{"title", input.title},         {"expression", input.expression},
                         {"seed", std::to_string(input.seed)}, {"frame_rate", input.frame_rate},
                         {"y_down", input.y_down},       {"points", points_drawn},
                         {"pairs", std::move(pairs)}};
  Page page;
  page.title = input.title;
  page.css = kCss;
  page.body_html = kBody;
  page.libraries = {"chart"};
  page.data_json = data.dump();
  page.script = kScript;
  return write_page(file, page);
}

}  // namespace exvis::web
