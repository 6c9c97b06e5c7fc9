# Train the configured controller (hiprl or learning_only) with A3C, on the training split.
# Hyperparameters: conf/learning/<settings, or the controller's name>.yaml. Override one
# with `+mode.a3c.total_steps=5000` (sections a3c, network, environment, imitation). resume: a
# checkpoint or training directory to continue from; a run on an output directory that
# already holds a checkpoint resumes from it. init_from: a checkpoint whose network starts a
# fresh run (fine-tuning, e.g. a controller trained under GT perception, under learned
# perception): new optimizer, step count and curves.
_target_: hiprl.runner.modes.train_mode
_partial_: true
settings: null
resume: null
init_from: null
a3c: {}
network: {}
environment: {}
imitation: {}
