# The pick-and-place planner configuration (`dvr plan` uses it unless --config names another).
search:
  strategy: multibound   # bfs | multibound | guided (with --model) | classifier | cost
  max_length: 6          # longest action sequence considered
  time_budget: 600       # seconds, wall clock
  max_solutions: 1
  prune: sequence        # bfs only: cut subtrees whose sequence bound is infeasible (a relaxation)
bounds:
  steps_per_phase: 10
  phase_duration: 1.0
  feasibility_tolerance: 1.0e-3
  solver: ipopt
