# The pushing planner configuration (`dvr plan` uses it unless --config names another).
search:
  strategy: bfs          # bfs | multibound | guided (with --model) | classifier | cost
  max_length: 4          # grasp, one or two pushes, final
  time_budget: 600       # seconds, wall clock
  max_solutions: 1
  prune: none            # pushing verdicts come from path NLPs only (see below)
datagen:
  exhaustive: true       # dvr datagen: the path NLP of every sequence (72 for a box, 42 for a triangle)
bounds:                  # motion/configs/bounds.yaml is the base; these keys replace its values
  steps_per_phase: 10
  sequence_steps_per_phase: 2   # keys at each phase's middle too: a push's contact start (the path starts from them)
  phase_duration: 1.0
  feasibility_tolerance: 1.0e-3
  # A push needs the path's slices: its key-level bounds (one slice per phase) only start the
  # path; they are not relaxations of it, so an infeasible sequence bound decides nothing.
  solve_infeasible_paths: true
  # Cheaper path settings (Ipopt's L-BFGS Hessian, one attempt, shorter stall windows) are 2-7x
  # faster and lose feasible pushes on sampled scenes: docs/benchmarks.md, "Pushing", third round.
  levels:
    pose: [ipopt]
    sequence:
      - {solver: ipopt, max_iterations: 300, options: {keep_feasible_iterate: "yes"}}
    path:
      - solver: ipopt
        max_iterations: 1000
        options:
          nlp_scaling_method: none
          mu_strategy: adaptive
          recalc_y: "yes"
          stall_iterations: 200
          stall_reduction: 0.05
          keep_feasible_iterate: "yes"
          feasible_stall_iterations: 50
      - solver: ipopt
        max_iterations: 1000
        options: {stall_iterations: 200, stall_reduction: 0.05, keep_feasible_iterate: "yes", feasible_stall_iterations: 50}
