"""The paper's numbers as data, and the paper sweep's jobs (`+experiment=paper`).

Numbers are from the paper's LaTeX source (Gordon, Fox, Farhadi, "What Should I
Do Now? Marrying Reinforcement Learning and Symbolic Planning"): Table 1
(unseen rooms, three levels of ground truth; IQUAD V1, EQA V1 and VSP), Table 2 (seen and unseen rooms)
and the learning-speed marks. Its bar chart is an image whose values are not in
the source: only the bars that repeat Table 1 (Planner Only, HIP-RL) are known.
Scores are fractions (0.5691 for 56.91%), lengths primitive actions.

`PaperSweep` is the Hydra callback the paper experiment installs: it refuses a
command line that would change what a job of the sweep is (its task, split,
controller, perception or navigation) or that lacks -m, and ends the sweep with
a line of counts, one line per failed job and exit status 1 when a job failed.
`sibling_reference` names the reference job whose results (l_i, b) a job
reuses; `hiprl.runner.sweep` sets it as the job's eval.reference_from.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from hiprl.runner.sweep import SweepSummary

#: The paper's test sets: IQUAD V1 (3 question types x 640 unseen, x 800 seen), EQA V1's
#: validation questions (unseen houses only) and VSP.
PAPER_EPISODES: dict[str, dict[str, int]] = {
    "iqa": {"unseen": 1920, "seen": 2400},
    "eqa": {"unseen": 853},
    "vsp": {"unseen": 640, "seen": 800},
}

#: Levels of ground truth, as (perception, navigation), in Table 1's order.
LEVELS: dict[str, tuple[str, str]] = {
    "learned": ("learned", "mapped"),
    "gt_det": ("gt", "mapped"),
    "gt_det_nav": ("gt", "gt"),
}
LEVEL_NAMES: dict[str, str] = {
    "learned": "learned detections",
    "gt_det": "GT Detections",
    "gt_det_nav": "GT Detections and Nav",
}

#: Table 1 (unseen rooms): (method, level) -> task -> (score, episode length, SSPL), None where
#: the paper prints "-". "himn" is the IQUAD state of the art the paper compares with, "nmc" EQA
#: V1's (Das et al. 2018's neural modular controller); neither is reimplemented here. The planner
#: with global information's 100% and SSPL 1 hold by definition (EQA's length, 10, is the
#: distance every episode starts from its subject).
TABLE1: dict[tuple[str, str | None], dict[str, tuple[float, float | None, float | None]]] = {
    ("oracle", None): {"iqa": (1.0, 88.710, 1.0), "eqa": (1.0, 10.0, 1.0), "vsp": (1.0, 87.477, 1.0)},
    ("himn", "learned"): {"iqa": (0.5252, 586.890, 0.015)},
    ("nmc", "learned"): {"eqa": (0.5358, None, None)},
    ("planner_only", "learned"): {"iqa": (0.5691, 138.644, 0.105), "eqa": (0.4953, 44.424, 0.002),
                                  "vsp": (0.1141, 105.559, 0.059)},
    ("hiprl", "learned"): {"iqa": (0.6599, 357.690, 0.086), "eqa": (0.5841, 154.781, 0.007),
                           "vsp": (0.4601, 427.784, 0.189)},
    ("himn", "gt_det"): {"iqa": (0.6427, 531.840, 0.042)},
    ("planner_only", "gt_det"): {"iqa": (0.7453, 169.773, 0.251), "eqa": (0.5415, 22.780, 0.025),
                                 "vsp": (0.4344, 161.998, 0.245)},
    ("hiprl", "gt_det"): {"iqa": (0.8125, 297.238, 0.177), "eqa": (0.6528, 127.011, 0.017),
                          "vsp": (0.7375, 254.367, 0.362)},
    ("himn", "gt_det_nav"): {"iqa": (0.6985, 655.100, 0.046)},
    ("planner_only", "gt_det_nav"): {"iqa": (0.6807, 56.961, 0.091), "eqa": (0.4964, 18.784, 0.004),
                                     "vsp": (0.3172, 48.095, 0.268)},
    ("hiprl", "gt_det_nav"): {"iqa": (0.8330, 182.191, 0.325), "eqa": (0.6552, 65.237, 0.033),
                              "vsp": (0.8188, 161.013, 0.549)},
}

#: Table 2: (task, level) -> split -> (score, episode length, SSPL), HIP-RL only.
TABLE2: dict[tuple[str, str], dict[str, tuple[float, float, float]]] = {
    ("iqa", "learned"): {"unseen": (0.6599, 357.690, 0.086), "seen": (0.7775, 265.668, 0.182)},
    ("iqa", "gt_det"): {"unseen": (0.8125, 297.238, 0.177), "seen": (0.8704, 277.538, 0.278)},
    ("vsp", "learned"): {"unseen": (0.4601, 427.784, 0.189), "seen": (0.7088, 245.301, 0.384)},
    ("vsp", "gt_det"): {"unseen": (0.7375, 254.367, 0.362), "seen": (0.8248, 170.22, 0.504)},
}

#: The bar chart's methods; its values are the paper's Table 1 top block where known.
BAR_METHODS: tuple[str, ...] = ("learning_only", "planner_only", "hiprl", "language_only")

#: The learning-speed section's marks, in hierarchical steps.
LEARNING_MARKS: dict[int, str] = {26_000: "26k (paper: matches HIMN)", 120_000: "120k (paper: converged)"}

#: What a paper job fixes: a command line may not change these for the whole sweep.
FIXED_BY_JOB: tuple[str, ...] = ("task", "split", "controller", "perception", "navigation")


def paper_value(method: str, level: str | None, task: str,
                split: str = "unseen") -> tuple[float, float | None, float | None] | None:
    """The paper's (score, length, SSPL) for a cell, or None where the paper has none."""
    if split == "seen":
        return TABLE2.get((task, level or ""), {}).get("seen") if method == "hiprl" else None
    return TABLE1.get((method, level), {}).get(task)


