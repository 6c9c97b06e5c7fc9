"""Whole evaluation runs of an earlier commit against today's: the same records, and the time.

    python benchmarks/controllers/episodes_ab.py f687a58 --pairs 2 --out benchmarks/controllers/episodes_ab.md

For a change meant to leave every episode as it was (a speed-up), each case below is run by
`python -m hiprl` from a checkout of REVISION and from this one, in turn (A B A B ...), one
worker each; the script stops if any record differs, timing fields aside. It reports the
median over the pairs of the episodes' own seconds (what `episodes.jsonl` records: the start-up
of the process and the building of components left out) and of the process's wall time. Run it
on an otherwise idle machine.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

#: name -> overrides of `python -m hiprl`: learned perception, where today's speed-ups act.
CASES: dict[str, list[str]] = {
    "VSP Learning Only, learned, unseen, 2 episodes": [
        "task=vsp", "controller=learning_only", "perception=learned", "navigation=mapped", "split=unseen",
        "eval.episodes=2", "eval.reference_from=results/paper_counts/vsp/unseen_reference"],
    "IQA HIP-RL, learned, seen (6 rooms), 6 episodes": [
        "task=iqa", "controller=hiprl", "perception=learned", "navigation=mapped", "split=seen",
        "eval.episodes=6", "eval.reference_from=results/paper_counts/iqa/seen_reference"],
    "IQA HIP-RL, learned, unseen, 6 episodes": [
        "task=iqa", "controller=hiprl", "perception=learned", "navigation=mapped", "split=unseen",
        "eval.episodes=6", "eval.reference_from=results/paper_counts/iqa/unseen_reference"],
}


def records(run_dir: Path) -> tuple[list[dict], float]:
    """The run's records with their timing fields taken out, and the episodes' seconds summed."""
    rows = [json.loads(line) for line in (run_dir / "episodes.jsonl").read_text().splitlines()]
    seconds = sum(row.pop("seconds") for row in rows)
    return rows, seconds


def run(tree: Path, overrides: list[str], run_dir: Path) -> tuple[list[dict], float, float]:
    # The tree's own package first on the path: `python -m hiprl` then runs that checkout's code
    # and reads its conf/; the references are read from this checkout, which has them all.
    environment = {**os.environ, "PYTHONPATH": str(tree), "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    references = [o.replace("reference_from=", f"reference_from={ROOT}/") for o in overrides]
    command = [sys.executable, "-m", "hiprl", *references, "eval.workers=1", "eval.progress=false",
               f"hydra.run.dir={run_dir}"]
    started = time.perf_counter()
    subprocess.run(command, cwd=tree, env=environment, check=True, capture_output=True)
    wall = time.perf_counter() - started
    rows, seconds = records(run_dir)
    return rows, seconds, wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("revision", help="the earlier commit")
    parser.add_argument("--pairs", type=int, default=2)
    parser.add_argument("--case", default="", help="only the cases whose name contains this")
    parser.add_argument("--out", type=Path, help="also write the table here (markdown)")
    args = parser.parse_args()
    lines = ["# Whole evaluation runs, an earlier commit against today's", "",
             f"    python benchmarks/controllers/episodes_ab.py {args.revision} --pairs {args.pairs}", "",
             (f"Before: `{args.revision}`; now: `{_head()}`; {args.pairs} pairs a case, one worker, "
              "medians over the pairs."), "",
             "| case | same records | episodes' s, before | now | now / before | process wall s, before | now |",
             "|---|---|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as folder:
        before_tree = Path(folder) / "before"
        subprocess.run(["git", "worktree", "add", "--detach", str(before_tree), args.revision], cwd=ROOT,
                       check=True, capture_output=True)
        try:
            for name, overrides in ((n, o) for n, o in CASES.items() if args.case in n):
                timings = {"before": [], "now": []}
                for pair in range(args.pairs):
                    before = run(before_tree, overrides, Path(folder) / f"run_{pair}_before")
                    now = run(ROOT, overrides, Path(folder) / f"run_{pair}_now")
                    if before[0] != now[0]:
                        raise SystemExit(f"{name}: the records differ between {args.revision} and now")
                    timings["before"].append(before[1:])
                    timings["now"].append(now[1:])
                b_seconds, b_wall = (statistics.median(t[i] for t in timings["before"]) for i in (0, 1))
                n_seconds, n_wall = (statistics.median(t[i] for t in timings["now"]) for i in (0, 1))
                lines.append(f"| {name} | yes | {b_seconds:.1f} | {n_seconds:.1f} | {n_seconds / b_seconds:.2f} | "
                             f"{b_wall:.1f} | {n_wall:.1f} |")
                print(lines[-1], flush=True)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(before_tree)], cwd=ROOT, check=True)
    if args.out:
        args.out.write_text("\n".join(lines) + "\n")


def _head() -> str:
    return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, check=True, capture_output=True,
                          text=True).stdout.strip()


if __name__ == "__main__":
    main()
