"""The rule-based Answerer: IQA answers read off the knowledge state.

existence: some object of the class is known; counting: how many are known
(IQUAD's answers go up to 3); contains: some object of the class is known to
be in a receptacle of the container class. VSP has no answer.
"""

from __future__ import annotations

from hiprl.knowledge import Goal, KnowledgeView

MAX_COUNT = 3  # IQUAD's counting answers are 0..3

Answer = bool | int


def answer(view: KnowledgeView, goal: Goal) -> Answer | None:
    matching = [o for o in view.objects() if o.object_class == goal.object_class]
    if goal.template == "iqa_existence":
        return bool(matching)
    if goal.template == "iqa_counting":
        return min(len(matching), MAX_COUNT)
    if goal.template == "iqa_contains":
        classes = {r.record_id: r.receptacle_class for r in view.receptacles()}
        return any(classes.get(o.container) == goal.receptacle_class for o in matching)
    return None
