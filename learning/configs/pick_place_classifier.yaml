# The goal-independent classifier baseline for pick-and-place (dvr train --config
# learning/configs/pick_place_classifier.yaml; dvr eval --strategies classifier reads it from
# models/pick_place_classifier.dvrm). The same network and training as pick_place.yaml without the
# goal image: it predicts whether a sequence is feasible, not whether it reaches the goal.
# Published values (Driess, Ha, Toussaint, "Deep Visual Reasoning", sec. 4): convolutions with
# 5, 10, 10 channels, Adam with learning rate 5e-4, batches of 32 + 16 oversampled feasible
# sequences, weight 2 on feasible terms. Filter size, pooling and widths are not published; 5 x 5,
# 2 x 2 and about 100 are our choices.
model:
  variant: classifier         # feasibility | cost | classifier (goal-independent baseline)
  operator_keys: 10           # grasp: 2 arms x 4 modes, place: 2 arms (the @split of the PDDL)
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
training:
  seed: 1
  epochs: 30
  batch_all: 32
  batch_feasible: 16
  feasible_weight: 2.0
  learning_rate: 5.0e-4
  validation_fraction: 0.2
  threads: 1
  checkpoint_every: 1
  select: auto                # the model keeps the epoch of the best validation ROC AUC
  patience: 4                 # and the run ends 4 epochs after it
