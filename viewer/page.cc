#include "viewer/page.h"

#include <cstddef>
#include <set>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"

namespace dvr::viewer {

namespace assets {
// Generated at build time (viewer/embed_assets.cmake), or viewer/no_assets.cc: the bundled script
// and the style sheet, each as parts that are joined (string literals of at most 60000 bytes).
extern const bool kAvailable;
extern const char* const kScript[];
extern const std::size_t kScriptParts;
extern const char* const kStyle[];
extern const std::size_t kStyleParts;
}  // namespace assets

namespace {

std::string joined(const char* const* parts, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += parts[i];
  return s;
}

using nlohmann::json;

// Checks the keys the page reads; throws InputError "source: key: ..." at the first problem.
class Checker {
 public:
  explicit Checker(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw core::InputError({source_, 0, 0, key}, message);
  }
  const json& get(const json& parent, const std::string& path, const std::string& key) const {
    const std::string full = path.empty() ? key : path + "." + key;
    if (!parent.is_object() || !parent.contains(key)) {
      fail(full, "missing (a trajectory written by an older dvr? write it again with dvr plan --trajectory)");
    }
    return parent.at(key);
  }
  const json& array(const json& parent, const std::string& path, const std::string& key) const {
    const json& a = get(parent, path, key);
    if (!a.is_array()) fail(path.empty() ? key : path + "." + key, core::expected_got("an array", a.type_name()));
    return a;
  }
  double number(const json& parent, const std::string& path, const std::string& key) const {
    const json& v = get(parent, path, key);
    if (!v.is_number()) fail(path.empty() ? key : path + "." + key, core::expected_got("a number", v.type_name()));
    return v.get<double>();
  }
  void numbers(const json& a, const std::string& key, std::size_t n) const {
    if (!a.is_array() || a.size() != n) fail(key, core::expected_got(std::to_string(n) + " numbers", a.dump()));
    for (const json& v : a) {
      if (!v.is_number()) fail(key, core::expected_got(std::to_string(n) + " numbers", a.dump()));
    }
  }
  void posed_shape(const json& item, const std::string& path) const {
    const json& shape = get(item, path, "shape");
    const json& type = get(shape, path + ".shape", "type");
    static const std::set<std::string> kTypes = {"box", "cylinder", "sphere", "capsule", "prism"};
    if (!type.is_string() || !kTypes.count(type.get<std::string>())) {
      fail(path + ".shape.type", core::expected_got("box, cylinder, sphere, capsule or prism", type.dump()));
    }
    const json& pose = get(item, path, "pose");
    numbers(get(pose, path + ".pose", "xyz"), path + ".pose.xyz", 3);
    numbers(get(pose, path + ".pose", "quat"), path + ".pose.quat", 4);
  }

