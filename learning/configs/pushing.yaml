# Feasibility network for pushing with the hook (dvr train --config learning/configs/pushing.yaml).
# As pick_place.yaml, but batches of 32 + 8 (the paper's pushing setting). For the cost variant
# (expected path cost of the best feasible completion, lowest first in the search) set
# `variant: cost`; dead prefixes then get `dead_prefix_cost` as target.
model:
  variant: feasibility
  operator_keys: 4            # grasp, push with hook_shaft, push with hook_blade, final
  image:
    resolution: 64
    channels: 3
  encoder:
    conv_channels: [5, 10, 10]
    kernel_size: 5
    pool_size: 2
    width: 100
  step_width: 100
  hidden_size: 100
  head_widths: [100]
  # cost variant: prediction = cost_scale * softplus(output). Pushing path costs are about 1e4
  # (the highest feasible one of seed 11's first 26 scenes 632,853), so the scale is 1e4.
  cost_scale: 1.0e4
training:
  seed: 1
  epochs: 30
  batch_all: 32
  batch_feasible: 8
  feasible_weight: 2.0
  learning_rate: 5.0e-4
  validation_fraction: 0.2
  dead_prefix_cost: 1.0e6     # above every feasible path cost (dvr train checks it)
  threads: 1
  checkpoint_every: 1
  select: auto                # the model keeps the epoch of the best validation ROC AUC
  patience: 4                 # and the run ends 4 epochs after it
