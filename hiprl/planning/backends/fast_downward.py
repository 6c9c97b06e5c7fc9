"""Fast Downward, from the compiled binaries inside the up-fast-downward wheel.

A call is the translator (Python, `fast_downward.translate`) writing the SAS
task, then the `downward` search binary reading it, then the plan improver
(`hiprl.planning.improve`) shortening the route of the plan it found. The
search configuration is Fast Downward's own option string, so any of its
searches can be named in YAML.

Deterministic by construction: nothing a clock says decides which plan comes
back. The search runs to its own end (the default, LAMA's first iteration, ends
at its first plan), the improver is bounded by a count of plan checks, and a
call that outlives `timeout` is a failure (status timeout), never "the best
plan so far". Configurations that would let time choose the plan (Fast
Downward's own `max_time`) are refused when the planner is made.

The translator is given the domain cut down to what the problem's goal can need
(`prune_irrelevant`, hiprl/planning/relevance.py): the same SAS task, grounded
from fewer actions and effects.

Between replans the translation is kept and only its initial state rewritten
(`reuse_translation`), and the rest of the previous plan is returned when the
state is the one its first step leads to (`reuse_plan`); see sas_reuse.py for
when that is sound.
"""

from __future__ import annotations

import json
import os
import re
import selectors
import subprocess
import sys
import tempfile
import time
import weakref
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path

from hiprl.planning.backends.base import (
    Planner,
    ProcessOutcome,
    kill_group,
    last_line,
    package_dir,
    run_process,
    start_process,
)
from hiprl.planning.backends.sas_reuse import ReusableTask, split_problem
from hiprl.planning.improve import DEFAULT_MAX_CHECKS, improve_plan
from hiprl.planning.relevance import RelevantDomain, changed_predicates, relevant_domain
from hiprl.planning.result import PlanResult, PlanStatus
from hiprl.planning.sas import SasTask

#: Fast Downward's `lama-first`: lazy greedy search with FF and landmark-count heuristics and
#: preferred operators, unit costs, ending at its first plan. The improver then makes its route
#: cheap; together they beat the old 2 s anytime search on cost (benchmarks/planning/README.md).
DEFAULT_SEARCH = (
    "let(hlm,eval_modify_costs(landmark_sum(lm_factory=lm_reasonable_orders_hps(lm_rhw()),pref=false),"
    "cost_type=one),let(hff,eval_modify_costs(ff(),cost_type=one),"
    "lazy_greedy([hff,hlm],preferred=[hff,hlm],cost_type=one,reopen_closed=false)))"
)
#: The quick search the baselines in benchmarks compare against: one lazy greedy run with FF.
GREEDY_SEARCH = "lazy_greedy([ff()], preferred=[ff()])"
_TIME_OPTION = re.compile(r"\bmax_time\s*=")

# Exit codes of Fast Downward's translator and search (driver/returncodes.py).
_UNSOLVABLE = {10, 11}
_OUT_OF_MEMORY = {20, 22}
_OUT_OF_TIME = {21, 23}
_PLAN_FOUND_OUT_OF_RESOURCES = {1, 2, 3}
_SEARCH_INCOMPLETE = 12
_CACHED_TRANSLATIONS = 8


@dataclass
class _Translation:
    task: ReusableTask
    plan: tuple[str, ...] = ()  # the last plan found for this task ...
    plan_state: list[int] | None = None  # ... from this state
    plan_cost: float = 0.0


def downward_binary() -> Path:
    """The search binary inside the up-fast-downward wheel (located without importing the package,
    which would import all of unified-planning)."""
    return package_dir("up_fast_downward") / "downward" / "builds" / "release" / "bin" / "downward"


