"""A long-lived Fast Downward translator: one request a line on stdin, one JSON reply a line on stdout.

Started by the fast_downward backend as a child process (run as a script, so
that importing it costs only the translator's own modules, with the parent's
pid as its one argument), it pays Python's
start-up and the translator's imports once instead of at every call. A
request is {"domain": path, "problem": path, "sas": path, "options": [...]};
the reply is {"code": exit code as the translator would have it, "output": its
last lines, "irrelevant": the facts of the variables it dropped as irrelevant}.
The parent kills it on a timeout and starts a new one when needed; it ends by
itself when its parent does (`_end_with_parent`).

It also grounds quantified conditional effects faster than the translator does
on its own (`_ground_quantified_effects`): the output is the same task, byte for
byte.
"""

from __future__ import annotations

import contextlib
import gc
import io
import json
import os
import sys
import threading
import time
import traceback
from pathlib import Path

_INPUT_ERROR, _OUT_OF_MEMORY, _CRITICAL_ERROR = 31, 20, 30
_PARENT_CHECK_SECONDS = 1.0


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


def _ground_quantified_effects() -> None:
    """Ground `forall (?x) (when (and (p ?x ?y) ...) ...)` effects from the facts that can match
    `p`, instead of trying every object of ?x's type, and each binding of the effect's other
    variables once.

    The translator instantiates such an effect for every tuple of objects and
    then drops those whose condition names a fact that is neither true
    initially nor reachable. An atom of the condition that binds the effect's
    parameters can only hold for facts in those two sets, so only their
    bindings are tried: in the paper's domain, GotoLocation's "check every
    receptacle at the destination" effect grounds for the receptacles at that
    location, not for all of them (half the translation time at 80
    receptacles). Bindings are tried in the translator's own order, so its
    output does not change.

    What an effect grounds to depends only on the objects bound to the variables
    it names besides its own parameters: GotoLocation's on its destination, not
    on where the walk starts. So its instances are kept per binding of those for
    the rest of the translation and copied into every action that shares it,
    in the order the translator would have made them: a kitchen's L^2 walks
    ground that effect L times instead of L^2.
    """
    from fast_downward.translate.pddl import conditions, effects

    original = effects.Effect.instantiate
    # The current translation's indexes. It holds that translation's fact sets, so that the
    # next translation's sets, compared by identity, cannot reuse their addresses.
    index: dict = {"init": None, "fluent": None}

    def translation_index(init_facts, fluent_facts) -> dict:
        if index["init"] is not init_facts or index["fluent"] is not fluent_facts:  # a new translation
            by_predicate: dict[str, set] = {}
            for facts in (init_facts, fluent_facts):
                for atom in facts:
                    if isinstance(atom, conditions.Atom):
                        by_predicate.setdefault(atom.predicate, set()).add(atom.args)
            index.update(init=init_facts, fluent=fluent_facts, facts=by_predicate, matches={}, effects={},
                         positions={}, instances={})
        return index

    def analysis_of(effect, current: dict) -> tuple[list[str], list, tuple[str, ...]]:
        """The effect's parameter names, the atoms of its condition that bind them all, and the
        other variables it reads (kept with the effect, so that its id stays its own)."""
        if id(effect) not in current["effects"]:
            names = [parameter.name for parameter in effect.parameters]
            condition = effect.condition
            parts = condition.parts if isinstance(condition, conditions.Conjunction) else [condition]
            binders = [part for part in parts if isinstance(part, conditions.Atom) and set(names) <= set(part.args)]
            reads = (condition.free_variables() | effect.literal.free_variables()) - set(names)
            current["effects"][id(effect)] = (effect, names, binders, tuple(sorted(reads)))
        return current["effects"][id(effect)][1:]

    def positions_of(type_names: tuple[str, ...], objects_by_type, current: dict) -> list[dict]:
        if type_names not in current["positions"]:
            current["positions"][type_names] = [
                {obj: i for i, obj in enumerate(objects_by_type.get(name, []))} for name in type_names
            ]
        return current["positions"][type_names]

    def ground(effect, names, binders, var_mapping, init_facts, fluent_facts, objects_by_type, current, result):
        """Append the effect's instances under `var_mapping` to `result`, as the translator would."""
        if not binders:
            return original(effect, var_mapping, init_facts, fluent_facts, objects_by_type, result)
        facts, matches = current["facts"], current["matches"]

        def candidates(atom):
            bound = tuple(
                (i, var_mapping.get(arg, arg)) for i, arg in enumerate(atom.args) if arg not in names
            )
            key = (atom.predicate, bound)
            if key not in matches:
                matches[key] = [
                    args
                    for args in facts.get(atom.predicate, ())
                    if all(args[i] == value for i, value in bound)
                ]
            return matches[key]

        atom = min(binders, key=lambda binder: len(candidates(binder)))
        position = positions_of(tuple(p.type_name for p in effect.parameters), objects_by_type, current)
        bindings = set()
        for args in candidates(atom):
            binding: dict[str, str] = {}
            if all(
                binding.setdefault(name, value) == value
                for name, value in zip(atom.args, args)
                if name in names
            ):
                objects = tuple(binding[name] for name in names)
                if all(obj in position[i] for i, obj in enumerate(objects)):
                    bindings.add(objects)
        # The translator's order: the first parameter varies fastest.
        ordered = sorted(
            bindings, key=lambda objects: [position[i][o] for i, o in reversed(list(enumerate(objects)))]
        )
        mapping = var_mapping.copy()
        for objects in ordered:
            mapping.update(zip(names, objects))
            effect._instantiate(mapping, init_facts, fluent_facts, result)

    def instantiate(self, var_mapping, init_facts, fluent_facts, objects_by_type, result):
        if not self.parameters:  # most effects: nothing quantified
            return original(self, var_mapping, init_facts, fluent_facts, objects_by_type, result)
        current = translation_index(init_facts, fluent_facts)
        names, binders, reads = analysis_of(self, current)
        key = (id(self), tuple(var_mapping.get(name, name) for name in reads))
        instances = current["instances"].get(key)
        if instances is None:
            instances = current["instances"][key] = []
            ground(self, names, binders, var_mapping, init_facts, fluent_facts, objects_by_type, current,
                   instances)
        # Each action gets its own condition lists, as when the translator grounds it alone.
        result.extend((list(condition), literal) for condition, literal in instances)

    effects.Effect.instantiate = instantiate


