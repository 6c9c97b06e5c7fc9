# Train the perception network (classes, instances and depth from RGB) on a frame dataset's
# train split, validating on its val split every epoch. dataset: the folder that
# `python -m hiprl mode=dataset` wrote (its frames must be of the simulator's size, which the
# weights are then for, times network.output_scale; the network predicts the classes its
# manifest lists, IQUAD's or EQA's).
# Hyperparameters: conf/perception_training/<settings>.yaml;
# override one with `+mode.training.epochs=5` (or `+mode.training.network.stem_width=24`).
# A run on an output directory that already holds a checkpoint resumes from it, so name one:
#   python -m hiprl mode=perception_train hydra.run.dir=outputs/perception/train
#   python -m hiprl mode=perception_train mode.dataset=outputs/perception_data_eqa hydra.run.dir=outputs/perception/train_eqa
# The final weights are perception.pt there; perception=learned loads them from
# hiprl/perception/weights/perception.pt (IQUAD's classes) or perception_eqa.pt (EQA's).
_target_: hiprl.runner.modes.perception_train_mode
_partial_: true
dataset: outputs/perception_data
settings: default
training: {}
