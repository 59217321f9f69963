"""Numbers, names and templates: the small rules every controller file depends on."""

from __future__ import annotations

import locale
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from olp.post.names import NameRules, NameTable
from olp.post.numbers import NonFiniteNumber, fixed, fixed_rows, fixed_rows_read, significant
from olp.post.templates import TemplateError, Templates
from olp.postprocessors.abb_rapid.language import RULES as RAPID
from olp.postprocessors.kuka_krl.language import RULES as KRL


def test_fixed_point_text():
    assert fixed(500, 3, 1) == "500.0"
    assert fixed(-150.42, 3, 1) == "-150.42"
    assert fixed(0.15, 5) == "0.15"
    assert fixed(-0.0001, 3) == "0" and fixed(-0.0, 3, 1) == "0.0"
    assert fixed(12.5, 0) == "12" and fixed(1e-9, 3) == "0"
    assert significant(100) == "100.000" and significant(2) == "2.00000" and significant(0.15) == "0.150000"


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_nan_and_inf_are_never_written(bad):
    with pytest.raises(NonFiniteNumber):
        fixed(bad, 3)
    with pytest.raises(NonFiniteNumber):
        significant(bad)


@given(st.floats(-1e6, 1e6, allow_nan=False), st.integers(0, 9))
def test_fixed_reads_back_to_the_rounded_value(value, decimals):
    text = fixed(value, decimals)
    assert "e" not in text and "," not in text
    assert abs(float(text) - value) <= 0.5 * 10.0**-decimals * (1 + 1e-9) + 1e-9 * abs(value)


@given(st.lists(st.lists(st.floats(-1e5, 1e5, allow_nan=False) | st.sampled_from([0.0, -0.0, 0.5, -0.00049, 1e-9]),
                         min_size=6, max_size=6), max_size=20),
       st.sampled_from([((3, 3, 3, 4, 4, 4), (1,) * 6), ((6,) * 6, (0,) * 6), ((4, 4, 2, 2, 0, 0), (2, 2, 2, 2, 0, 0)),
                        ((3,) * 6, (3,) * 6), ((5, 5, 5, 1, 1, 1), (1, 1, 1, 1, 1, 1)),
                        ((9, 12, 0, 7, 2, 10), (0, 3, 0, 7, 1, 2))]))
def test_fixed_rows_is_fixed_of_every_value(rows, decimals):
    """The bulk form the posts write points with gives fixed()'s text for every number."""
    places, least = decimals
    expected = [tuple(fixed(v, d, m) for v, d, m in zip(row, places, least)) for row in rows]
    assert fixed_rows(rows, places, least) == expected
    texts, numbers = fixed_rows_read(rows, places, least)  # and the numbers are what a reader gets
    assert texts == expected
    read = [[float(t) for t in row] for row in expected]
    assert all(math.copysign(1, a) == math.copysign(1, b) and a == b
               for got, want in zip(numbers.tolist(), read) for a, b in zip(got, want))


def test_fixed_rows_at_ties_and_limits():
    """Halves (exact in binary: round half even), values next to them, large and tiny ones."""
    rows = [[0.0625, 0.125, 2.5, -0.0005, 1.0005, 0.49999999999],
            [1e12, -1e12, 123456.78951, 5e-324, -2.675, 0.3],
            [-0.0, 0.0, 1e-7, -1e-7, 999.9995, 9.9995]]
    for places, least in (((3, 3, 3, 4, 4, 4), (1,) * 6), ((2, 2, 0, 3, 2, 1), (0, 1, 0, 3, 0, 1)), ((6,) * 6, (0,) * 6)):
        expected = [tuple(fixed(v, d, m) for v, d, m in zip(row, places, least)) for row in rows]
        texts, numbers = fixed_rows_read(rows, places, least)
        assert texts == expected and fixed_rows(rows, places, least) == expected
        assert numbers.tolist() == [[float(t) for t in row] for row in expected]


def test_numbers_ignore_the_locale():
    for name in ("de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8"):
        try:
            old = locale.setlocale(locale.LC_ALL, name)
        except locale.Error:
            continue
        try:
            assert fixed(1234.5, 2) == "1234.5" and significant(0.5) == "0.500000"
        finally:
            locale.setlocale(locale.LC_ALL, "C")
        return
    pytest.skip("no decimal-comma locale installed")