def _end_with_parent(parent: int) -> None:
    """Exit once the process that started this one (pid `parent`) has ended. End of file on
    stdin is not enough: a process forked from the parent after this worker started (an
    evaluation or training worker) inherits the request pipe's write end and keeps it open
    after the parent dies. An orphan is re-parented, so its parent id changes; the parent
    passes its pid because it may be gone before this line runs."""

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(_PARENT_CHECK_SECONDS)
        os._exit(0)

    threading.Thread(target=watch, name="end-with-parent", daemon=True).start()


def serve() -> None:
    _end_with_parent(int(sys.argv[1]) if len(sys.argv) > 1 else os.getppid())
    # Run as a script, this file's folder comes first on sys.path, and its neighbour
    # fast_downward.py would hide the translator's `fast_downward` package.
    if sys.path and sys.path[0] == str(Path(__file__).resolve().parent):
        sys.path.pop(0)
    import fast_downward.translate.main  # noqa: F401  (import once, before the first request)

    _ground_quantified_effects()
    # The translator makes some 10^5 short-lived objects a call: the cycle collector, run while it
    # works, costs about a tenth of its time. It runs once after each reply instead, while the
    # search runs, over this call's objects only (what the imports made is frozen out of it).
    gc.freeze()

    reply_stream = sys.stdout
    for line in sys.stdin:
        if line.strip():
            gc.disable()
            reply = translate(json.loads(line))
            reply_stream.write(json.dumps(reply) + "\n")
            reply_stream.flush()
            gc.enable()
            gc.collect()


if __name__ == "__main__":
    serve()
