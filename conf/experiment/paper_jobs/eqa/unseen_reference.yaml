# @package _global_
# One job of the paper sweep (conf/experiment/paper.yaml), EQA, unseen houses.
# Table 1's first row, the Planner With Global Information (GT detections and navigation,
# every landmark of the house known, so it goes straight to the subject); its path lengths are the other unseen jobs' l_i (SPL) and its
# Language Only results their b (SSPL): they reuse this job's episodes.jsonl.
defaults:
  - override /task: eqa
  - override /controller: oracle
  - override /perception: gt
  - override /navigation: gt

split: unseen
eval:
  episodes: 853    # EQA V1's validation questions (unseen houses)
  # this job is its test set's reference
