# @package _global_
# The paper sweep (conf/experiment/paper.yaml) with 3 episodes a job: every configuration
# runs and the report has all its tables and figures, with wide confidence intervals.
# Its own directory, so that quick and full runs never mix:
#
#   python -m hiprl -m +experiment=paper_quick
#   python -m hiprl.runner.report outputs/paper_quick
#
# IQA's first 3 episodes are one question of each type (existence, counting, contains).
# The count is a sweep parameter, so it wins over each job's own (the paper's) count, and
# an eval.episodes=N on the command line wins over it.
# Measured on a 2-core machine shared with another evaluation (17 December 2026): 19 minutes
# for the 24 IQA and VSP jobs, 17 of them in the 6 learned-perception jobs (40 to 90 s an episode); the
# GT jobs take 2 to 25 s each.
defaults:
  - paper

hydra:
  sweep:
    dir: outputs/paper_quick
  sweeper:
    params:
      eval.episodes: 3
