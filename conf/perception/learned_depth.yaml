# Half of the learned agent, to split its gap to GT perception: the simulator's instance masks,
# lifted to 3D with the learned network's depth from RGB, which also maps free space (GT masks,
# learned depth). perception=learned_masks is the other half.
_target_: hiprl.perception.GroundTruthDetector
depth_estimator:
  _target_: hiprl.perception.learned.LearnedDetector
  checkpoint: null            # a perception.pt from mode=perception_train; null: the shipped weights
  image_size: ["${simulator.height}", "${simulator.width}"]
  hires_scale: ${oc.select:simulator.hires_scale,null}
  vocabulary:
    _target_: hiprl.perception.labels.simulator_vocabulary
    simulator: ${simulator._target_}
  depth_relative_error: 0.1   # as in learned.yaml
