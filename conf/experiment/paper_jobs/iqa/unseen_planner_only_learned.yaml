# @package _global_
# One job of the paper sweep (conf/experiment/paper.yaml), IQA, unseen rooms.
# Table 1, top block (and the bar chart): Planner Only with learned detections.
defaults:
  - override /task: iqa
  - override /controller: planner_only
  - override /perception: learned
  - override /navigation: mapped

split: unseen
eval:
  episodes: 1920   # the paper's unseen-room test set
  # reference: the sweep's iqa/unseen_reference job (hiprl.runner.paper.sibling_reference)