class FastDownwardPlanner(Planner):
    name = "fast_downward"

    def __init__(
        self,
        search: str = DEFAULT_SEARCH,
        timeout: float = 30.0,
        memory_limit_mb: int | None = 4096,
        improve_checks: int = DEFAULT_MAX_CHECKS,
        reuse_translation: bool = True,
        reuse_plan: bool = True,
        prune_irrelevant: bool = True,
        translator: str = "worker",
        translate_options: tuple[str, ...] = (),
        binary: str | None = None,
    ):
        super().__init__(timeout=timeout, memory_limit_mb=memory_limit_mb)
        if _TIME_OPTION.search(search):
            raise ValueError(
                "fast_downward search must not set max_time: a time limit would let machine load "
                "choose the plan (the planner's timeout already ends a call that runs too long)"
            )
        if improve_checks < 0:
            raise ValueError(f"improve_checks must be >= 0, got {improve_checks}")
        self.search = search
        self.improve_checks = improve_checks
        self.reuse_translation = reuse_translation
        self.reuse_plan = reuse_plan
        self.prune_irrelevant = prune_irrelevant
        if translator not in ("worker", "process"):
            raise ValueError(f"translator must be 'worker' or 'process', got {translator!r}")
        self.translate_options = tuple(translate_options)
        self.binary = Path(binary) if binary else downward_binary()
        self._translations: OrderedDict[tuple[str, str], _Translation] = OrderedDict()
        self._worker = _TranslatorWorker(memory_limit_mb) if translator == "worker" else None

    def reset(self) -> None:
        self._translations.clear()

    def close(self) -> None:
        self._translations.clear()
        if self._worker:
            self._worker.stop()

    def __getstate__(self) -> dict:
        # Sent to another process (multiprocessing): the configuration, not the worker or the cache.
        state = dict(self.__dict__, _translations=OrderedDict())
        state["_worker"] = self._worker is not None
        return state

    def __setstate__(self, state: dict) -> None:
        has_worker = state.pop("_worker")
        self.__dict__.update(state)
        self._worker = _TranslatorWorker(self.memory_limit_mb) if has_worker else None

    def _solve(self, domain: str, problem: str, timeout: float) -> PlanResult:
        deadline = _Deadline(timeout)
        with tempfile.TemporaryDirectory(prefix="hiprl-fd-") as work:
            work_dir = Path(work)
            relevant = relevant_domain(domain, problem) if self.prune_irrelevant else RelevantDomain(domain, frozenset())
            split = split_problem(problem, changed_predicates(domain)) if self.reuse_translation else None
            if split is None:
                failure, _ = self._translate(relevant.text, problem, work_dir, deadline)
                return failure or self.search_sas(work_dir, deadline)
            key = (domain, split[0])
            # Facts of the predicates cut away may take any value: no action left reads them.
            atoms = frozenset(atom for atom in split[1] if atom[:atom.find("(")] not in relevant.irrelevant_predicates)
            translation = self._translations.get(key)
            state = translation.task.state_for(atoms) if translation else None
            if state is None:
                failure, irrelevant = self._translate(relevant.text, problem, work_dir, deadline)
                if failure:
                    return failure
                task = ReusableTask((work_dir / "output.sas").read_text(), atoms, irrelevant)
                if task.trivial:  # simplified away using this initial state: says nothing about others
                    return self.search_sas(work_dir, deadline)
                translation = _Translation(task)
                self._remember(key, translation)
                state = translation.task.init
            else:
                self._translations.move_to_end(key)
                reused = self._reuse_plan(translation, state)
                if reused:
                    return reused
                (work_dir / "output.sas").write_text(translation.task.text(state))
            result = self.search_sas(work_dir, deadline, translation.task.sas, state)
            if result.status is PlanStatus.SOLVED:
                translation.plan, translation.plan_state = result.actions, state
                translation.plan_cost = result.cost
            return result

    def _translate(
        self, domain: str, problem: str, work_dir: Path, deadline: _Deadline
    ) -> tuple[PlanResult | None, frozenset[str]]:
        """Write work_dir/output.sas: (the failure it stands for or None, the facts it dropped as
        irrelevant to the goal)."""
        (work_dir / "domain.pddl").write_text(domain)
        (work_dir / "problem.pddl").write_text(problem)
        if self._worker:
            translated = self._worker.translate(
                dict(
                    domain=str(work_dir / "domain.pddl"),
                    problem=str(work_dir / "problem.pddl"),
                    sas=str(work_dir / "output.sas"),
                    options=self._translate_options(),
                ),
                timeout=deadline.left(),
            )
        else:
            translated = run_process(
                [
                    sys.executable,
                    "-m",
                    "fast_downward.translate",
                    "domain.pddl",
                    "problem.pddl",
                    "--sas-file",
                    "output.sas",
                    *self._translate_options(),
                ],
                timeout=deadline.left(),
                memory_limit_mb=self.memory_limit_mb,
                cwd=str(work_dir),
            )
        return _failure("translator", translated, deadline.total), translated.irrelevant

    def _translate_options(self) -> list[str]:
        # A reused task must tell facts the translator dropped as irrelevant to the goal (a VSP
        # goal ignores `checked`) from facts it proved unreachable. The worker reports the
        # irrelevant ones; a fresh translator process cannot, so there they are kept instead
        # (sound, but the bigger task slows the search several times over).
        keep = ["--keep-unimportant-variables"] if self.reuse_translation and not self._worker else []
        return [*keep, *self.translate_options]

    def _reuse_plan(self, translation: _Translation, state: list[int]) -> PlanResult | None:
        """The rest of the previous plan, when `state` is where its first step leads."""
        task, plan = translation.task, translation.plan
        if not (self.reuse_plan and plan and translation.plan_state is not None):
            return None
        if translation.plan_state == state:  # asked again before anything was done
            return PlanResult(
                PlanStatus.SOLVED,
                actions=plan,
                cost=translation.plan_cost,
                message="the previous plan (same state)",
            )
        if task.after(translation.plan_state, plan[0]) != state:
            return None
        cost = translation.plan_cost - task.cost(plan[0])
        translation.plan, translation.plan_state, translation.plan_cost = plan[1:], state, cost
        return PlanResult(
            PlanStatus.SOLVED,
            actions=plan[1:],
            cost=cost,
            message="rest of the previous plan (state as that plan predicted)",
        )

    def _remember(self, key: tuple[str, str], translation: _Translation) -> None:
        self._translations[key] = translation
        while len(self._translations) > _CACHED_TRANSLATIONS:
            self._translations.popitem(last=False)

    def search_sas(
        self, work_dir: Path, deadline: _Deadline, sas: SasTask | None = None, state: list[int] | None = None
    ) -> PlanResult:
        """Run the search on work_dir/output.sas, then improve the cheapest plan it wrote on the
        SAS task (`sas` from `state`; by default parsed from the file, from its initial state)."""
        searched = run_process(
            [str(self.binary), "--search", self.search, "--internal-plan-file", "sas_plan"],
            timeout=deadline.left(),
            memory_limit_mb=self.memory_limit_mb,
            cwd=str(work_dir),
            stdin_path=str(work_dir / "output.sas"),
        )
        failure = _failure("search", searched, deadline.total)
        if failure:
            return failure
        plans = _read_plans(work_dir)
        if not plans:
            return PlanResult(
                PlanStatus.ERROR, message=f"search ended without a plan: {last_line(searched.output)}"
            )
        actions, cost = min(plans, key=lambda plan: plan[1])
        if self.improve_checks and actions:
            improved = improve_plan(
                sas or SasTask((work_dir / "output.sas").read_text()), actions, self.improve_checks, state
            )
            if improved is not None and improved[1] <= cost:
                actions, cost = improved
        return PlanResult(PlanStatus.SOLVED, actions=actions, cost=cost)


