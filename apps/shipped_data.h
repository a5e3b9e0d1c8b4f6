// Files shipped with dvr that verbs read by default (the solver test problems, the trained
// models), found from any working directory of a checkout and in an installed dvr.
#pragma once

#include <string>

namespace dvr::apps {

// A shipped file, `relative` to the repository root (e.g. "data/nlp/reference_problems.json"):
// relative to the working directory if it exists there, else to the source tree this binary was
// built from, else to the data folder of an installed dvr (<prefix>/share/dvr, found from this
// binary's own path). `relative` itself when none exists.
std::string shipped_path(const std::string& relative);

}  // namespace dvr::apps
