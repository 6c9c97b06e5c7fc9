# @package _global_
# One job of the paper sweep (conf/experiment/paper.yaml), IQA, seen rooms.
# Table 2, seen column: HIP-RL with learned detections.
defaults:
  - override /task: iqa
  - override /controller: hiprl
  - override /perception: learned
  - override /navigation: mapped

split: seen
eval:
  episodes: 2400   # the paper's seen-room test set
  # reference: the sweep's iqa/seen_reference job (hiprl.runner.paper.sibling_reference)
