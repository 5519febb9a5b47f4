// The HTML report's interactive 3D view: the robot's collision meshes (embedded once per link as
// base64 float32/uint32 arrays), the obstacles, and link poses per frame, animated by three.js
// (inlined from the npm package when available).
#include <clearstep/reports/html_report.h>

#include "html_sections.h"
#include "text_format.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace clearstep {

namespace {

bool readable(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return f.good();
}

}  // namespace

std::string findThreeJs(const std::string& explicit_path) {
  if (!explicit_path.empty()) return explicit_path;
  if (const char* env = std::getenv("CLEARSTEP_THREE_JS"); env && *env) return env;
  const std::vector<std::string> dirs = {
      std::string(CLEARSTEP_REPORTS_SOURCE_DIR) + "/third_party/node_modules/three/build/",
      std::string(CLEARSTEP_REPORTS_REPO_DIR) + "/node_modules/three/build/"};
  for (const std::string& d : dirs)
    for (const char* file : {"three.cjs", "three.min.js"})
      if (readable(d + file)) return d + file;
  if (readable(CLEARSTEP_REPORTS_INSTALLED_THREE)) return CLEARSTEP_REPORTS_INSTALLED_THREE;
  return {};
}

namespace reports_detail {

namespace {

using nlohmann::json;

void appendFloat(std::string& bytes, float v) {
  std::uint32_t u = 0;
  std::memcpy(&u, &v, sizeof u);
  for (int k = 0; k < 4; ++k) bytes += static_cast<char>((u >> (8 * k)) & 0xFFu);  // little-endian
}

void appendUint(std::string& bytes, std::uint32_t u) {
  for (int k = 0; k < 4; ++k) bytes += static_cast<char>((u >> (8 * k)) & 0xFFu);
}

std::string b64(const std::string& bytes) {
  return base64(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
}

bool isCollision(CheckKind k) {
  return k == CheckKind::Obstacle || k == CheckKind::SelfCollision || k == CheckKind::Floor;
}

/** The REVISION constant of a three.js build ("170"), or "?". */
std::string threeRevision(const std::string& three) {
  const std::string head = three.substr(0, 4000);
  for (const char* key : {"REVISION = '", "REVISION=\""}) {
    const std::size_t at = head.find(key);
    if (at == std::string::npos) continue;
    const std::size_t from = at + std::strlen(key);
    std::size_t to = from;
    while (to < head.size() && std::isdigit(static_cast<unsigned char>(head[to]))) ++to;
    if (to > from) return head.substr(from, to - from);
  }
  return "?";
}

/** A link's collision meshes merged, in the link frame. */
TriangleMesh transformedLinkMesh(const Link& l) {
  TriangleMesh merged;
  for (const LinkGeometry& g : l.collision) append(merged, transformed(*g.mesh, g.X_LG));
  return merged;
}

std::string notice(const std::string& text) {
  return "<p class=\"notice\" id=\"view3d-msg\">" + escapeXml(text) + "</p>";
}

const char* const kViewerJs = R"JS(
(function () {
  'use strict';
  var root = document.getElementById('view3d');
  var msg = document.getElementById('view3d-msg');
  function status(s, text) {
    document.body.setAttribute('data-view3d', s);
    if (text) msg.textContent = text;
  }
  if (typeof THREE === 'undefined') {
    status('no-three', '3D view unavailable: three.js did not load.');
    return;
  }
  var data;
  try {
    data = JSON.parse(document.getElementById('scene3d-data').textContent);
  } catch (e) {
    status('error', '3D view unavailable: its data could not be read (' + e.message + ').');
    return;
  }
  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    status('no-webgl', '3D view unavailable: this browser could not start WebGL (' +
           (e && e.message ? e.message : e) + ').');
    return;
  }
  var W = Math.max(320, Math.min(root.clientWidth || 900, 1100)), H = 520;
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(W, H);
  renderer.setClearColor(0xf2f4f7);
  root.appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  var hemi = new THREE.HemisphereLight(0xffffff, 0x556677, 1.6);
  hemi.position.set(0, 0, 1);
  scene.add(hemi);
  var sun = new THREE.DirectionalLight(0xffffff, 2.0);
  sun.position.set(1.5, -2.0, 3.0);
  scene.add(sun);
  function bytes(s64) {
    var s = atob(s64), u = new Uint8Array(s.length);
    for (var i = 0; i < s.length; ++i) u[i] = s.charCodeAt(i);
    return u.buffer;
  }
  var colours = { worst: 0xc81e1e, violation: 0xf0a0a0, undecided: 0xff7f0e, closest: 0xf2b01e,
                  none: 0xb9c2cc };
  var meshes = data.links.map(function (l) {
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(bytes(l.positions)), 3));
    g.setIndex(new THREE.BufferAttribute(new Uint32Array(bytes(l.indices)), 1));
    g = g.toNonIndexed();
    g.computeVertexNormals();
    var m = new THREE.Mesh(g, new THREE.MeshLambertMaterial({ color: colours[l.highlight] || colours.none }));
    m.name = l.name;
    scene.add(m);
    return m;
  });
  data.obstacles.forEach(function (o) {
    var m = new THREE.Mesh(new THREE.BoxGeometry(o.size[0], o.size[1], o.size[2]),
                           new THREE.MeshLambertMaterial({ color: 0xcc3333, transparent: true, opacity: 0.6 }));
    m.position.set(o.center[0], o.center[1], o.center[2]);
    scene.add(m);
  });
  var grid = new THREE.GridHelper(4, 40, 0x888888, 0xd0d4d8);
  grid.rotation.x = Math.PI / 2;
  grid.position.set(data.target[0], 0, 0);
  scene.add(grid);
  var poses = new Float32Array(bytes(data.poses));
  var L = data.links.length, T = data.t.length;
  var slider = document.getElementById('view3d-slider');
  var label = document.getElementById('view3d-time');
  var play = document.getElementById('view3d-play');
  slider.max = String(T - 1);
  function phaseAt(t) {
    for (var i = data.support.length - 1; i >= 0; --i)
      if (t >= data.support[i].t0) return data.support[i];
    return data.support.length ? data.support[0] : null;
  }
  var frame = 0;
  function setFrame(k) {
    frame = Math.max(0, Math.min(T - 1, k));
    for (var i = 0; i < L; ++i) {
      var o = (frame * L + i) * 7;
      meshes[i].position.set(poses[o], poses[o + 1], poses[o + 2]);
      meshes[i].quaternion.set(poses[o + 3], poses[o + 4], poses[o + 5], poses[o + 6]);
    }
    var t = data.t[frame], p = phaseAt(t);
    label.textContent = 't = ' + t.toFixed(3) + ' s' + (p ? ', ' + p.phase + ' (' + p.support + ')' : '') +
                        (frame === data.start ? ' \u2014 ' + data.focus : '');
    slider.value = String(frame);
    root.setAttribute('data-frame', String(frame));
    render();
  }
  var camera = new THREE.PerspectiveCamera(35, W / H, 0.01, 50);
  camera.up.set(0, 0, 1);
  var target = new THREE.Vector3(data.target[0], data.target[1], data.target[2]);
  var az = -1.15, el = 0.28;
  var dist = Math.max(0.5, 1.15 * data.radius / Math.sin(camera.fov * Math.PI / 360));
  function render() {
    camera.position.set(target.x + dist * Math.cos(el) * Math.cos(az),
                        target.y + dist * Math.cos(el) * Math.sin(az),
                        target.z + dist * Math.sin(el));
    camera.lookAt(target);
    renderer.render(scene, camera);
  }
  var drag = null;
  renderer.domElement.addEventListener('pointerdown', function (e) { drag = [e.clientX, e.clientY]; });
  window.addEventListener('pointerup', function () { drag = null; });
  window.addEventListener('pointermove', function (e) {
    if (!drag) return;
    az -= (e.clientX - drag[0]) * 0.01;
    el = Math.max(-1.4, Math.min(1.4, el + (e.clientY - drag[1]) * 0.01));
    drag = [e.clientX, e.clientY];
    render();
  });
  renderer.domElement.addEventListener('wheel', function (e) {
    e.preventDefault();
    dist = Math.max(0.3, Math.min(10, dist * Math.exp(e.deltaY * 0.001)));
    render();
  }, { passive: false });
  slider.addEventListener('input', function () { setFrame(parseInt(slider.value, 10)); });
  var timer = null;
  play.addEventListener('click', function () {
    if (timer) { clearInterval(timer); timer = null; play.textContent = 'Play'; return; }
    play.textContent = 'Pause';
    var t0 = performance.now(), f0 = frame >= T - 1 ? 0 : frame;
    timer = setInterval(function () {
      var t = data.t[f0] + (performance.now() - t0) / 1000, k = f0;
      while (k + 1 < T && data.t[k + 1] <= t) ++k;
      setFrame(k);
      if (k >= T - 1) { clearInterval(timer); timer = null; play.textContent = 'Play'; }
    }, 30);
  });
  document.getElementById('view3d-focus').addEventListener('click', function () { setFrame(data.start); });
  setFrame(data.start);
  status('ok');
}());
)JS";

}  // namespace

