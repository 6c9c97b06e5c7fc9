# @package _global_
# One job of the paper sweep (conf/experiment/paper.yaml), EQA, unseen houses.
# Table 1, bottom block: Planner Only with GT Detections and Nav.
defaults:
  - override /task: eqa
  - override /controller: planner_only
  - override /perception: gt
  - override /navigation: gt

split: unseen
eval:
  episodes: 853    # EQA V1's validation questions (unseen houses)
  # reference: the sweep's eqa/unseen_reference job (hiprl.runner.paper.sibling_reference)
