# @package _global_
# perception=learned_masks on IQA: the learned network's masks, as iqa_learned.yaml sets them.
defaults:
  - iqa_learned
