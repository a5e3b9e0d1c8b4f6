# The pick-and-place planner configuration (`dvr plan` uses it unless --config names another).
search:
  strategy: multibound   # bfs | multibound | guided (with --model) | classifier | cost
  max_length: 6          # longest action sequence considered
  time_budget: 600       # seconds, wall clock
  max_solutions: 1
  prune: sequence        # bfs only: cut subtrees whose sequence bound is infeasible (a relaxation)
bounds:                  # motion/configs/bounds.yaml is the base; these keys replace its values
  steps_per_phase: 10
  phase_duration: 1.0
  feasibility_tolerance: 1.0e-3
  levels:
    # Pose bounds are solved for every node multibound expands: nlopt/slsqp solves one in about
    # 1 ms (Ipopt: 8-15 ms) and reaches Ipopt's verdict on every pose bound of the shipped motion
    # scenes (tests/motion/bound_options_test.cc). Sequence and path levels keep the defaults
    # (Ipopt; at the path level tuned options first, Ipopt's defaults as the fallback).
    pose: [nlopt/slsqp]
