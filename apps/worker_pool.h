// Worker processes for the long verbs (dvr eval, dvr datagen): the running binary is started
// again with its own command line plus "--worker W --jobs J"; the workers walk the same job list
// in order and each runs the jobs it claims first (core/job_claims.h, in the run's claims
// folder), writing its results atomically, so the parent only waits and shows progress. Jobs of
// very different lengths keep every worker busy until the list is done. Separate processes (not
// threads) keep the NLP backends' global state apart.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace dvr::apps {

// Empties `claims_folder` (core::JobClaims::reset), starts `jobs` workers and waits for them,
// calling `progress()` (the number of finished jobs) every half second for the progress bar
// labelled `label` of `total` jobs, then removes the folder. Returns 130 when interrupted;
// throws core::Error when a worker fails.
int run_worker_pool(const std::string& label, int jobs, std::size_t total, const std::string& claims_folder,
                    const std::function<std::size_t()>& progress);

// Called first by a worker process: it is killed when its parent dies (Linux PR_SET_PDEATHSIG),
// and exits at once when the parent that started it is already gone. Without it a parent killed
// with SIGKILL would leave its workers running, and they would write results after a restarted
// run (or a `dvr datagen compact`) had already accounted for those jobs.
void tie_worker_to_parent();

}  // namespace dvr::apps
