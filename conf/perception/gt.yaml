# Ground-truth perception: the simulator's instance masks and depth, lifted to 3D boxes.
_target_: hiprl.perception.GroundTruthDetector
