# Half of the learned agent, to split its gap to GT perception: the learned network's masks,
# lifted to 3D with the depth camera's depth, which also maps free space (learned masks, GT
# depth). perception=learned_depth is the other half.
defaults:
  - learned
  - _self_

depth_estimator:
  _target_: hiprl.perception.SensorDepth
