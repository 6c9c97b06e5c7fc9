# Visual Semantic Planning: "Put a mug in the sink." (13 small classes x 6 target classes).
_target_: hiprl.tasks.task.VSPTask