 private:
  std::string source_;
};

void check_trajectory(const json& t, const Checker& c) {
  if (!(c.number(t, "", "tau") > 0)) c.fail("tau", "expected a positive number of seconds per slice");
  if (!(c.number(t, "", "steps_per_phase") >= 1)) c.fail("steps_per_phase", "expected at least 1");
  const json& bodies = c.array(t, "", "bodies");
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const std::string path = "bodies[" + std::to_string(b) + "]";
    if (!c.get(bodies[b], path, "frame").is_string()) c.fail(path + ".frame", "expected a frame name");
    if (!c.get(bodies[b], path, "kind").is_string()) c.fail(path + ".kind", "expected robot, object or static");
    const json& shapes = c.array(bodies[b], path, "shapes");
    for (std::size_t s = 0; s < shapes.size(); ++s) c.posed_shape(shapes[s], path + ".shapes[" + std::to_string(s) + "]");
  }
  const json& slices = c.array(t, "", "slices");
  if (slices.empty()) c.fail("slices", "expected at least one slice");
  for (std::size_t k = 0; k < slices.size(); ++k) {
    const std::string path = "slices[" + std::to_string(k) + "]";
    const json& poses = c.array(slices[k], path, "bodies");
    if (poses.size() != bodies.size()) {
      c.fail(path + ".bodies", core::expected_got(std::to_string(bodies.size()) + " poses (one per body)",
                                                  std::to_string(poses.size())));
    }
    for (std::size_t b = 0; b < poses.size(); ++b) c.numbers(poses[b], path + ".bodies[" + std::to_string(b) + "]", 7);
  }
  if (t.contains("goal")) {
    const json& goal = c.array(t, "", "goal");
    for (std::size_t g = 0; g < goal.size(); ++g) c.posed_shape(goal[g], "goal[" + std::to_string(g) + "]");
  }
  if (t.contains("actions")) {
    for (const json& a : c.array(t, "", "actions")) {
      if (!a.is_string()) c.fail("actions", core::expected_got("action names", a.dump()));
    }
  }
}

std::string html_escaped(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}

// JSON inside <script>: every '<' (only ever inside a string) as \u003c, so that no "</script>"
// or "<!--" can end or change the script element.
std::string script_safe(const std::string& json_text) {
  std::string out;
  out.reserve(json_text.size());
  for (char ch : json_text) {
    if (ch == '<') {
      out += "\\u003c";
    } else {
      out += ch;
    }
  }
  return out;
}

// Runs before the viewer's script: every error (uncaught, rejected, console.error) goes to
// window.dvrErrors and the page's error box, and the body's data-dvr-state becomes "error".
constexpr const char* kErrorLog = R"js(
window.dvrErrors = [];
window.dvrReportError = function (message) {
  window.dvrErrors.push(String(message));
  var box = document.getElementById('dvr-errors');
  if (box) { box.textContent = window.dvrErrors.join('\n'); box.hidden = false; }
  if (document.body) document.body.dataset.dvrState = 'error';
};
window.addEventListener('error', function (e) {
  window.dvrReportError(e.message + (e.lineno ? ' (line ' + e.lineno + ')' : ''));
});
window.addEventListener('unhandledrejection', function (e) { window.dvrReportError('unhandled rejection: ' + e.reason); });
(function () {
  var original = console.error;
  console.error = function () {
    window.dvrReportError('console.error: ' + Array.prototype.join.call(arguments, ' '));
    original.apply(console, arguments);
  };
})();
)js";

}  // namespace

bool available() { return assets::kAvailable; }

void require_available() {
  if (!available()) {
    throw core::NotAvailableError("dvr view (it needs three.js when dvr is built: npm ci in viewer/web, then build again)");
  }
}

std::string page_html(const std::string& trajectory_json, const std::string& source) {
  const Checker checker(source);
  json t;
  try {
    t = json::parse(trajectory_json);
  } catch (const json::parse_error& e) {
    checker.fail("", std::string("not valid JSON: ") + e.what());
  }
  check_trajectory(t, checker);
  require_available();
  const std::string scene = t.contains("scene") && t["scene"].is_string() ? t["scene"].get<std::string>() : "trajectory";
  std::string page;
  page += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  page += "<meta name=\"generator\" content=\"dvr view\">\n";
  page += "<title>dvr: " + html_escaped(scene) + "</title>\n";
  page += "<style>\n" + joined(assets::kStyle, assets::kStyleParts) + "</style>\n";
  page += "<script>" + std::string(kErrorLog) + "</script>\n";
  page += "</head>\n<body data-dvr-state=\"loading\">\n";
  page += "<canvas id=\"dvr-canvas\"></canvas>\n";
  page += "<div id=\"dvr-info\"><div id=\"dvr-scene\"></div><div id=\"dvr-time\"></div><div id=\"dvr-action\"></div></div>\n";
  page += "<div id=\"dvr-bar\"><button id=\"dvr-play\" type=\"button\">Play</button>"
          "<input id=\"dvr-slider\" type=\"range\" min=\"0\" max=\"1\" step=\"0.01\" value=\"0\" aria-label=\"time\"></div>\n";
  page += "<pre id=\"dvr-errors\" hidden></pre>\n";
  page += "<script id=\"dvr-trajectory\" type=\"application/json\">" + script_safe(t.dump()) + "</script>\n";
  page += "<script>\n" + joined(assets::kScript, assets::kScriptParts) + "\n</script>\n";
  page += "</body>\n</html>\n";
  return page;
}

void write_page(const std::string& trajectory_json, const std::string& source, const std::string& path) {
  core::write_file_atomically(path, page_html(trajectory_json, source));
}

}  // namespace dvr::viewer
