import pytest

from hiprl.tasks import EpisodeRecord, summarize


def record(success: bool, length: int, shortest: float | None, answer=True, truth=True) -> EpisodeRecord:
    return EpisodeRecord("FloorPlan1", 0, "Is there a mug in the room?", answer, truth, success, length, shortest)


def test_iqa_metrics_match_hand_computed_values():
    records = [record(True, 100, 50), record(True, 40, 80), record(False, 10, 20, answer=False), record(True, 0, 0)]
    summary = summarize(records, "iqa", baseline_accuracy=0.5)
    # SPL terms: 50/100, 80/80 (l > p counts as max(p, l) = l), 0 (failed), 1 (l = p = 0)
    spl = (0.5 + 1.0 + 0.0 + 1.0) / 4
    assert summary["accuracy"] == 0.75
    assert summary["episode_length"] == 37.5
    assert summary["spl"] == pytest.approx(spl)
    assert summary["sspl"] == pytest.approx((0.75 - 0.5) / (1 - 0.5) * spl)
    assert summary["shortest_path_length"] == 37.5
    assert summary["episodes"] == 4 and summary["baseline_accuracy"] == 0.5


def test_vsp_shifts_by_a_baseline_of_zero():
    records = [record(True, 30, 10, None, None), record(False, 200, 40, None, None)]
    summary = summarize(records, "vsp")
    assert summary["success"] == 0.5 and "accuracy" not in summary
    assert summary["spl"] == pytest.approx(10 / 30 / 2)
    assert summary["sspl"] == pytest.approx(0.5 * summary["spl"])  # (mu - 0) / (1 - 0) * SPL


def test_an_accuracy_below_the_baseline_shifts_sspl_below_zero():
    summary = summarize([record(True, 10, 10), record(False, 10, 10)], "iqa", baseline_accuracy=0.75)
    assert summary["sspl"] == pytest.approx((0.5 - 0.75) / 0.25 * 0.5)


def test_a_zero_shortest_path_scores_zero_for_any_longer_successful_path():
    assert summarize([record(True, 5, 0)], "vsp")["spl"] == 0.0


def test_a_perfect_baseline_leaves_sspl_undefined():
    summary = summarize([record(True, 10, 10)], "iqa", baseline_accuracy=1.0)
    assert summary["spl"] == 1.0 and summary["sspl"] is None


def test_empty_and_unknown_shortest_paths_give_none():
    empty = summarize([], "iqa", baseline_accuracy=0.5)
    assert empty["episodes"] == 0 and empty["accuracy"] is None and empty["spl"] is None
    unknown = summarize([record(True, 5, None)], "iqa", baseline_accuracy=0.5)
    assert unknown["accuracy"] == 1.0 and unknown["spl"] is None and unknown["sspl"] is None


@pytest.mark.parametrize(
    ("task", "baseline", "message"),
    [("objectnav", None, "unknown task"), ("iqa", None, "Language Only"), ("eqa", None, "EQA's SSPL"),
     ("iqa", 1.5, r"\[0, 1\]"), ("vsp", 0.3, "VSP")],
)
def test_bad_arguments_are_one_line_errors(task, baseline, message):
    with pytest.raises(ValueError, match=message):
        summarize([record(True, 1, 1)], task, baseline_accuracy=baseline)


def test_eqa_is_scored_as_question_answering():
    summary = summarize([record(True, 10, 10), record(False, 20, 10)], "eqa", baseline_accuracy=0.25)
    assert summary["accuracy"] == 0.5 and summary["sspl"] == pytest.approx((0.5 - 0.25) / 0.75 * 0.5)


def test_negative_lengths_are_rejected():
    with pytest.raises(ValueError, match="length"):
        record(True, -1, 3)
    with pytest.raises(ValueError, match="shortest"):
        record(True, 1, -3)
