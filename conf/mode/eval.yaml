# Evaluate the configured controller on `split` for `eval.episodes` episodes.
_target_: hiprl.runner.evaluate.evaluate
_partial_: true
