# Weights & Biases, offline by default: it never needs an account or a network.
# `wandb sync` uploads a run's directory later, where that is wanted.
_target_: hiprl.runner.logging.WandbLogger
project: hiprl
mode: offline
group: null
tags: []
