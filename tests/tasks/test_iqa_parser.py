import pytest

from hiprl.ontology import IQUAD_RECEPTACLE_CLASSES, SMALL_OBJECT_CLASSES
from hiprl.tasks import ParsedQuestion, load_templates, parse_question
from hiprl.tasks.derive_templates import main as derive_templates_main
from hiprl.tasks.templates import (
    CONTAINER,
    TEMPLATES_PATH,
    derive_templates,
    iquad_rows,
    render,
    row_classes,
    template_fits,
)


def test_shipped_templates_are_those_derived_from_iquad():
    derived = derive_templates()
    assert {kind: len(found) for kind, found in derived.items()} == {"existence": 11, "counting": 5, "contains": 16}
    assert {kind: list(found) for kind, found in load_templates().items()} == derived


def test_the_derivation_command_rewrites_the_shipped_file_exactly(tmp_path, capsys):
    derive_templates_main(["--out", str(tmp_path / "templates.json")])
    assert (tmp_path / "templates.json").read_text() == TEMPLATES_PATH.read_text()
    assert "11 existence, 5 counting, 16 contains" in capsys.readouterr().out


def test_every_iquad_training_question_parses_to_its_row():
    rows = 0
    for question_type, row in iquad_rows():
        object_class, container = row_classes(row)
        assert parse_question(row["question"]) == ParsedQuestion(question_type, object_class, container), row
        rows += 1
    assert rows == 76_800


def test_every_template_round_trips_for_every_class():
    for question_type, templates in load_templates().items():
        for template in templates:
            containers = IQUAD_RECEPTACLE_CLASSES if CONTAINER in template else (None,)
            for object_class in SMALL_OBJECT_CLASSES:
                for container in containers:
                    text = render(template, object_class, container)
                    assert parse_question(text) == ParsedQuestion(question_type, object_class, container)


def test_every_iquad_question_uses_a_template_whose_article_fits():
    # The generator picks only fitting templates, so it never writes "a apple".
    for _, row in iquad_rows():
        assert "a apple" not in row["question"] and "a egg" not in row["question"]
    assert template_fits("Is there an {object} in the room?", "Apple")
    assert not template_fits("Is there an {object} in the room?", "Mug")
    assert template_fits("Do we have any {objects}?", "Mug")


def test_case_spacing_final_punctuation_and_article_do_not_matter():
    assert parse_question("  is there A  MUG in the fridge ") == ParsedQuestion("contains", "Mug", "Fridge")
    assert parse_question("Is there an mug in the room?") == ParsedQuestion("existence", "Mug", None)


@pytest.mark.parametrize("text", ["", "What color is the ottoman?", "Is there a ottoman in the room?",
                                  "How many mugs are there in the fridge?", "x" * 500])
def test_other_text_is_one_line_value_error(text):
    with pytest.raises(ValueError, match="not an IQUAD question") as error:
        parse_question(text)
    assert "\n" not in str(error.value) and len(str(error.value)) < 120
