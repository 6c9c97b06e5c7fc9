# Train the perception network (classes, instances and depth from RGB) on a frame dataset's
# train split, validating on its val split every epoch. dataset: the folder that
# `python -m hiprl mode=dataset` wrote (its frames must be of the simulator's size, which the
# weights are then for). Hyperparameters: conf/perception_training/<settings>.yaml;
# override one with `+mode.training.epochs=5` (or `+mode.training.network.stem_width=24`).
# A run on an output directory that already holds a checkpoint resumes from it, so name one:
#   python -m hiprl mode=perception_train hydra.run.dir=outputs/perception/train
# The final weights are perception.pt there; perception=learned loads them from
# hiprl/perception/weights/perception.pt.
_target_: hiprl.runner.modes.perception_train_mode
_partial_: true
dataset: outputs/perception_data
settings: default
training: {}
