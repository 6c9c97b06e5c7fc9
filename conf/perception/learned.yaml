# Detector and depth networks trained on the training rooms: not available yet.
_target_: hiprl.runner.components.unavailable
component: perception=learned
reason: the learned detector and depth networks have not been trained yet; use perception=gt
