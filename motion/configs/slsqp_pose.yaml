# Bound options for a search: pose bounds with nlopt/slsqp (solved for every expanded node: a
# median of 0.6-1.2 ms instead of 8-15 ms with Ipopt, docs/benchmarks.md), sequence and path bounds as in
# the defaults (motion/configs/bounds.yaml, which this file is read on top of). SLSQP reaches
# Ipopt's verdict on every pose bound of the shipped scenes' prefixes (tests/motion/
# bound_options_test.cc); its keys can be another local optimum. No Ipopt fallback: it would
# double the cost of every infeasible pose bound. Use: dvr motion solve --config THIS_FILE, or
# copy the `levels` key into a planner config's `bounds:` section.
levels:
  pose: [nlopt/slsqp]
