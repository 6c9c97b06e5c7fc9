"""ENHSP (the Expressive Numeric Heuristic Search Planner), from the jar inside the up-enhsp wheel.

It reads numeric PDDL natively, so the paper's domain needs only the shared
normalisation. It runs on the JVM, whose heap is limited with -Xmx (an
address-space limit would stop the JVM from starting); its options are
ENHSP's own command-line flags, e.g. "-planner sat-hadd" or "-h hadd -s gbfs".
"""

from __future__ import annotations

import re
import shutil
import tempfile
from pathlib import Path

from hiprl.planning.backends.base import Planner, last_line, package_dir, run_process
from hiprl.planning.result import PlanResult, PlanStatus

DEFAULT_OPTIONS = "-h hadd -s gbfs"


def enhsp_jar() -> Path:
    return package_dir("up_enhsp") / "ENHSP" / "enhsp.jar"


class EnhspPlanner(Planner):
    name = "enhsp"

    def __init__(
        self,
        options: str = DEFAULT_OPTIONS,
        timeout: float = 30.0,
        memory_limit_mb: int | None = 4096,
        java: str = "java",
        jar: str | None = None,
    ):
        super().__init__(timeout=timeout, memory_limit_mb=memory_limit_mb)
        self.options = options
        self.java = shutil.which(java) or java
        self.jar = Path(jar) if jar else enhsp_jar()

    def _solve(self, domain: str, problem: str, timeout: float) -> PlanResult:
        with tempfile.TemporaryDirectory(prefix="hiprl-enhsp-") as work:
            work_dir = Path(work)
            (work_dir / "domain.pddl").write_text(domain)
            (work_dir / "problem.pddl").write_text(problem)
            heap = [f"-Xmx{self.memory_limit_mb}m"] if self.memory_limit_mb else []
            outcome = run_process(
                [
                    self.java,
                    *heap,
                    "-jar",
                    str(self.jar),
                    "-o",
                    "domain.pddl",
                    "-f",
                    "problem.pddl",
                    "-sp",
                    "plan.txt",
                    "-npm",
                    *self.options.split(),
                ],
                timeout=timeout,
                cwd=work,
            )
            if outcome.start_error:
                return PlanResult(PlanStatus.ERROR, message=f"enhsp: {outcome.start_error}")
            if outcome.timed_out:
                return PlanResult(PlanStatus.TIMEOUT, message=f"enhsp: no plan within {timeout:g} s")
            plan_file = work_dir / "plan.txt"
            if outcome.returncode == 0 and plan_file.exists():
                actions = tuple(_actions(plan_file.read_text()))
                return PlanResult(PlanStatus.SOLVED, actions=actions, cost=_cost(outcome.output))
            if _UNREADABLE.search(outcome.output):
                return PlanResult(
                    PlanStatus.ERROR, message=f"enhsp could not read the task: {_error_line(outcome.output)}"
                )
            if re.search(r"unsolvable", outcome.output, re.IGNORECASE):
                return PlanResult(PlanStatus.UNSOLVABLE, message="enhsp: the goal cannot be reached")
            if "OutOfMemoryError" in outcome.output:
                return PlanResult(PlanStatus.ERROR, message="enhsp: out of memory")
            return PlanResult(
                PlanStatus.ERROR,
                message=f"enhsp failed (exit {outcome.returncode}): {_error_line(outcome.output)}",
            )


_UNREADABLE = re.compile(r"Grammar is violated|no viable alternative|mismatched input|Exception")


def _actions(plan_text: str):
    for line in plan_text.splitlines():
        match = re.search(r"\(([^()]*)\)", line)
        if match:
            yield "(" + " ".join(match.group(1).lower().split()) + ")"


def _cost(output: str) -> float | None:
    match = re.search(r"Metric \(Search\):\s*([0-9.]+)", output) or re.search(
        r"Plan-Length:\s*([0-9.]+)", output
    )
    return float(match.group(1)) if match else None


def _error_line(output: str) -> str:
    for line in output.splitlines():
        if re.search(r"error|exception|no viable alternative|mismatched input", line, re.IGNORECASE):
            return line.strip()
    return last_line(output, "no output")
