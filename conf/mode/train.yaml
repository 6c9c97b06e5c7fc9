# Train the Meta-Controller (or Learning Only) with A3C.
_target_: hiprl.runner.components.unavailable
component: mode=train
reason: training is not wired in yet
