"""IQA and VSP: episodes per split, question templates and parser, answers and
success from the true scene, and the paper's metrics."""

from hiprl.tasks.iqa import IQAEpisode, ParsedQuestion, iqa_answer, iqa_episodes, parse_question
from hiprl.tasks.metrics import EpisodeRecord, summarize
from hiprl.tasks.splits import SPLITS
from hiprl.tasks.templates import QUESTION_TYPES, load_templates
from hiprl.tasks.vsp import VSPEpisode, vsp_episodes, vsp_success

__all__ = [
    "QUESTION_TYPES", "SPLITS", "EpisodeRecord", "IQAEpisode", "ParsedQuestion", "VSPEpisode",
    "iqa_answer", "iqa_episodes", "load_templates", "parse_question", "summarize", "vsp_episodes",
    "vsp_success",
]
