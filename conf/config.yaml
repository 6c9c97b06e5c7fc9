# hiprl's primary config: the defaults list picks one option per group.
# Every value here and in the groups is checked against hiprl/config.py's
# schema and the components' signatures before any work starts.
defaults:
  - hiprl_schema
  - simulator: kitchen  # before task: a task may bring its own (task=eqa: simulator=house)
  - task: vsp
  - perception: gt
  - optional perception_for_task: ${task}_${perception}  # a task's own perception settings
  - navigation: mapped
  - planner: fast_downward
  - controller: hiprl
  - mode: eval
  - logger: none
  - controller@eval.reference: oracle
  - controller@eval.baseline: language_only
  - _self_

seed: 0
split: unseen
eval:
  episodes: 20
  workers: 1
  progress: true

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${hydra:runtime.choices.task}_${hydra:runtime.choices.controller}
  sweep:
    dir: outputs/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}_${hydra.job.override_dirname}
  job:
    chdir: false
    config:
      override_dirname:
        kv_sep: "="
        item_sep: ","
