"""The planner interface and the one way hiprl runs a planner process.

Planners run as child processes in their own process group, under a
wall-clock timeout and (where the planner tolerates it) an address-space
limit; on timeout the whole group is killed, so nothing is left running.
Every failure becomes a `PlanResult` status: a planner that crashes, hangs or
finds no plan is an outcome for the caller, never an exception. A goal that
already holds is answered before any planner runs (`goal_check.py`).
"""

from __future__ import annotations

import importlib.util
import os
import resource
import signal
import subprocess
import time
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

from hiprl.planning.goal_check import goal_holds_initially
from hiprl.planning.pddl import normalise_domain, normalise_problem
from hiprl.planning.result import PlanResult, PlanStatus
from hiprl.planning.sexpr import PddlError


@dataclass(frozen=True)
class ProcessOutcome:
    returncode: int | None  # None: it could not be started, or was killed on timeout
    output: str  # stdout and stderr together
    timed_out: bool = False
    start_error: str = ""
    irrelevant: frozenset[str] = frozenset()  # translator only: facts it dropped as irrelevant to the goal


def start_process(command: Sequence[str], *, memory_limit_mb: int | None, **popen) -> subprocess.Popen:
    """A child in its own process group (so that killing the group ends all it started),
    under an address-space limit.

    The limit is set on the running child (prlimit) rather than in a `preexec_fn`: a
    `preexec_fn` makes Python fork instead of vfork, and forking a training process of a
    GB or two costs about 30 ms, more than most searches take. The child has only just
    been exec'd when the limit lands, long before a search grows."""
    process = subprocess.Popen(command, start_new_session=True, **popen)
    if memory_limit_mb:
        limit = memory_limit_mb * 1024 * 1024
        try:
            resource.prlimit(process.pid, resource.RLIMIT_AS, (limit, limit))
        except (ProcessLookupError, PermissionError):  # already ended: nothing left to limit
            pass
    return process


def run_process(
    command: Sequence[str],
    *,
    timeout: float,
    memory_limit_mb: int | None = None,
    cwd: str | None = None,
    stdin_path: str | None = None,
) -> ProcessOutcome:
    """Run `command`, killing its whole process group if it outlives `timeout` seconds.

    The timeout is a failure only: what a process that ran out of time wrote is
    never used, so that no clock decides what comes back."""

    stdin = open(stdin_path, "rb") if stdin_path else subprocess.DEVNULL
    try:
        process = start_process(
            command,
            memory_limit_mb=memory_limit_mb,
            cwd=cwd,
            stdin=stdin,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
        )
    except OSError as error:
        return ProcessOutcome(None, "", start_error=f"cannot start {command[0]}: {error.strerror}")
    finally:
        if stdin_path:
            stdin.close()
    try:
        output, _ = process.communicate(timeout=max(timeout, 0.001))
        return ProcessOutcome(process.returncode, output.decode(errors="replace"))
    except subprocess.TimeoutExpired:
        kill_group(process)
        output, _ = process.communicate()
        return ProcessOutcome(None, output.decode(errors="replace"), timed_out=True)
    except BaseException:  # e.g. KeyboardInterrupt: never leave the planner behind
        kill_group(process)
        process.wait()
        raise


def kill_group(process: subprocess.Popen) -> None:
    """SIGKILL the process and everything in its process group."""
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def package_dir(package: str) -> Path:
    """Where an installed package lives, without importing it."""
    spec = importlib.util.find_spec(package)
    if spec is None or not spec.origin:
        return Path(f"<{package} is not installed>")
    return Path(spec.origin).parent


def last_line(text: str, default: str = "") -> str:
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    return lines[-1] if lines else default


class Planner(ABC):
    """A planner backend: `solve(domain_text, problem_text, timeout)` -> PlanResult, never raising."""

    name: str = "planner"

    def __init__(self, timeout: float = 30.0, memory_limit_mb: int | None = 4096):
        if timeout <= 0:
            raise ValueError(f"planner timeout must be positive, got {timeout}")
        self.timeout = float(timeout)
        self.memory_limit_mb = memory_limit_mb

    def solve(self, domain_text: str, problem_text: str, timeout: float | None = None) -> PlanResult:
        started = time.perf_counter()
        try:
            domain = normalise_domain(domain_text)
            problem = normalise_problem(problem_text)
            budget = self.timeout if timeout is None else float(timeout)
            if goal_holds_initially(domain, problem):  # an empty plan, without grounding the task
                result = PlanResult(PlanStatus.GOAL_ALREADY_TRUE, message="the goal holds in the initial state")
            else:
                result = self._solve(domain, problem, max(budget - (time.perf_counter() - started), 0.0))
        except PddlError as error:
            result = PlanResult(PlanStatus.ERROR, message=str(error))
        except Exception as error:  # a planner failure is an outcome for the caller, never a crash
            result = PlanResult(
                PlanStatus.ERROR, message=f"{self.name} failed: {type(error).__name__}: {error}"
            )
        if result.status is PlanStatus.SOLVED and not result.actions:
            result = replace(result, status=PlanStatus.GOAL_ALREADY_TRUE)
        return replace(result, seconds=time.perf_counter() - started, planner=self.name)

    @abstractmethod
    def _solve(self, domain: str, problem: str, timeout: float) -> PlanResult:
        """Solve normalised PDDL texts within `timeout` seconds."""

    def reset(self) -> None:
        """Forget what earlier calls left behind (kept translations, plans), keeping the backend
        warm: after it, results depend only on the calls that follow. Episodes start with it."""

    def close(self) -> None:
        """Release what the backend keeps between calls (worker processes, caches)."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}(timeout={self.timeout}, memory_limit_mb={self.memory_limit_mb})"
