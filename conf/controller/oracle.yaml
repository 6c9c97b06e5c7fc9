# Planner With Global Information: GT detections, GT navigation and every
# receptacle known from the start. Its path length is SPL's l_i.
_target_: hiprl.controllers.agents.OracleAgent
max_steps: 1000
planner_timeout: 10.0
merge_iou: 0.3
replan_every_step: false
