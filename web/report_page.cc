// The evaluation report page.
#include "web/report_page.h"

#include <nlohmann/json.hpp>

#include "web/assets.h"
#include "web/page.h"

namespace exvis::web {
namespace {

constexpr const char* kCss = R"CSS(
body { font-family: system-ui, sans-serif; margin: 1.5em; color: #222; max-width: 1500px; }
h1 { font-size: 1.5em; } h2 { margin-top: 1.6em; border-bottom: 1px solid #ccc; } h3 { font-size: 1.05em; }
p.note { color: #555; font-size: 0.9em; max-width: 70em; }
table.summary { border-collapse: collapse; font-size: 0.85em; margin: 0.8em 0; }
table.summary th, table.summary td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: right; }
table.summary th { background: #f2f2f2; } table.summary td.name { text-align: left; }
.row { display: flex; flex-wrap: wrap; gap: 1em; }
.chart { width: 440px; height: 260px; position: relative; }
.face { width: 300px; height: 300px; position: relative; }
)CSS";

constexpr const char* kScript = R"JS(
'use strict';
const data = window.EXVIS_DATA;
const colours = { neutral: '#1f77b4', expressive: '#d62728', transformed: '#2ca02c' };
Chart.defaults.animation = false;
Chart.defaults.font.size = 11;
function el(tag, attrs, parent) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === 'text') e.textContent = v; else e.setAttribute(k, v);
  }
  if (parent) parent.appendChild(e);
  return e;
}
function fmt(v, d) { return v === null || v === undefined ? '-' : Number(v).toFixed(d === undefined ? 2 : d); }
function pfmt(p) { return p < 0.001 ? Number(p).toExponential(1) : Number(p).toFixed(3); }
function chartBox(parent, cls, id) {
  const box = el('div', { class: cls }, parent);
  return el('canvas', { id: id }, box);
}
function summaryTable(parent) {
  const table = el('table', { class: 'summary', id: 'summary' }, parent);
  const head = ['expression', 'mode', 'W1 ratio', 'in-range (neutral)', 'energy err (neutral)', 'mouth r',
                'corner r', 'vertex RMSE (neutral)', 'closures kept', 'real vs transformed: accuracy (p two-sided)',
                'forced choice (p one-sided)', 'transformed labelled expressive'];
  const tr = el('tr', {}, el('thead', {}, table));
  for (const h of head) el('th', { text: h }, tr);
  const body = el('tbody', {}, table);
  for (const e of data.expressions) {
    for (const m of e.summary) {
      const row = el('tr', {}, body);
      const cells = [e.expression, m.mode, fmt(m.w1_ratio), fmt(m.in_range) + ' (' + fmt(m.in_range_neutral) + ')',
        fmt(m.energy_error) + ' (' + fmt(m.energy_error_neutral) + ')', fmt(m.mouth_r), fmt(m.lip_corner_r),
        fmt(m.vertex_rmse) + ' (' + fmt(m.vertex_rmse_neutral) + ')',
        m.closures > 0 ? m.closures_kept + '/' + m.closures : '-',
        m.real_vs_transformed.correct + '/' + m.real_vs_transformed.trials + ' (' + pfmt(m.real_vs_transformed.p_two_sided) + ')',
        m.forced_choice.correct + '/' + m.forced_choice.trials + ' (' + pfmt(m.forced_choice.p_one_sided) + ')',
        m.labelled_expressive + '/' + e.pairs];
      cells.forEach((c, i) => el('td', { text: String(c), class: i < 2 ? 'name' : '' }, row));
    }
  }
}
function bars(canvas, title, labels, neutral, expressive) {
  return new Chart(canvas, {
    type: 'bar',
    data: { labels, datasets: [
      { label: 'neutral', data: neutral, backgroundColor: colours.neutral },
      { label: 'expressive', data: expressive, backgroundColor: colours.expressive }] },
    options: { maintainAspectRatio: false, plugins: { title: { display: true, text: title } },
               scales: { x: { title: { display: true, text: 'independent component' } } } },
  });
}
function trajectories(canvas, fig, j) {
  const n = fig.ic_neutral[j].length;
  const t = Array.from({ length: n }, (_, i) => (i / fig.frame_rate).toFixed(2));
  const line = (label, values) => ({ label, data: values, borderColor: colours[label.split(' ').pop()],
                                     pointRadius: 0, borderWidth: 1.5 });
  return new Chart(canvas, {
    type: 'line',
    data: { labels: t, datasets: [line('neutral', fig.ic_neutral[j]), line('real expressive', fig.ic_expressive[j]),
                                  line('transformed', fig.ic_transformed[j])] },
    options: { maintainAspectRatio: false,
               plugins: { title: { display: true, text: 'IC ' + (j + 1) } },
               scales: { x: { title: { display: true, text: 'time (s)' }, ticks: { maxTicksLimit: 8 } } } },
  });
}
function face(canvas, title, points, colour, range, yDown) {
  return new Chart(canvas, {
    type: 'scatter',
    data: { datasets: [{ label: title, data: points.map((p) => ({ x: p[0], y: p[1] })),
                         backgroundColor: colour, pointRadius: points.length > 200 ? 1 : 2.5 }] },
    options: { maintainAspectRatio: false, plugins: { legend: { display: false },
               title: { display: true, text: title } },
               scales: { x: { min: range.x0, max: range.x1, ticks: { display: false } },
                         y: { min: range.y0, max: range.y1, reverse: yDown, ticks: { display: false } } } },
  });
}
function faceRange(views) {
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  for (const v of views) for (const p of v) {
    x0 = Math.min(x0, p[0]); x1 = Math.max(x1, p[0]); y0 = Math.min(y0, p[1]); y1 = Math.max(y1, p[1]);
  }
  const half = 0.55 * Math.max(x1 - x0, y1 - y0), cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  return { x0: cx - half, x1: cx + half, y0: cy - half, y1: cy + half };
}
function main() {
  const root = document.getElementById('report');
  el('p', { class: 'note', text: 'Corpus: ' + data.corpus + '. ' + data.protocol + '. Tests: ' + data.tests + '.' }, root);
  el('h2', { text: 'Summary' }, root);
  summaryTable(root);
  el('p', { class: 'note', text: 'W1 ratio: sum over components of the 1-D Wasserstein distance to the held-out ' +
    'expressive take, divided by the same for the untransformed neutral (1 = no change). In-range: share of frames ' +
    'inside the expressive 5-95 % range. Mouth r / corner r: correlation of the mouth opening / lip-corner distance ' +
    'with the neutral. Classifiers: logistic regression on per-utterance IC statistics, leave-one-pair-out.' }, root);
  const nve = data.expressions.map((e) => e.expression + ' ' + e.neutral_vs_expressive.correct + '/' +
    e.neutral_vs_expressive.trials + ' (p one-sided ' + pfmt(e.neutral_vs_expressive.p_one_sided) + ')');
  el('p', { class: 'note', id: 'neutral-vs-expressive',
            text: 'Neutral-vs-expressive classifier on held-out real takes: ' + nve.join('; ') }, root);
  let id = 0;
  for (const e of data.expressions) {
    const fig = e.figures;
    el('h2', { text: e.expression + ' (' + e.pairs + ' pairs)' }, root);
    el('h3', { text: 'Fig. 1: energy and amplitude of each independent component (model on all pairs)' }, root);
    let row = el('div', { class: 'row' }, root);
    const labels = fig.signatures.neutral_energy.map((_, i) => String(i + 1));
    bars(chartBox(row, 'chart', 'fig1-energy-' + id), 'energy (mean |s|)', labels,
         fig.signatures.neutral_energy, fig.signatures.expressive_energy);
    bars(chartBox(row, 'chart', 'fig1-amplitude-' + id), 'amplitude (mean s)', labels,
         fig.signatures.neutral_amplitude, fig.signatures.expressive_amplitude);
    el('h3', { text: 'Fig. 2: IC trajectories of held-out ' + fig.pair + ', mode ' + fig.mode }, root);
    row = el('div', { class: 'row' }, root);
    for (let j = 0; j < Math.min(4, fig.ic_neutral.length); ++j) {
      trajectories(chartBox(row, 'chart', 'fig2-' + id + '-' + j), fig, j);
    }
    el('h3', { text: 'Fig. 3: frames of ' + fig.pair + ': real expressive, transformed (' + fig.mode + '), neutral' }, root);
    fig.frames.forEach((frame, f) => {
      row = el('div', { class: 'row' }, root);
      const views = [fig.front_expressive[f], fig.front_transformed[f], fig.front_neutral[f]];
      const range = faceRange(views);
      const t = (frame / fig.frame_rate).toFixed(2) + ' s';
      face(chartBox(row, 'face', 'fig3-' + id + '-' + f + '-real'), 'real expressive, ' + t, views[0], colours.expressive, range, fig.y_down);
      face(chartBox(row, 'face', 'fig3-' + id + '-' + f + '-transformed'), 'transformed, ' + t, views[1], colours.transformed, range, fig.y_down);
      face(chartBox(row, 'face', 'fig3-' + id + '-' + f + '-neutral'), 'neutral, ' + t, views[2], colours.neutral, range, fig.y_down);
    });
    ++id;
  }
  window.EXVIS_READY = true;
}
main();
)JS";

}  // namespace

Status write_report_page(const std::filesystem::path& file, const std::string& title,
                         const nlohmann::json& report_json) {
  const nlohmann::json& j = report_json;
  if (!j.is_object() || !j.contains("expressions") || !j["expressions"].is_array() ||
      j["expressions"].empty()) {
    return invalid_input(file.string() + ": the report has no expressions");
  }
  Page page;
  page.title = title;
  page.css = kCss;
  page.body_html = "<h1>" + escape_html(title) + "</h1>\n<div id=\"report\"></div>";
  page.libraries = {"chart"};
  page.data_json = j.dump();
  page.script = kScript;
  return write_page(file, page);
}

}  // namespace exvis::web
