# Learning Only: the Meta-Controller's network over primitive actions.
_target_: hiprl.runner.components.unavailable
component: controller=learning_only
reason: the Learning Only checkpoint is not wired in yet; use controller=planner_only or controller=oracle
