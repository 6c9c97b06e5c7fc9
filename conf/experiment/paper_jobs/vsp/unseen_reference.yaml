# @package _global_
# One job of the paper sweep (conf/experiment/paper.yaml), VSP, unseen rooms.
# Table 1's first row, the Planner With Global Information (GT detections and navigation,
# every receptacle known); its path lengths are the other unseen jobs' l_i (SPL) and its
# Language Only results their b (SSPL): they reuse this job's episodes.jsonl.
defaults:
  - override /task: vsp
  - override /controller: oracle
  - override /perception: gt
  - override /navigation: gt

split: unseen
eval:
  episodes: 640   # the paper's unseen-room test set
  # this job is its test set's reference