JOB_GROUP = "experiment/paper_jobs"  # the config group of the paper sweep's jobs
REFERENCE_JOB = "{task}/{split}_reference"  # each test set's reference job, under the sweep directory


def sibling_reference(choices: Any, sweep_dir: Path, cfg: DictConfig) -> Path | None:
    """The directory of the reference job a paper job reuses (`eval.reference_from`): its
    test set's `<task>/<split>_reference` in the same sweep. None for a job that is not one
    of the paper sweep's, that is a reference itself, or that names its own reference_from."""
    job = choices.get(JOB_GROUP)
    if job is None or str(job).endswith("_reference") or OmegaConf.select(cfg, "eval.reference_from") is not None:
        return None
    return sweep_dir / REFERENCE_JOB.format(task=choices.get("task"), split=split_of(cfg))


def split_of(cfg: DictConfig) -> str:
    """The config's split as its name (OmegaConf gives the Split enum)."""
    split = OmegaConf.select(cfg, "split")
    return str(getattr(split, "value", split))


class PaperSweep(SweepSummary):
    """The paper sweep's callback: refuses, before any job starts, a command line that changes
    what the jobs are, or one without -m; ends the sweep as `SweepSummary` does."""

    def on_run_start(self, config: DictConfig, **kwargs: Any) -> None:
        print("hiprl: error: the paper experiment is a sweep: run it with -m (python -m hiprl -m +experiment=paper)",
              file=sys.stderr)
        sys.exit(2)

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        for override in config.hydra.overrides.task:
            key = str(override).split("=", 1)[0].lstrip("+~")
            if key in FIXED_BY_JOB:
                print(f"hiprl: error: {override}: each job of the paper sweep sets its own {key}; choose jobs "
                      f"with +experiment/paper_jobs=iqa/unseen_hiprl_learned,... (conf/experiment/paper_jobs)",
                      file=sys.stderr)
                sys.exit(2)
        super().on_multirun_start(config, **kwargs)
