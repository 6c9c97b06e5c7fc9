# Learning Only: the Meta-Controller's network over primitive actions (and answers),
# trained with reward shaping. checkpoint null: hiprl/learning/checkpoints/learning_only_<task>.pt;
# train one with `python -m hiprl mode=train task=<task> controller=learning_only`.
_target_: hiprl.learning.agents.LearningOnlyAgent
checkpoint: null
max_steps: 500
image_size: 64
greedy: false
