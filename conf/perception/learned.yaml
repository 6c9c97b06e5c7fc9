# Objects and depth predicted from RGB alone by the network trained on the training rooms
# (hiprl.perception.learned). It asks the simulator for RGB only; its depth also feeds the
# Navigator's map. checkpoint: null loads the weights shipped in the package for the simulator's
# vocabulary: hiprl/perception/weights/perception.pt (IQUAD, the kitchens), made by
#   python -m hiprl mode=dataset
#   python -m hiprl mode=perception_train hydra.run.dir=outputs/perception/train
# or perception_eqa.pt (EQA, the houses: task=eqa or simulator=house), made by
#   python -m hiprl mode=dataset simulator=house mode.out=outputs/perception_data_eqa
#   python -m hiprl mode=perception_train mode.dataset=outputs/perception_data_eqa hydra.run.dir=outputs/perception/train_eqa
# (benchmarks/perception/README.md measures them).
_target_: hiprl.perception.learned.LearnedDetector
checkpoint: null              # a perception.pt from mode=perception_train; null: the shipped weights
image_size: ["${simulator.height}", "${simulator.width}"]  # the weights must be for the simulator's size
hires_scale: ${oc.select:simulator.hires_scale,null}  # weights that read rgb_hires must be for this scale
vocabulary:                   # the classes of the simulator's scenes: the weights must be for them
  _target_: hiprl.perception.labels.simulator_vocabulary
  simulator: ${simulator._target_}
min_pixels: 4                 # instances smaller than this say little about where they are
min_receptacle_pixels: 16     # receptacles smaller than this are dropped too (null: min_pixels)
min_score: 0.2                # centre confidence times class probability (IQA: 0.4, conf/perception_for_task/)
min_receptacle_score: null    # receptacles' floor (null: min_score)
centre_threshold: 0.1         # heatmap peaks below this start no instance
centre_kernel: 3              # pixels: the peak-finding window (odd)
max_centres: 32               # instances per frame at most
depth_relative_error: 0.1     # the depth's typical relative error, which the Navigator's map allows for