_WORKER_SCRIPT = Path(__file__).with_name("translator_worker.py")


class _TranslatorWorker:
    """The client side of translator_worker.py: a translator process kept between calls.

    It is started when the planner is made (its imports overlap with the
    caller's work), killed with its process group when a request outlives
    its timeout, and started afresh on the next request."""

    def __init__(self, memory_limit_mb: int | None):
        self.memory_limit_mb = memory_limit_mb
        self._process: subprocess.Popen | None = None
        self._start()

    def _start(self) -> None:
        self._owner = os.getpid()
        try:
            self._process = start_process(
                [sys.executable, str(_WORKER_SCRIPT), str(self._owner)],  # its parent: it ends with it
                memory_limit_mb=self.memory_limit_mb,
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,
            )
        except OSError:
            self._process = None
            return
        weakref.finalize(self, _end_process, self._process)

    def translate(self, request: dict, timeout: float) -> ProcessOutcome:
        if os.getpid() != self._owner:  # a forked copy: the worker's pipes belong to the parent
            self._process = None
        if self._process is None or self._process.poll() is not None:
            self._start()
        if self._process is None:
            return ProcessOutcome(
                None, "", start_error=f"cannot start {sys.executable} {_WORKER_SCRIPT.name}"
            )
        try:
            self._process.stdin.write((json.dumps(request) + "\n").encode())
            self._process.stdin.flush()
        except BrokenPipeError:
            return self._died()
        reply = _read_line(self._process.stdout, timeout)
        if reply is None:
            self.stop()
            return ProcessOutcome(None, "", timed_out=True)
        if not reply:
            return self._died()
        message = json.loads(reply)
        return ProcessOutcome(message["code"], message["output"], irrelevant=frozenset(message["irrelevant"]))

    def _died(self) -> ProcessOutcome:
        code = self._process.wait()
        self._process = None
        return ProcessOutcome(code, f"translator worker ended (exit {code})")

    def stop(self) -> None:
        if self._process is not None and os.getpid() == self._owner:
            _end_process(self._process)
        self._process = None