std::string scene3dSection(const ReportInput& in, const PlanSampler& sampler,
                           std::string* three_js_used) {
  if (three_js_used) three_js_used->clear();
  if (!in.options.embed_3d)
    return notice("3D view disabled when this report was written (ReportOptions::embed_3d).");
  const std::string path = findThreeJs(in.options.three_js_path);
  std::string three;
  if (!path.empty()) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    if (f.good() || f.eof()) three = s.str();
  }
  if (three.empty())
    return notice(
        "3D view unavailable: three.js was not found when this report was written" +
        (path.empty() ? std::string() : " (" + path + " is not readable)") +
        ". Install it with .ci/install-deps (npm package three into reports/third_party), or "
        "set CLEARSTEP_THREE_JS to a three.cjs / three.min.js file. The rest of the report "
        "does not need it.");

  const RobotModel& model = in.model;
  const VerificationReport& r = in.report;
  // Highlights: links in collision violations, then undecided cases, else the closest pair.
  std::map<std::string, std::string> highlight;
  for (const Violation& v : r.undecided)
    if (isCollision(v.kind)) highlight[v.a] = highlight[v.b] = "undecided";
  for (const Violation& v : r.violations)
    if (isCollision(v.kind)) highlight[v.a] = highlight[v.b] = "violation";
  if (r.worst_violation && isCollision(r.worst_violation->kind))
    highlight[r.worst_violation->a] = highlight[r.worst_violation->b] = "worst";
  const FocusInstant focus = focusInstant(r);
  if (highlight.empty()) {
    const FocusInstant closest = worstClearance(r, false);
    if (closest.valid) highlight[closest.a] = highlight[closest.b] = "closest";
  }
  json data;
  data["links"] = json::array();
  std::vector<int> shown;
  for (std::size_t li = 0; li < model.links().size(); ++li) {
    const Link& l = model.links()[li];
    if (l.collision.empty()) continue;
    const TriangleMesh merged = transformedLinkMesh(l);
    std::string pos, idx;
    for (const Eigen::Vector3d& v : merged.vertices)
      for (int k = 0; k < 3; ++k) appendFloat(pos, static_cast<float>(v[k]));
    for (const auto& t : merged.triangles)
      for (int k = 0; k < 3; ++k)
        appendUint(idx, static_cast<std::uint32_t>(t[static_cast<std::size_t>(k)]));
    const auto h = highlight.find(l.name);
    data["links"].push_back({{"name", l.name},
                             {"positions", b64(pos)},
                             {"indices", b64(idx)},
                             {"highlight", h == highlight.end() ? "none" : h->second}});
    shown.push_back(static_cast<int>(li));
  }
  data["obstacles"] = json::array();
  for (const SceneBox& b : in.scene.obstacles)
    data["obstacles"].push_back({{"name", b.name},
                                 {"center", {b.p_WC.x(), b.p_WC.y(), b.p_WC.z()}},
                                 {"size", {b.size.x(), b.size.y(), b.size.z()}}});
  const Plan& plan = in.plan;
  std::vector<double> times =
      sampleTimes(plan.startTime(), plan.endTime(), in.options.animation_period_s,
                  kMaxAnimationFrames, "reportToHtml");
  const double period = times.size() > 1 ? times[1] - times[0] : 0;
  bool focus_inserted = false;
  // The focus instant is a frame of its own, so that the view starts exactly there.
  if (focus.valid && focus.t > plan.startTime() && focus.t < plan.endTime()) {
    const auto at = std::lower_bound(times.begin(), times.end(), focus.t);
    if (at == times.end() || *at != focus.t) {
      times.insert(at, focus.t);
      focus_inserted = true;
    }
  }
  std::string poses;
  poses.reserve(times.size() * shown.size() * 28);
  std::size_t start = 0;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double radius = 1;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::vector<Eigen::Isometry3d> X_WL = sampler.poses(times[k]);
    for (int li : shown) {
      const Eigen::Isometry3d& X = X_WL[static_cast<std::size_t>(li)];
      const Eigen::Quaterniond q(X.linear());
      for (int c = 0; c < 3; ++c) appendFloat(poses, static_cast<float>(X.translation()[c]));
      appendFloat(poses, static_cast<float>(q.x()));
      appendFloat(poses, static_cast<float>(q.y()));
      appendFloat(poses, static_cast<float>(q.z()));
      appendFloat(poses, static_cast<float>(q.w()));
    }
    if (focus.valid && std::abs(times[k] - focus.t) < std::abs(times[start] - focus.t)) start = k;
  }
  // Camera: aimed at the middle of the robot's links and the obstacles at the start frame, far
  // enough to see them all.
  {
    const std::vector<Eigen::Isometry3d> X_WL = sampler.poses(times[start]);
    Eigen::AlignedBox3d box;
    for (int li : shown)
      box.extend(boundingBox(transformedLinkMesh(model.links()[static_cast<std::size_t>(li)]),
                             X_WL[static_cast<std::size_t>(li)]));
    for (const SceneBox& b : in.scene.obstacles) {
      box.extend(b.p_WC - 0.5 * Eigen::Vector3d(b.size.x(), std::min(b.size.y(), 0.6), b.size.z()));
      box.extend(b.p_WC + 0.5 * Eigen::Vector3d(b.size.x(), std::min(b.size.y(), 0.6), b.size.z()));
    }
    if (box.isEmpty()) box.extend(X_WL[static_cast<std::size_t>(model.rootLink())].translation());
    target = box.center();
    radius = std::max(0.2, 0.5 * box.diagonal().norm());
  }
  data["t"] = times;
  data["poses"] = b64(poses);
  data["start"] = start;
  data["focus"] = focus.valid ? focus.what : std::string("start of the plan");
  data["target"] = {target.x(), target.y(), target.z()};
  data["radius"] = radius;
  data["support"] = json::array();
  for (const SupportInterval& s : plan.support())
    data["support"].push_back({{"t0", s.t_begin},
                               {"t1", s.t_end},
                               {"phase", s.phase},
                               {"support", supportLabel(s.support)}});
  if (three_js_used) *three_js_used = path;

  std::string html;
  html += "<div id=\"view3d\" class=\"view3d\"></div>\n";
  html +=
      "<div class=\"view3d-controls\"><button type=\"button\" id=\"view3d-play\">Play</button> "
      "<button type=\"button\" id=\"view3d-focus\">Worst instant</button> "
      "<input type=\"range\" id=\"view3d-slider\" min=\"0\" max=\"" +
      std::to_string(times.size() - 1) + "\" step=\"1\" value=\"" + std::to_string(start) +
      "\"> <span id=\"view3d-time\"></span></div>\n";
  html += "<p class=\"note\" id=\"view3d-msg\">Collision meshes of " +
          std::to_string(shown.size()) + " links, " + std::to_string(times.size()) +
          " frames (every " + formatFixed(period * 1000, 1) + " ms" +
          (focus_inserted ? " and the focus instant" : "") +
          ", FK of plan.state). Drag to turn, wheel to zoom. Red: the worst violation's links; "
          "pink: links in other collision violations; orange: undecided; amber: the closest "
          "pair when there is no violation. "
          "Three.js r" +
          escapeXml(threeRevision(three)) + " (MIT licence) is inlined.</p>\n";
  html += "<script type=\"application/json\" id=\"scene3d-data\">" + jsonForScript(data.dump()) +
          "</script>\n";
  // three.cjs (CommonJS) and three.min.js (UMD) both fill `exports` when it is defined.
  html +=
      "<script>\nvar THREE = (function () { var exports = {}; var module = { exports: exports "
      "};\n" +
      jsForScript(three) +
      "\n;return (module.exports && Object.keys(module.exports).length) ? module.exports : "
      "exports; })();\n</script>\n";
  html += "<script>" + jsForScript(kViewerJs) + "</script>\n";
  return html;
}

}  // namespace reports_detail

}  // namespace clearstep
