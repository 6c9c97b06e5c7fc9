# @package _global_
# One job of the paper sweep (conf/experiment/paper.yaml), EQA, unseen houses.
# Table 1, bottom block: HIP-RL with GT Detections and Nav (the shipped EQA Meta-Controller).
defaults:
  - override /task: eqa
  - override /controller: hiprl
  - override /perception: gt
  - override /navigation: gt

split: unseen
eval:
  episodes: 853    # EQA V1's validation questions (unseen houses)
  # reference: the sweep's eqa/unseen_reference job (hiprl.runner.paper.sibling_reference)
