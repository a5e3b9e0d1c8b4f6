// The 3-D plan viewer (`dvr view`, `dvr plan --view`; docs/viewer.md): one self-contained HTML
// page that shows a trajectory (motion::Trajectory::to_json) in 3-D with three.js: the table, the
// robots' collision shapes, the objects and the goal, animated with play / pause, a time slider
// and the current action's name. The page carries the trajectory JSON and the viewer's script
// (three.js and the player, bundled at build time from viewer/web) inline and fetches nothing.
// The script is embedded when the build finds Node.js and viewer/web/node_modules (npm ci);
// without them the rest of dvr builds and the viewer reports itself unavailable.
#pragma once

#include <string>

namespace dvr::viewer {

// True when this build embedded the viewer's script.
bool available();
// Throws core::NotAvailableError (saying how to get the script) when !available().
void require_available();

// Checks that `trajectory_json` has what the page plays (tau, steps_per_phase, slices with their
// per-body poses, bodies with their shapes; goal and actions are optional) and returns the page.
// `source` names the trajectory in errors: core::InputError "source: key: what is wrong" for bad
// JSON or a missing or malformed key (e.g. a trajectory file written before the viewer existed),
// core::NotAvailableError when !available().
std::string page_html(const std::string& trajectory_json, const std::string& source);

// page_html written atomically to `path`.
void write_page(const std::string& trajectory_json, const std::string& source, const std::string& path);

}  // namespace dvr::viewer
