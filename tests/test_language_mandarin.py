"""Mandarin parser rules for the way Whisper writes spoken commands (punctuation, unread words)."""

from __future__ import annotations

import pytest

from saygrasp.language import Parser


@pytest.fixture(scope="module")
def parser(library):
    return Parser(library)


def _zh(parser, text):
    return parser.parse(text, language="zh")


def test_a_correction_without_commas_replaces_the_object(parser):
    for text in ("拿起苹果不对香蕉", "拿起苹果，不对，香蕉", "拿起苹果我是说香蕉"):
        c = _zh(parser, text)
        assert (c.status, c.action, c.target.object_name) == ("ok", "pick", "banana"), (text, c.message)


def test_list_comma_is_no_clause_boundary(parser):
    c = _zh(parser, "拿起绿色苹果左边的黄色、香蕉")
    assert c.status == "ok" and c.target.object_name == "banana" and c.target.colours == ("yellow",)
    assert c.relation is not None and c.relation.kind == "left_of" and c.relation.reference.object_name == "apple"
    assert _zh(parser, "拿起苹果、香蕉").status == "ambiguous"  # two objects are still two


def test_ba_pick_then_give_is_give(parser):
    c = _zh(parser, "把红色的杯子拿出来给我")
    assert c.status == "ok" and c.action == "give" and c.destination is not None and c.destination.kind == "near"
    assert _zh(parser, "把红色的杯子拿起来").action == "pick"


def test_unread_reference_before_a_relation_is_an_unknown_object(parser):
    # jieba splits the unknown word into characters; it was the reference, not nothing.
    c = _zh(parser, "把苹果放在茶湖旁边")
    assert c.status == "rejected" and "茶湖" in c.message
    assert _zh(parser, "把苹果放在盘子旁边").status == "ok"


def test_unknown_noun_before_de_and_an_object_describes_it(parser):
    c = _zh(parser, "拿起瓶子旁边那个颜色的易拉罐")
    assert c.status == "ok" and c.target.object_name == "can" and c.relation.reference.object_name == "bottle"
    assert _zh(parser, "拿起锤子").status == "rejected"
    assert _zh(parser, "给我一个茶壶").status == "rejected"


def test_on_the_table_alone_picks_out_no_object(parser):
    # Everything stands on the table: "把桌子上的" names nothing (Whisper's reading of noise).
    assert _zh(parser, "然后把桌子上的轻轻轻轻轻轻").status == "rejected"
    c = _zh(parser, "拿起碗旁边的")
    assert c.status == "ok" and c.relation.kind == "near" and c.relation.reference.object_name == "bowl"


def test_a_second_object_offered_but_not_understood_is_asked_about(parser):
    c = _zh(parser, "拿起盘子或者外")
    assert c.status == "ambiguous" and "盘子" in c.message
    assert _zh(parser, "拿起苹果和").status == "ambiguous"
    assert _zh(parser, "拿起盘子").status == "ok"


def test_in_an_object_that_holds_nothing_is_asked_about_in_mandarin(parser):
    c = parser.parse("把香蕉放进苹果里", "zh")
    assert c.status == "ambiguous" and "放在哪里" in c.message, c
    c = parser.parse("拿起苹果里的香蕉", "zh")
    assert c.status == "ambiguous" and "香蕉和苹果" in c.message, c
    for text in ("把勺子放进碗里", "拿起碗里的橙子"):
        assert parser.parse(text, "zh").status == "ok", text
