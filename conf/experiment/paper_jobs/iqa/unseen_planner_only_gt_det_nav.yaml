# @package _global_
# One job of the paper sweep (conf/experiment/paper.yaml), IQA, unseen rooms.
# Table 1, bottom block: Planner Only with GT Detections and Nav.
defaults:
  - override /task: iqa
  - override /controller: planner_only
  - override /perception: gt
  - override /navigation: gt

split: unseen
eval:
  episodes: 1920   # the paper's unseen-room test set
  # reference: the sweep's iqa/unseen_reference job (hiprl.runner.paper.sibling_reference)
