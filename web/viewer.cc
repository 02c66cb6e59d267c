#include "web/viewer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "web/assets.h"
#include "web/page.h"

namespace exvis::web {
namespace {

using nlohmann::json;

std::string base64(const void* data, size_t bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* in = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((bytes + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes; i += 3) {
    const uint32_t v = (uint32_t{in[i]} << 16) | (uint32_t{in[i + 1]} << 8) | in[i + 2];
    for (int s : {18, 12, 6, 0}) out += kAlphabet[(v >> s) & 63];
  }
  if (i < bytes) {
    uint32_t v = uint32_t{in[i]} << 16;
    if (i + 1 < bytes) v |= uint32_t{in[i + 1]} << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// Float32 values, row-major, as base64 (the page decodes them into a Float32Array).
template <typename Matrix>
std::string float32_base64(const Matrix& m) {
  std::vector<float> values;
  values.reserve(static_cast<size_t>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) values.push_back(static_cast<float>(m(r, c)));
  }
  return base64(values.data(), values.size() * sizeof(float));
}

std::vector<double> to_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// The tracks' frames, stacked, are stored as a shared PCA basis and per-track coefficients: a
// page plays a 3,000-vertex face from a few MB instead of tens. Components are kept until 99.999 %
// of the variance (at most kMaxComponents); the largest reconstruction error is put in the page.
constexpr int kMaxComponents = 64;

Status check(const ViewerInput& in) {
  if (in.tracks.empty() || in.tracks.size() > 4) {
    return invalid_input("viewer: expected 1-4 tracks, got " + std::to_string(in.tracks.size()));
  }
  if (!(in.frame_rate > 0.0) || !std::isfinite(in.frame_rate)) {
    return invalid_input("viewer: frame rate must be positive, got " + std::to_string(in.frame_rate));
  }
  const Eigen::Index dims = in.tracks[0].frames != nullptr ? in.tracks[0].frames->cols() : 0;
  for (const ViewerTrack& t : in.tracks) {
    if (t.frames == nullptr || t.frames->rows() == 0) {
      return invalid_input("viewer: track '" + t.label + "' has no frames");
    }
    if (t.frames->cols() != dims || dims % 3 != 0 || dims == 0) {
      return invalid_input("viewer: track '" + t.label + "' has " + std::to_string(t.frames->cols()) +
                           " values a frame; expected " + std::to_string(dims) +
                           " (3 per point, the same for every track)");
    }
    if (t.frames->rows() > in.max_frames) {
      return invalid_input("viewer: track '" + t.label + "' has " + std::to_string(t.frames->rows()) +
                           " frames; the page plays at most " + std::to_string(in.max_frames));
    }
    if (!t.frames->allFinite()) {
      return invalid_input("viewer: track '" + t.label + "' has NaN or infinite values");
    }
    if (!t.role.empty() && t.role != "neutral" && t.role != "expressive" && t.role != "transformed") {
      return invalid_input("viewer: track '" + t.label + "' has role '" + t.role +
                           "'; expected neutral, expressive, transformed or none");
    }
  }
  if (in.topology != nullptr && !in.topology->empty()) {
    const int points = static_cast<int>(dims / 3);
    if (in.topology->triangles.minCoeff() < 0 || in.topology->triangles.maxCoeff() >= points) {
      return invalid_input("viewer: triangles index points outside the " + std::to_string(points) +
                           " points of a frame");
    }
  }
  return {};
}

StatusOr<json> track_data(const ViewerInput& in) {
  Eigen::Index total = 0;
  for (const ViewerTrack& t : in.tracks) total += t.frames->rows();
  const Eigen::Index dims = in.tracks[0].frames->cols();
  Frames stacked(total, dims);
  Eigen::Index row = 0;
  for (const ViewerTrack& t : in.tracks) {
    stacked.middleRows(row, t.frames->rows()) = *t.frames;
    row += t.frames->rows();
  }
  json data;
  data["points"] = dims / 3;
  const bool still = (stacked.rowwise() - stacked.row(0)).cwiseAbs().maxCoeff() == 0.0f;
  Eigen::MatrixXd b;  // the coefficients of every frame; none for a still face
  if (still) {  // one frame, or one face that does not move: no basis, just the face
    data["mean"] = float32_base64(stacked.row(0));
    data["components"] = 0;
    data["basis"] = "";
    data["max_error"] = 0.0;
  } else {
    // Every component with variance up to 99.999 % of it (never one without: synthesized or
    // still takes span few dimensions), then at most kMaxComponents.
    shape::PcaOptions pca;
    pca.components = 0;
    pca.variance_fraction = 1.0 - 1e-5;
    StatusOr<shape::ShapeModel> fitted = shape::fit_shape_model(stacked, pca);
    if (!fitted.ok()) return fitted.status().with_context("viewer");
    shape::ShapeModel model = *std::move(fitted);
    const int k = std::max(1, std::min(model.size(), kMaxComponents));
    model.components.conservativeResize(k, Eigen::NoChange);
    model.explained_variance.conservativeResize(k);
    b = model.project(stacked);
    const Frames back = model.reconstruct(b);
    data["mean"] = float32_base64(model.mean.transpose());
    data["components"] = k;
    data["basis"] = float32_base64(model.components);
    data["max_error"] = static_cast<double>((back - stacked).cwiseAbs().maxCoeff());
  }
  row = 0;
  for (const ViewerTrack& t : in.tracks) {
    const Eigen::Index n = t.frames->rows();
    data["tracks"].push_back({{"label", t.label},
                              {"frames", n},
                              {"coefficients", still ? "" : float32_base64(b.middleRows(row, n))}});
    row += n;
  }
  if (in.topology != nullptr && !in.topology->empty()) {
    std::vector<uint32_t> indices(in.topology->triangles.data(),
                                  in.topology->triangles.data() + in.topology->triangles.size());
    data["triangles"] = base64(indices.data(), indices.size() * sizeof(uint32_t));
  } else {
    data["triangles"] = nullptr;
  }
  return data;
}

// Figs. 1 and 2 from the expression model: signatures, and the ICs of the tracks with a role.
json figure_data(const ViewerInput& in) {
  const expression::ExpressionModel& m = *in.model;
  json fig;
  fig["expression"] = m.expression;
  fig["components"] = m.components();
  fig["energy"] = {{"neutral", to_vector(m.neutral.energy)},
                   {"expressive", to_vector(m.expressive.energy)}};
  fig["amplitude"] = {{"neutral", to_vector(m.neutral.amplitude)},
                      {"expressive", to_vector(m.expressive.amplitude)}};
  fig["flips"] = m.flips;
  json trajectories = json::array();
  for (const ViewerTrack& t : in.tracks) {
    if (t.role.empty()) continue;
    const Frames& frames = t.model_frames != nullptr ? *t.model_frames : *t.frames;
    if (frames.cols() != m.shape.dims()) {
      fig["note"] = "IC trajectories need frames in the model's space (" +
                    std::to_string(m.shape.dims()) + " values a frame; the tracks have " +
                    std::to_string(frames.cols()) + ")";
      trajectories = json::array();
      break;
    }
    const Eigen::MatrixXd s = m.sources(m.shape.project(frames));
    json columns = json::array();
    for (Eigen::Index j = 0; j < s.cols(); ++j) {
      columns.push_back(std::vector<double>(s.col(j).data(), s.col(j).data() + s.rows()));
    }
    trajectories.push_back({{"label", t.label}, {"role", t.role}, {"sources", columns}});
  }
  fig["trajectories"] = trajectories;
  // The component that moves most between neutral and expressive is shown first.
  Eigen::Index first = 0;
  (m.expressive.amplitude - m.neutral.amplitude).cwiseAbs().maxCoeff(&first);
  fig["first_component"] = first;
  return fig;
}

constexpr const char* kCss = R"CSS(
body { font: 14px/1.4 system-ui, sans-serif; margin: 0; background: #f4f4f2; color: #222; }
header { padding: 10px 16px; background: #20242a; color: #eee; }
header h1 { font-size: 17px; margin: 0; }
header p { margin: 2px 0 0; color: #aab; font-size: 12px; }
#views { display: flex; gap: 8px; padding: 8px 16px; }
.view { flex: 1; background: #fff; border: 1px solid #ccc; border-radius: 4px; min-width: 0; }
.view h2 { font-size: 13px; margin: 0; padding: 4px 8px; border-bottom: 1px solid #ddd; }
.view canvas { display: block; width: 100%; height: 360px; }
#controls { display: flex; align-items: center; gap: 12px; padding: 4px 16px; }
#frame { flex: 1; }
#figures { display: flex; flex-wrap: wrap; gap: 8px; padding: 8px 16px 16px; }
.figure { background: #fff; border: 1px solid #ccc; border-radius: 4px; padding: 8px;
          flex: 1 1 420px; min-width: 0; }
.figure h3 { font-size: 13px; margin: 0 0 6px; }
.figure .chart { position: relative; height: 240px; }
.note { color: #777; font-size: 12px; }
)CSS";

constexpr const char* kScript = R"JS(
'use strict';
const D = window.EXVIS_DATA;
function floats(b64) {
  if (!b64) return new Float32Array(0);
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Float32Array(bytes.buffer);
}
function uints(b64) {
  const f = floats(b64);
  return new Uint32Array(f.buffer);
}
const mean = floats(D.mesh.mean);
const basis = floats(D.mesh.basis);
const K = D.mesh.components;
const N = D.mesh.points * 3;
const tracks = D.mesh.tracks.map((t) => ({ label: t.label, frames: t.frames,
                                           coefficients: floats(t.coefficients) }));
const frameCount = Math.max(...tracks.map((t) => t.frames));
const slider = document.getElementById('frame');
const timeLabel = document.getElementById('time');
const playButton = document.getElementById('play');
const speedSelect = document.getElementById('speed');
slider.max = String(frameCount - 1);

// Positions of track t at frame f (shorter tracks hold their last frame), in display axes.
function positions(t, f, out) {
  const track = tracks[t];
  const row = Math.min(f, track.frames - 1);
  out.set(mean);
  for (let j = 0; j < K; ++j) {
    const c = track.coefficients[row * K + j];
    if (c === 0) continue;
    const b = j * N;
    for (let i = 0; i < N; ++i) out[i] += c * basis[b + i];
  }
  if (D.camera_coordinates) {  // y down, z away from the viewer: turn to y up, z towards
    for (let i = 0; i < N; i += 3) { out[i + 1] = -out[i + 1]; out[i + 2] = -out[i + 2]; }
  }
}

function drawCharts() {
  const F = D.figures;
  if (!F) return;
  const labels = F.energy.neutral.map((_, j) => 'IC ' + (j + 1));
  const bars = (id, what, key) => new Chart(document.getElementById(id), {
    type: 'bar',
    data: { labels, datasets: [
      { label: 'neutral', data: F[key].neutral, backgroundColor: '#7a8ca8' },
      { label: F.expression, data: F[key].expressive, backgroundColor: '#d9824b' }] },
    options: { animation: false, maintainAspectRatio: false,
               plugins: { title: { display: true, text: what } } },
  });
  bars('fig1-energy', 'energy per frame (eq. 5 / T)', 'energy');
  bars('fig1-amplitude', 'amplitude per frame (eq. 6 / T)', 'amplitude');
  const select = document.getElementById('ic-select');
  if (!F.trajectories.length) {
    document.getElementById('fig2-note').textContent =
        F.note || 'no neutral, expressive or transformed track to plot';
    return;
  }
  for (let j = 0; j < F.components; ++j) {
    const o = document.createElement('option');
    o.value = String(j);
    o.textContent = 'IC ' + (j + 1) + (F.flips[j] ? ' (sign flips)' : '');
    select.appendChild(o);
  }
  select.value = String(F.first_component);
  const colours = { neutral: '#7a8ca8', expressive: '#d9824b', transformed: '#3d9a5b' };
  const dataFor = (j) => F.trajectories.map((t) => ({
    label: t.label, data: t.sources[j].map((y, i) => ({ x: i / D.frame_rate, y })),
    borderColor: colours[t.role], backgroundColor: colours[t.role], pointRadius: 0,
    borderWidth: 1.5 }));
  const chart = new Chart(document.getElementById('fig2'), {
    type: 'line',
    data: { datasets: dataFor(F.first_component) },
    options: { animation: false, maintainAspectRatio: false, parsing: true,
               scales: { x: { type: 'linear', title: { display: true, text: 's' } } },
               plugins: { title: { display: true, text: 'independent component over time' } } },
  });
  select.addEventListener('change', () => {
    chart.data.datasets = dataFor(Number(select.value));
    chart.update();
  });
}

window.exvisThree.then((THREE) => {
  const views = [];
  const box = new THREE.Box3();
  const scratch = new Float32Array(N);
  for (let t = 0; t < tracks.length; ++t) {
    positions(t, 0, scratch);
    for (let i = 0; i < N; i += 3) box.expandByPoint(new THREE.Vector3(scratch[i], scratch[i + 1], scratch[i + 2]));
  }
  const centre = box.getCenter(new THREE.Vector3());
  const size = box.getSize(new THREE.Vector3()).length() || 1;
  const triangles = D.mesh.triangles ? uints(D.mesh.triangles) : null;
  for (let t = 0; t < tracks.length; ++t) {
    const canvas = document.getElementById('view' + t);
    const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(1);
    renderer.setClearColor(0xffffff);
    const scene = new THREE.Scene();
    const camera = new THREE.PerspectiveCamera(30, 1, size / 100, size * 100);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x556677, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(0.4, 0.6, 1.0);
    scene.add(sun);
    const geometry = new THREE.BufferGeometry();
    const position = new THREE.BufferAttribute(new Float32Array(N), 3);
    position.setUsage(THREE.DynamicDrawUsage);
    geometry.setAttribute('position', position);
    let object;
    if (triangles) {
      geometry.setIndex(new THREE.BufferAttribute(triangles, 1));
      object = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial(
          { color: 0xe0b49a, roughness: 0.7, metalness: 0.0, side: THREE.DoubleSide }));
    } else if (D.mesh.points === 68) {
      // The 68 iBUG landmarks: drawn as points joined along the face's contours.
      const runs = [[0, 16, false], [17, 21, false], [22, 26, false], [27, 30, false],
                    [31, 35, false], [36, 41, true], [42, 47, true], [48, 59, true], [60, 67, true]];
      const pairs = [];
      for (const [a, b, closed] of runs) {
        for (let i = a; i < b; ++i) pairs.push(i, i + 1);
        if (closed) pairs.push(b, a);
      }
      geometry.setIndex(pairs);
      object = new THREE.Group();
      object.add(new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: 0x6a7fa8 })));
      object.add(new THREE.Points(geometry, new THREE.PointsMaterial({ color: 0x2a4d8f, size: size / 45 })));
    } else {
      object = new THREE.Points(geometry, new THREE.PointsMaterial(
          { color: 0x2a4d8f, size: size / 45 }));
    }
    object.position.sub(centre);
    const pivot = new THREE.Group();
    pivot.add(object);
    scene.add(pivot);
    camera.position.set(0, 0, size * 1.9);
    camera.lookAt(0, 0, 0);
    views.push({ canvas, renderer, scene, camera, geometry, position, pivot });
  }
  // Drag on any view turns every face the same way.
  let yaw = 0, pitch = 0, drag = null;
  for (const v of views) {
    v.canvas.addEventListener('pointerdown', (e) => { drag = [e.clientX, e.clientY, yaw, pitch]; });
  }
  window.addEventListener('pointerup', () => { drag = null; });
  window.addEventListener('pointermove', (e) => {
    if (!drag) return;
    yaw = drag[2] + (e.clientX - drag[0]) * 0.01;
    pitch = Math.max(-1.2, Math.min(1.2, drag[3] + (e.clientY - drag[1]) * 0.01));
    draw();
  });

  let frame = 0;
  function draw() {
    for (let t = 0; t < views.length; ++t) {
      const v = views[t];
      const w = v.canvas.clientWidth || 300, h = v.canvas.clientHeight || 300;
      if (v.canvas.width !== w || v.canvas.height !== h) {
        v.renderer.setSize(w, h, false);
        v.camera.aspect = w / h;
        v.camera.updateProjectionMatrix();
      }
      positions(t, frame, v.position.array);
      v.position.needsUpdate = true;
      if (triangles) v.geometry.computeVertexNormals();
      v.geometry.computeBoundingSphere();
      v.pivot.rotation.set(pitch, yaw, 0);
      v.renderer.render(v.scene, v.camera);
    }
    slider.value = String(frame);
    timeLabel.textContent = (frame / D.frame_rate).toFixed(2) + ' s / frame ' + frame +
        ' (of ' + frameCount + ')';
  }
  slider.addEventListener('input', () => { frame = Number(slider.value); draw(); });
  let playing = false, start = 0, startFrame = 0;
  function tick(now) {
    if (!playing) return;
    const speed = Number(speedSelect.value);
    frame = Math.floor(startFrame + (now - start) / 1000 * D.frame_rate * speed) % frameCount;
    draw();
    requestAnimationFrame(tick);
  }
  playButton.addEventListener('click', () => {
    playing = !playing;
    playButton.textContent = playing ? 'pause' : 'play';
    if (playing) { start = performance.now(); startFrame = frame; requestAnimationFrame(tick); }
  });
  speedSelect.addEventListener('change', () => { start = performance.now(); startFrame = frame; });
  window.addEventListener('resize', draw);
  drawCharts();
  draw();
  window.EXVIS_READY = true;
}).catch((e) => { console.error('exvis viewer: ' + e); });
)JS";

}  // namespace

Status write_viewer_page(const std::filesystem::path& file, const ViewerInput& input) {
  if (Status s = check(input); !s.ok()) return s.with_context(file.string());
  StatusOr<json> mesh = track_data(input);
  if (!mesh.ok()) return mesh.status().with_context(file.string());
  json data;
  data["title"] = input.title;
  data["frame_rate"] = input.frame_rate;
  data["camera_coordinates"] = input.camera_coordinates;
  data["mesh"] = *std::move(mesh);
  if (input.model != nullptr) data["figures"] = figure_data(input);

  std::string body = "<header><h1>" + escape_html(input.title) +
                     "</h1><p>exvis viewer: the takes play in sync; drag a face to turn the view. "
                     "Stored in " + std::to_string(data["mesh"]["components"].get<int>()) +
                     " shape components (largest position error " +
                     std::to_string(data["mesh"]["max_error"].get<double>()) +
                     " units)</p></header>\n<div id=\"views\">\n";
  for (size_t t = 0; t < input.tracks.size(); ++t) {
    body += "<div class=\"view\"><h2>" + escape_html(input.tracks[t].label) +
            "</h2><canvas id=\"view" + std::to_string(t) + "\"></canvas></div>\n";
  }
  body +=
      "</div>\n<div id=\"controls\"><button id=\"play\">play</button>"
      "<input id=\"frame\" type=\"range\" min=\"0\" max=\"0\" value=\"0\" step=\"1\" "
      "aria-label=\"frame\"><span id=\"time\"></span><label>speed <select id=\"speed\">"
      "<option value=\"0.25\">0.25x</option><option value=\"0.5\">0.5x</option>"
      "<option value=\"1\" selected>1x</option><option value=\"2\">2x</option></select></label>"
      "</div>\n";
  if (input.model != nullptr) {
    body +=
        "<div id=\"figures\">\n"
        "<div class=\"figure\"><h3>Fig. 1: energy of each independent component, neutral and "
        "expressive training takes</h3><div class=\"chart\"><canvas id=\"fig1-energy\"></canvas>"
        "</div></div>\n"
        "<div class=\"figure\"><h3>Fig. 1: amplitude of each independent component</h3>"
        "<div class=\"chart\"><canvas id=\"fig1-amplitude\"></canvas></div></div>\n"
        "<div class=\"figure\" style=\"flex-basis: 100%\"><h3>Fig. 2: IC trajectories "
        "<select id=\"ic-select\"></select></h3><div class=\"chart\"><canvas id=\"fig2\">"
        "</canvas></div><p class=\"note\" id=\"fig2-note\"></p></div>\n</div>\n";
  }
  Page page;
  page.title = input.title.empty() ? "exvis viewer" : input.title;
  page.css = kCss;
  page.body_html = body;
  page.libraries = {"three"};
  if (input.model != nullptr) page.libraries.push_back("chart");
  page.data_json = data.dump();
  page.script = kScript;
  return write_page(file, page);
}

}  // namespace exvis::web
