# @package _global_
# One job of the paper sweep (conf/experiment/paper.yaml), VSP, unseen rooms.
# The bar chart's Learning Only: the Meta-Controller's network over primitive actions,
# learned detections. It fails until a checkpoint is trained:
#   python -m hiprl mode=train task=vsp controller=learning_only
defaults:
  - override /task: vsp
  - override /controller: learning_only
  - override /perception: learned
  - override /navigation: mapped

split: unseen
eval:
  episodes: 640   # the paper's unseen-room test set
  # reference: the sweep's vsp/unseen_reference job (hiprl.runner.paper.sibling_reference)
