# @package _global_
# One job of the paper sweep (conf/experiment/paper.yaml), VSP, seen rooms.
# The seen rooms' reference (the planner with global information): l_i and b of the seen jobs.
defaults:
  - override /task: vsp
  - override /controller: oracle
  - override /perception: gt
  - override /navigation: gt

split: seen
eval:
  episodes: 800   # the paper's seen-room test set
  # this job is its test set's reference
