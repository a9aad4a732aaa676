"""The paper's Fig. 3 form (an ingredient list on a state word, ``S<TAB>sweetened tea<TAB>{ tea, sugar }``):
``--state`` names that word under the rule that compares it, and a rule that drops it says which
objects it merged."""
from __future__ import annotations

from conftest import need_shared, run_cli

from foon_opt.goals import narrow, separating
from foon_opt.io.text import parse_lines

# two tea cups: one before stirring, one after, told apart only by the word of their {..} line
FIG3 = ("//\nO\ttea cup\t0\nS\tunsweetened tea\t{ tea, sugar }\nO\tspoon\t1\nS\tclean\nM\tstir\tAssumed\n"
        "O\ttea\t0\nS\tsweetened tea\nO\ttea cup\t0\nS\tsweetened tea\t{ tea, sugar }\nO\tspoon\t1\nS\tdirty\n//\n")


def cups(identity=None):
    unit, = parse_lines(FIG3, "fig3.txt", identity=identity).units
    return [unit.inputs[0], unit.outputs[1]]


def test_state_names_the_word_of_a_list_under_the_official_rule():
    before, after = cups()
    assert [o.describe() for o in narrow([before, after], ["Sweetened tea"], None)] == [after.describe()]
    assert narrow([before, after], ["unsweetened tea"], None) == [before]
    # --state tells them apart, so the ambiguity names it (it said --state could not)
    assert separating([before, after]) == {"narrowing": ("--state",), "differ": ""}


def test_course_rule_drops_the_word():
    before, after = cups("course")
    assert before == after and before.named_states == ()


def test_retrieve_picks_the_cup_by_its_word(tmp_path, capsys):
    f = tmp_path / "fig3.txt"
    f.write_text(FIG3)
    rc, out, err = run_cli(capsys, "retrieve", "--foon", f, "--goal", "tea cup", "--state", "sweetened tea",
                           "--method", "ilp")
    assert rc == 0, err
    assert "goal      tea cup (sweetened tea {sugar, tea})" in out and "1. stir:" in out
    rc, out, err = run_cli(capsys, "retrieve", "--foon", f, "--goal", "tea cup", "--method", "ilp")
    assert rc == 2 and "or add --state:" in err and "cannot tell apart" not in err


def test_info_under_the_course_rule_says_what_merged(tmp_path, capsys):
    f = tmp_path / "fig3.txt"
    f.write_text(FIG3)
    rc, out, err = run_cli(capsys, "info", "--foon", f, "--identity", "course")
    assert rc == 0 and "self loop units          1" in out
    assert ("--identity course: 2 objects that the files' own rule (official) tells apart are compared as 1, "
            "since the course rule drops the word of an ingredient list") in err
    assert ("tea cup (unsweetened tea {sugar, tea}) and tea cup (sweetened tea {sugar, tea}) become "
            "tea cup (contains sugar, tea)") in err and "--identity official keeps them apart" in err
    rc, out, err = run_cli(capsys, "info", "--foon", f)
    assert rc == 0 and "self loop units          0" in out and "--identity" not in err


def test_no_merge_warning_when_the_rule_merges_nothing(capsys):
    # course-2021-10 read under the official rule: no two of its objects become one
    f = need_shared("foon", "course-2021-10", "FOON.txt")
    rc, out, err = run_cli(capsys, "info", "--foon", f, "--identity", "official")
    assert rc == 0 and "tells apart" not in err


def test_official_objects_with_two_lists_read_apart():
    # foon-111's bowl "covered {saran wrap}" then "contains {salad dressing}": the official rule
    # compares the word "covered", so the description shows it
    text = ("O\tbowl\t0\nS\tcontains\t{salad dressing}\nM\tcover\tAssumed\n"
            "O\tbowl\t0\nS\tcovered\t{saran wrap}\nS\tcontains\t{salad dressing}\n//\n")
    unit, = parse_lines(text, "f.txt", "fig3").units
    assert [o.describe() for o in (*unit.inputs, *unit.outputs)] == [
        "bowl (contains salad dressing)", "bowl (covered; contains salad dressing)"]
