# @package _global_
# One job of the paper sweep (conf/experiment/paper.yaml), VSP, seen rooms.
# Table 2, seen column: HIP-RL + GT Det.
defaults:
  - override /task: vsp
  - override /controller: hiprl
  - override /perception: gt
  - override /navigation: mapped

split: seen
eval:
  episodes: 800   # the paper's seen-room test set
  # reference: the sweep's vsp/seen_reference job (hiprl.runner.paper.sibling_reference)
