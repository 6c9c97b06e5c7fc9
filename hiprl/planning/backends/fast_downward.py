"""Fast Downward, from the compiled binaries inside the up-fast-downward wheel.

A call is the translator (Python, `fast_downward.translate`) writing the SAS
task, then the `downward` search binary reading it. The search configuration
is Fast Downward's own option string, so any of its searches can be named in
YAML; `max_time` inside an `iterated(...)` search makes it anytime within a
time budget, and the cheapest of the plans it wrote is returned.
"""

from __future__ import annotations

import re
import sys
import tempfile
import time
from pathlib import Path

from hiprl.planning.backends.base import Planner, ProcessOutcome, last_line, package_dir, run_process
from hiprl.planning.result import PlanResult, PlanStatus

DEFAULT_SEARCH = "lazy_greedy([ff()], preferred=[ff()])"

# Exit codes of Fast Downward's translator and search (driver/returncodes.py).
_UNSOLVABLE = {10, 11}
_OUT_OF_MEMORY = {20, 22}
_OUT_OF_TIME = {21, 23}
_PLAN_FOUND_OUT_OF_RESOURCES = {1, 2, 3}
_SEARCH_INCOMPLETE = 12


def downward_binary() -> Path:
    """The search binary inside the up-fast-downward wheel (located without importing the package,
    which would import all of unified-planning)."""
    return package_dir("up_fast_downward") / "downward" / "builds" / "release" / "bin" / "downward"


class FastDownwardPlanner(Planner):
    name = "fast_downward"

    def __init__(self, search: str = DEFAULT_SEARCH, timeout: float = 30.0, memory_limit_mb: int | None = 4096,
                 translate_options: tuple[str, ...] = (), binary: str | None = None):
        super().__init__(timeout=timeout, memory_limit_mb=memory_limit_mb)
        self.search = search
        self.translate_options = tuple(translate_options)
        self.binary = Path(binary) if binary else downward_binary()

    def _solve(self, domain: str, problem: str, timeout: float) -> PlanResult:
        deadline = _Deadline(timeout)
        with tempfile.TemporaryDirectory(prefix="hiprl-fd-") as work:
            work_dir = Path(work)
            (work_dir / "domain.pddl").write_text(domain)
            (work_dir / "problem.pddl").write_text(problem)
            translated = run_process(
                [sys.executable, "-m", "fast_downward.translate", "domain.pddl", "problem.pddl",
                 "--sas-file", "output.sas", *self.translate_options],
                timeout=deadline.left(), memory_limit_mb=self.memory_limit_mb, cwd=work)
            failure = _failure("translator", translated, timeout)
            if failure:
                return failure
            return self.search_sas(work_dir, deadline)

    def search_sas(self, work_dir: Path, deadline: "_Deadline") -> PlanResult:
        """Run the search on work_dir/output.sas and read the plans it writes."""
        searched = run_process([str(self.binary), "--search", self.search, "--internal-plan-file", "sas_plan"],
                               timeout=deadline.left(), memory_limit_mb=self.memory_limit_mb,
                               cwd=str(work_dir), stdin_path=str(work_dir / "output.sas"))
        plans = _read_plans(work_dir)
        if plans:
            actions, cost = min(plans, key=lambda plan: plan[1])
            return PlanResult(PlanStatus.SOLVED, actions=actions, cost=cost)
        failure = _failure("search", searched, deadline.total)
        return failure or PlanResult(PlanStatus.ERROR, message=f"search ended without a plan: "
                                                                f"{last_line(searched.output)}")


class _Deadline:
    def __init__(self, seconds: float):
        self.total = seconds
        self._end = time.perf_counter() + seconds

    def left(self) -> float:
        return max(self._end - time.perf_counter(), 0.0)


def _failure(stage: str, outcome: ProcessOutcome, timeout: float) -> PlanResult | None:
    """The result a failed stage stands for, or None when it succeeded."""
    if outcome.start_error:
        return PlanResult(PlanStatus.ERROR, message=f"fast_downward {stage}: {outcome.start_error}")
    if outcome.timed_out or outcome.returncode in _OUT_OF_TIME:
        return PlanResult(PlanStatus.TIMEOUT, message=f"fast_downward {stage}: no plan within {timeout:g} s")
    code = outcome.returncode
    if code == 0 or code in _PLAN_FOUND_OUT_OF_RESOURCES:
        return None
    if code in _UNSOLVABLE:
        return PlanResult(PlanStatus.UNSOLVABLE, message=f"fast_downward {stage}: the goal cannot be reached")
    if code == _SEARCH_INCOMPLETE:
        return PlanResult(PlanStatus.UNSOLVABLE, message="fast_downward search: search space exhausted "
                                                         "without a plan (incomplete search)")
    if code in _OUT_OF_MEMORY:
        return PlanResult(PlanStatus.ERROR, message=f"fast_downward {stage}: out of memory")
    return PlanResult(PlanStatus.ERROR, message=f"fast_downward {stage} failed (exit {code}): "
                                                f"{_error_line(outcome.output)}")


_NOT_A_MESSAGE = re.compile(r"^(Peak memory|Usage error occurred|Traceback|\[t=|Remaining time|Search stopped)")


def _error_line(output: str) -> str:
    """The planner's own error message: its last line that is not bookkeeping."""
    lines = [line for line in output.splitlines() if line.strip() and not line.startswith(" ")]
    return last_line("\n".join(line for line in lines if not _NOT_A_MESSAGE.match(line)), "no output")


_COST = re.compile(r";\s*cost\s*=\s*(\d+)")


def _read_plans(work_dir: Path) -> list[tuple[tuple[str, ...], float]]:
    plans = []
    for path in [work_dir / "sas_plan", *sorted(work_dir.glob("sas_plan.*"))]:
        if not path.exists():
            continue
        lines = path.read_text().splitlines()
        actions = tuple(line.strip() for line in lines if line.strip().startswith("("))
        cost = next((float(m.group(1)) for line in lines if (m := _COST.search(line))), float("nan"))
        plans.append((actions, cost))
    return plans