def test_names_respect_each_languages_length_and_reserved_words():
    krl, rapid = NameTable(KRL), NameTable(RAPID)
    long = "a_very_long_point_name_for_the_second_seam"
    assert krl.name(long, "point", ("X", "F")) == long[:23]  # X + 23 = 24 characters
    assert rapid.name(long, "point") == long[:32]
    assert krl.name("END", "point") == "END_1" and krl.name("home", "point", ("X", "F")) == "home_1"  # XHOME
    assert rapid.name("MoveL", "point") == "MoveL_1" and rapid.name("z10", "point") == "z10_1"
    assert rapid.name("_hidden", "point") == "p_hidden" and krl.name("1st", "point") == "P1st"


def test_names_with_other_letters_or_several_prefixes():
    krl = NameTable(KRL)
    assert krl.name("Pünkt", "point", ("X", "F")) == "P_nkt" and krl.name("9", "point") == "P9"
    assert krl.name("a", "point", ("X", "F", "L")) == "a" and not krl.is_free("La")
    assert krl.name("XA", "point") == "XA_1"  # XA is taken as the X form of point a
    rapid = NameTable(RAPID)
    assert rapid.name("_x", "point") == "p_x" and rapid.name("Ωmega", "point") == "p_mega"


def test_names_are_unique_case_insensitively_and_stable():
    table = NameTable(NameRules(8))
    first = table.name("Pallet_position_1", "point")
    second = table.name("pallet_position_2", "point")
    assert first == "Pallet_p" and second == "pallet_1" and table.name("Pallet_position_1", "point") == first
    assert table.name("PALLET_P", "point") == "PALLET_2"
    assert [r[2] for r in table.renamed()] == ["Pallet_p", "pallet_1", "PALLET_2"]


@given(st.lists(st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,40}", fullmatch=True), max_size=30))
def test_any_names_become_valid_unique_identifiers(names):
    for rules in (KRL, RAPID):
        table = NameTable(rules)
        given_names = [table.name(n, "point") for n in names]
        distinct = {n for n in names}
        written = {table.name(n, "point").upper() for n in distinct}
        assert len(written) == len(distinct)
        for name in given_names:
            assert len(name) <= rules.max_length and name.upper() not in rules.reserved
            assert name[0].isalpha() or (name[0] == "_" and not rules.first_letter)


def test_templates_render_and_explain_mistakes():
    templates = Templates({"move": "LIN @target@approx"}, {"move": "LIN @target ; @@ olp"})
    assert templates.render("move", target="P1", approx="") == "LIN P1 ; @ olp"
    with pytest.raises(TemplateError, match="no template 'nope'"):
        Templates({"move": ""}, {"nope": ""})
    with pytest.raises(TemplateError, match=r"uses @\{speed\}.*its fields are: approx, target"):
        Templates({"move": "LIN @speed"}).render("move", target="P1", approx="")


def test_templates_write_fields_as_text_and_keep_other_characters():
    templates = Templates({"one": "100 % @v", "none": "%{PE} 50%", "many": "@a,@{b}x @a @@ {c} %s"})
    assert templates.render("one", v=2.5) == "100 % 2.5"
    assert templates.render("none") == "%{PE} 50%"
    assert templates.render("many", a=1, b="B") == "1,Bx 1 @ {c} %s"
    assert templates.render("one", v=(1, 2)) == "100 % (1, 2)"  # a tuple is one value


# -- one splitter for KRL aggregates and TP argument lists (olp.post.text.split_top) -----------


@given(st.text(alphabet="ab,()[]{}\"", max_size=30))
def test_split_top_cuts_only_at_top_level_separators(text):
    from olp.post.text import split_top

    for brackets, quote in (("{([", '"'), ("(", "")):
        pieces = split_top(text, ",", brackets=brackets, quote=quote)
        assert ",".join(pieces) == text  # no blanks in the alphabet: nothing stripped, nothing lost
        closers = {"(": ")", "[": "]", "{": "}"}
        closing = {closers[b] for b in brackets}
        depth, quoted, cuts = 0, False, 0
        for ch in text:
            if quote and ch == quote:
                quoted = not quoted
            elif not quoted and ch in brackets:
                depth += 1
            elif not quoted and ch in closing:
                depth -= 1
            cuts += ch == "," and depth == 0 and not quoted
        assert len(pieces) == cuts + 1


def test_split_top_keeps_krl_aggregates_strings_and_calls_whole():
    from olp.post.text import split_top

    assert split_top(' {X 1, Y 2} , "a,b" ,F(1,2)', ",") == ["{X 1, Y 2}", '"a,b"', "F(1,2)"]
    assert split_top("1, R[2,3], (4,5)", ",", brackets="(", quote="") == ["1", "R[2", "3]", "(4,5)"]
    assert split_top("", ",") == [""]
