#include "apps/mpi_world.h"

#include <cstdlib>
#include <string>

#include "core/error.h"

#ifdef DVR_HAVE_MPI
#include <mpi.h>
#endif

namespace dvr::apps {

int launched_world_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    if (const char* v = std::getenv(name)) {
      const int n = std::atoi(v);
      if (n > 0) return n;
    }
  }
  return 1;
}

#ifdef DVR_HAVE_MPI

bool mpi_available() { return true; }

MpiWorld::MpiWorld(const std::string&) {
  if (launched_world_size() <= 1) return;
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  active_ = true;
}

MpiWorld::~MpiWorld() {
  if (active_) MPI_Finalize();
}

int MpiWorld::max_over_ranks(int code) const {
  if (!active_) return code;
  int out = code;
  MPI_Allreduce(&code, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

void MpiWorld::abort(int code) const {
  if (active_) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

#else

bool mpi_available() { return false; }

MpiWorld::MpiWorld(const std::string& option) {
  const int n = launched_world_size();
  if (n > 1) {
    throw core::InputError(core::InputLocation{"", 0, 0, option},
                           "started by mpirun with " + std::to_string(n) +
                               " ranks, but this dvr was built without MPI (install libopenmpi-dev and rebuild, or "
                               "use --shard i/K per process)");
  }
}

MpiWorld::~MpiWorld() = default;

int MpiWorld::max_over_ranks(int code) const { return code; }

void MpiWorld::abort(int code) const { std::exit(code); }

#endif

}  // namespace dvr::apps
