# HIP-RL: the learned Meta-Controller over the direct controllers.
_target_: hiprl.runner.components.unavailable
component: controller=hiprl
reason: the Meta-Controller checkpoint is not wired in yet; use controller=planner_only or controller=oracle
