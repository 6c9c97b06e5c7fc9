# @package _global_
# One job of the paper sweep (conf/experiment/paper.yaml), EQA, unseen houses.
# Table 1, middle block: HIP-RL with GT Detections (the shipped EQA Meta-Controller).
defaults:
  - override /task: eqa
  - override /controller: hiprl
  - override /perception: gt
  - override /navigation: mapped

split: unseen
eval:
  episodes: 853    # EQA V1's validation questions (unseen houses)
  # reference: the sweep's eqa/unseen_reference job (hiprl.runner.paper.sibling_reference)
