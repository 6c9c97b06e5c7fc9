# Results go to metrics.json / episodes.jsonl (and learning curves to JSONL) only.
_target_: hiprl.runner.logging.NullLogger
