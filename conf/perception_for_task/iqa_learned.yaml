# @package _global_
# Learned perception's settings for IQA, chosen when task=iqa and perception=learned
# (conf/config.yaml: perception_for_task: ${task}_${perception}). IQA answers from every
# record the episode collects, so a stray detection becomes a wrong "yes" or a count too
# high; VSP needs one object and one receptacle found, so recall matters more there.
# The score floor 0.4 against learned.yaml's 0.2, on the same 200 unseen episodes:
# IQA HIP-RL 50.5% to 58.5% (33 won / 17 lost), VSP HIP-RL 31.5% to 22.5% (6 / 24)
# (results/table1/README.md, "The score floor wants a different operating point per task").
# 0.5 moves neither IQA row beyond chance. EQA keeps 0.2 too: Planner Only 27.1% to 15.9% at 0.4,
# HIP-RL 48.1% to 47.2% at 0.1 (results/eqa/README.md).
perception:
  min_score: 0.4
