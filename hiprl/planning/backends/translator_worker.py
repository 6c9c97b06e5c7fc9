"""A long-lived Fast Downward translator: one request a line on stdin, one JSON reply a line on stdout.

Started by the fast_downward backend as a child process (run as a script, so
that importing it costs only the translator's own modules), it pays Python's
start-up and the translator's imports once instead of at every call. A
request is {"domain": path, "problem": path, "sas": path, "options": [...]};
the reply is {"code": exit code as the translator would have it, "output": its
last lines, "irrelevant": the facts of the variables it dropped as irrelevant}.
The parent kills it on a timeout and starts a new one when needed.
"""

from __future__ import annotations

import contextlib
import io
import json
import sys
import traceback
from pathlib import Path

_INPUT_ERROR, _OUT_OF_MEMORY, _CRITICAL_ERROR = 31, 20, 30


def translate(request: dict) -> dict:
    from fast_downward.translate import main as translator
    from fast_downward.translate import options, pddl_parser, variable_order

    output = io.StringIO()
    code = 0
    irrelevant: list[str] = []
    filter_variables = variable_order.find_and_apply_variable_order

    def recording_filter(sas_task, *args):
        # The facts of the variables the translator drops as irrelevant to the goal: a reused
        # task must tell them apart from facts it proved unreachable (see sas_reuse.py).
        before = {name for names in sas_task.variables.value_names for name in names}
        filter_variables(sas_task, *args)
        after = {name for names in sas_task.variables.value_names for name in names}
        irrelevant.extend(name[5:] for name in before - after if name.startswith("Atom "))

    translator.variable_order.find_and_apply_variable_order = recording_filter
    with contextlib.redirect_stdout(output), contextlib.redirect_stderr(output):
        try:
            options.set_options(
                [
                    request["domain"],
                    request["problem"],
                    "--sas-file",
                    request["sas"],
                    *request.get("options", []),
                ]
            )
            translator.main()
        except pddl_parser.ParseError as error:
            print(error)
            code = _INPUT_ERROR
        except SystemExit as error:
            print(error.code)
            code = error.code if isinstance(error.code, int) else _CRITICAL_ERROR
        except MemoryError:
            print("Translator ran out of memory")
            code = _OUT_OF_MEMORY
        except Exception:  # the parent reports it as the translator's own error
            traceback.print_exc(file=output)
            code = _CRITICAL_ERROR
        finally:
            translator.variable_order.find_and_apply_variable_order = filter_variables
    return {"code": code, "output": output.getvalue()[-4000:], "irrelevant": irrelevant}


def serve() -> None:
    # Run as a script, this file's folder comes first on sys.path, and its neighbour
    # fast_downward.py would hide the translator's `fast_downward` package.
    if sys.path and sys.path[0] == str(Path(__file__).resolve().parent):
        sys.path.pop(0)
    import fast_downward.translate.main  # noqa: F401  (import once, before the first request)

    reply_stream = sys.stdout
    for line in sys.stdin:
        if line.strip():
            reply_stream.write(json.dumps(translate(json.loads(line))) + "\n")
            reply_stream.flush()


if __name__ == "__main__":
    serve()
