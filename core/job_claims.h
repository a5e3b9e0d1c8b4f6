// Jobs handed out as they fall due: cooperating worker processes walk the same job list in order
// and each runs the jobs it claims first. A claim is the creation of a file named after the job in
// a claims folder with O_CREAT | O_EXCL, which succeeds for exactly one caller, so a worker stuck
// on a long job (a scene without a solution takes a minute where most take a second) no longer
// holds back a fixed share of the others. The process that starts the workers empties the folder
// first (reset), so that the claims of a killed run do not outlive it, and removes it at the end.
#pragma once

#include <string>
#include <utility>

namespace dvr::core {

class JobClaims {
 public:
  explicit JobClaims(std::string folder) : folder_(std::move(folder)) {}

  // True for exactly one caller per job name over all processes sharing the folder, false for
  // the others; throws core::Error naming the file when the claim file cannot be created for
  // another reason (missing folder, no permission).
  bool claim(const std::string& job) const;

  // Removes the folder with its claims and creates it empty; throws core::Error naming it when
  // that fails.
  static void reset(const std::string& folder);
  // Removes the folder (no error when it is missing).
  static void remove(const std::string& folder);

 private:
  std::string folder_;
};

}  // namespace dvr::core
