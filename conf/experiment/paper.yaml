# @package _global_
# The paper's experiments as one sweep:
#
#   python -m hiprl -m +experiment=paper               # the paper's episode counts
#   python -m hiprl -m +experiment=paper_quick         # 3 episodes a job, a quick look
#   python -m hiprl.runner.report outputs/paper        # report.md and figures/*.png
#
# 30 jobs (conf/experiment/paper_jobs/<task>/<job>.yaml), on IQA, VSP and EQA:
# - Table 1 (unseen rooms): Planner Only and HIP-RL with learned detections, with GT
#   Detections, with GT Detections and Nav, and the Planner With Global Information;
# - Table 2: HIP-RL and HIP-RL + GT Det on seen rooms (the unseen column is Table 1's);
# - the bar chart: Learning Only, Planner Only, HIP-RL and Language Only (learned detections).
# - EQA (unseen houses): the Planner With Global Information, Language Only, and Planner Only
#   and HIP-RL with GT Detections, with and without GT Nav. Its learned-detection cells have no
#   job yet (the learned detector knows IQUAD's classes, not EQA's), nor Learning Only (no EQA
#   checkpoint).
# The paper's test sets: IQA 1920 unseen / 2400 seen questions, VSP 640 / 800 tasks, EQA 853
# questions in unseen houses.
#
# Each (task, split) has a reference job (the planner with global information) that runs
# first; the others reuse its path lengths (SPL's l_i) and Language Only results (SSPL's b)
# through eval.reference_from, so the oracle runs once per test set, not once per job. A job
# whose reference is not there (a parallel launcher started it first, or the reference
# failed) runs its own reference and says so: same numbers, about twice the time.
#
# Jobs land in hydra.sweep.dir/<task>/<job>. Run again, the sweep skips every job whose
# directory holds a complete run of the same config (done.json, metrics.json) and resumes
# interrupted ones (episodes.partial.jsonl). A job that fails writes failed.json (its
# one-line error) and the sweep goes on; it ends with a summary, exit status 1 if a job
# failed. Learning Only fails until its checkpoints are trained
# (python -m hiprl mode=train task=<task> controller=learning_only).
#
# Choose jobs by listing them: +experiment/paper_jobs=iqa/unseen_hiprl_learned,vsp/unseen_reference
# (a job's reference must be among them or already complete). Settings that change no
# episode's result may be added: eval.workers=8, hydra/launcher=joblib. A job's task,
# split, controller, perception and navigation are its own: overriding them is refused.
hydra:
  sweep:
    dir: outputs/paper
    subdir: ${hydra:runtime.choices.experiment/paper_jobs}
  sweeper:
    params:
      +experiment/paper_jobs: >-
        iqa/unseen_reference,
        iqa/unseen_language_only,
        iqa/unseen_learning_only,
        iqa/unseen_planner_only_learned,
        iqa/unseen_hiprl_learned,
        iqa/unseen_planner_only_gt_det,
        iqa/unseen_hiprl_gt_det,
        iqa/unseen_planner_only_gt_det_nav,
        iqa/unseen_hiprl_gt_det_nav,
        iqa/seen_reference,
        iqa/seen_hiprl_learned,
        iqa/seen_hiprl_gt_det,
        vsp/unseen_reference,
        vsp/unseen_language_only,
        vsp/unseen_learning_only,
        vsp/unseen_planner_only_learned,
        vsp/unseen_hiprl_learned,
        vsp/unseen_planner_only_gt_det,
        vsp/unseen_hiprl_gt_det,
        vsp/unseen_planner_only_gt_det_nav,
        vsp/unseen_hiprl_gt_det_nav,
        vsp/seen_reference,
        vsp/seen_hiprl_learned,
        vsp/seen_hiprl_gt_det,
        eqa/unseen_reference,
        eqa/unseen_language_only,
        eqa/unseen_planner_only_gt_det,
        eqa/unseen_hiprl_gt_det,
        eqa/unseen_planner_only_gt_det_nav,
        eqa/unseen_hiprl_gt_det_nav
  callbacks:
    paper_sweep:
      _target_: hiprl.runner.paper.PaperSweep
