# @package _global_
# One job of the paper sweep (conf/experiment/paper.yaml), IQA, unseen rooms.
# The bar chart's Language Only: answers from the question alone (it never moves, so
# perception and navigation play no part).
defaults:
  - override /task: iqa
  - override /controller: language_only
  - override /perception: gt
  - override /navigation: mapped

split: unseen
eval:
  episodes: 1920   # the paper's unseen-room test set
  # reference: the sweep's iqa/unseen_reference job (hiprl.runner.paper.sibling_reference)
