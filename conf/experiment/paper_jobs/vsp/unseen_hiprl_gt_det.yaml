# @package _global_
# One job of the paper sweep (conf/experiment/paper.yaml), VSP, unseen rooms.
# Table 1, middle block (and Table 2's unseen column): HIP-RL with GT Detections.
defaults:
  - override /task: vsp
  - override /controller: hiprl
  - override /perception: gt
  - override /navigation: mapped

split: unseen
eval:
  episodes: 640   # the paper's unseen-room test set
  # reference: the sweep's vsp/unseen_reference job (hiprl.runner.paper.sibling_reference)
