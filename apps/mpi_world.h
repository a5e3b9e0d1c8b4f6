// The MPI world of a dvr process started by mpirun (or mpiexec / srun with PMI): its rank and
// size. Only apps/mpi_world.cc includes mpi.h, and only when dvr is built with MPI
// (DVR_WITH_MPI and MPI found; docs/datasets.md). A verb that supports MPI creates one MpiWorld
// for the duration of its run; every other verb ignores MPI.
#pragma once

#include <string>

namespace dvr::apps {

// The launcher's environment says how many ranks there are (OMPI_COMM_WORLD_SIZE, PMI_SIZE or
// PMIX_SIZE); 1 when none is set.
int launched_world_size();

// True when this dvr was built with MPI.
bool mpi_available();

class MpiWorld {
 public:
  // Under a launcher with more than one rank: MPI_Init (throws core::InputError naming `option`
  // when dvr was built without MPI, since every rank would otherwise do the whole job). Otherwise
  // a world of one rank without MPI.
  explicit MpiWorld(const std::string& option);
  ~MpiWorld();  // MPI_Finalize
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool active() const { return active_; }

  // Waits for every rank and returns the largest `code` of all ranks (0 when all succeeded).
  int max_over_ranks(int code) const;
  // Ends every rank (after a rank failed with an exception, so that the others do not wait for it
  // at the next collective call forever).
  [[noreturn]] void abort(int code) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  bool active_ = false;
};

}  // namespace dvr::apps
