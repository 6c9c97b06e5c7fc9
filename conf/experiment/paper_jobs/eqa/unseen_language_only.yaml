# @package _global_
# One job of the paper sweep (conf/experiment/paper.yaml), EQA, unseen houses.
# The bar chart's Language Only: answers from the question alone (it never moves, so
# perception and navigation play no part).
defaults:
  - override /task: eqa
  - override /controller: language_only
  - override /perception: gt
  - override /navigation: mapped

split: unseen
eval:
  episodes: 853    # EQA V1's validation questions (unseen houses)
  # reference: the sweep's eqa/unseen_reference job (hiprl.runner.paper.sibling_reference)