def _end_process(process: subprocess.Popen) -> None:
    if process.poll() is None:
        kill_group(process)
    process.wait()
    for stream in (process.stdin, process.stdout):
        if stream:
            stream.close()


def _read_line(stream, timeout: float) -> bytes | None:
    """One line from a pipe within `timeout` seconds: None on timeout, b"" at end of file."""
    end = time.perf_counter() + timeout
    data = b""
    with selectors.DefaultSelector() as selector:
        selector.register(stream, selectors.EVENT_READ)
        while not data.endswith(b"\n"):
            left = end - time.perf_counter()
            if left <= 0 or not selector.select(left):
                return None
            chunk = os.read(stream.fileno(), 1 << 16)
            if not chunk:
                return b""
            data += chunk
    return data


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
    if code == 0 or (stage == "search" and code in _PLAN_FOUND_OUT_OF_RESOURCES):
        return None
    if code in _UNSOLVABLE:
        return PlanResult(PlanStatus.UNSOLVABLE, message=f"fast_downward {stage}: the goal cannot be reached")
    if code == _SEARCH_INCOMPLETE:
        return PlanResult(
            PlanStatus.UNSOLVABLE,
            message="fast_downward search: search space exhausted without a plan (incomplete search)",
        )
    if code in _OUT_OF_MEMORY:
        return PlanResult(PlanStatus.ERROR, message=f"fast_downward {stage}: out of memory")
    return PlanResult(
        PlanStatus.ERROR, message=f"fast_downward {stage} failed (exit {code}): {_error_line(outcome.output)}"
    )


_NOT_A_MESSAGE = re.compile(
    r"^(Peak memory|Usage error occurred|Traceback|\[t=|Remaining time|Search stopped)"
)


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
        costs = [float(m.group(1)) for line in lines if (m := _COST.search(line))]
        if costs:  # the cost line comes last: a plan file without it is still being written
            plans.append((tuple(line.strip() for line in lines if line.strip().startswith("(")), costs[0]))
    return plans
