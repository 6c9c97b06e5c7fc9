"""The route improver of an earlier commit against today's, interleaved in one process on the same
SAS tasks and lama-first plans (improve_time.py's kitchens), asserting the same results.

    python benchmarks/planning/improve_ab.py 77aaeab
"""

from __future__ import annotations

import importlib.util
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from improve_time import searched_plans

from hiprl.planning.improve import improve_plan
from hiprl.planning.sas import SasTask

REPEATS = 7


def module_at(revision: str, path: str, name: str, folder: Path):
    """`path` (a module of the repository) as it was at `revision`, imported as `name`."""
    source = subprocess.run(["git", "show", f"{revision}:{path}"], check=True, capture_output=True, text=True).stdout
    file = folder / f"{name}.py"
    file.write_text(source)
    spec = importlib.util.spec_from_file_location(name, file)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def main() -> None:
    revision = sys.argv[1]
    with tempfile.TemporaryDirectory() as folder:
        old_sas = module_at(revision, "hiprl/planning/sas.py", "sas_before", Path(folder))
        old_improve = module_at(revision, "hiprl/planning/improve.py", "improve_before", Path(folder))
        print("| receptacles / positions | seed | before ms | now ms | before / now |")
        print("|---|---|---|---|---|")
        for case in searched_plans(3):
            before, now = [], []
            for _ in range(REPEATS):
                task = old_sas.SasTask(case["sas"])
                start = time.perf_counter()
                expected = old_improve.improve_plan(task, case["plan"])
                before.append(time.perf_counter() - start)
                task = SasTask(case["sas"])
                start = time.perf_counter()
                got = improve_plan(task, case["plan"])
                now.append(time.perf_counter() - start)
                assert got == expected, (case["receptacles"], case["seed"])
            b, n = statistics.median(before) * 1000, statistics.median(now) * 1000
            print(f"| {case['receptacles']} / {case['positions']} | {case['seed']} | {b:.1f} | {n:.1f} | {b / n:.2f} |",
                  flush=True)


if __name__ == "__main__":
    main()
