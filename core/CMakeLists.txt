dvr_library(dvr_core
  SOURCES
    allocator.cc
    atomic_file.cc
    config.cc
    error.cc
    interrupt.cc
    job_claims.cc
    log.cc
    progress.cc
  PUBLIC_DEPS yaml-cpp spdlog::spdlog fmt::fmt)
