# Module solvers: sources are added by the issue that builds it.
