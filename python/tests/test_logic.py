# Formulas, DFAs and the monitor from Python: the values the C++ tests and the README check by hand.
import json
import random
import threading

import pytest

import twtlkit


def test_parse_facts():
    # README "check": specs/phi1.twtl, ‖φ1‖ = 3 windows of 15 + 2 = 47.
    f = twtlkit.parse("[H^1 W2]^[0,15]*[H^1 P2]^[0,15] * [H^1 O]^[0,15]")
    assert f.normalized == "[H^1 W2]^[0,15] * [H^1 P2]^[0,15] * [H^1 O]^[0,15]"
    assert f.propositions == ["O", "P2", "W2"]
    assert f.time_bound == 47
    assert len(f.windows) == 3
    assert twtlkit.parse(f.normalized) == f
    # ‖H^2 a * H^3 b‖ = 2 + 1 + 3 (concatenation adds one step)
    assert twtlkit.parse("H^2 a * H^3 b").time_bound == 6


def test_spec_error_location():
    # Same message and caret as `twtlkit check -e "[H^1 a]^[0,0]"` (README): column 9 is the window.
    with pytest.raises(twtlkit.SpecError) as info:
        twtlkit.parse("[H^1 a]^[0,0]")
    e = info.value
    assert (e.line, e.column) == (1, 9)
    assert "shorter than the time bound 1" in e.message
    assert isinstance(e, ValueError)
    assert "<formula>:1:9: error:" in str(e)
    # A syntax error on line 3 of a text given with its line
    with pytest.raises(twtlkit.SpecError) as info:
        twtlkit.parse("a & (b | ", file="f.twtl", line=3)
    assert info.value.file == "f.twtl" and info.value.line == 3 and info.value.column == 10


def test_spec_file(specs, tmp_path):
    formulas = twtlkit.parse_spec_file(specs / "phi1.twtl")
    assert [f.time_bound for f in formulas] == [47]
    bad = tmp_path / "bad.twtl"
    bad.write_text("# two lines\nH^1 a\n[H^1 b]^[2,1]\n")
    with pytest.raises(twtlkit.SpecError) as info:
        twtlkit.parse_spec_file(bad)
    assert info.value.line == 3 and len(info.value.diagnostics) == 1


def test_dfa_sizes_table2():
    # Table 2 of the paper: φ1 has 91 normal and 7 relaxed DFA states (README performance table).
    f = "[H^1 W2]^[0,15] * [H^1 P2]^[0,15] * [H^1 O]^[0,15]"
    assert twtlkit.dfa(f).num_states == 91
    assert twtlkit.dfa(f, relaxed=True).num_states == 7
    assert twtlkit.dfa(f, minimize=True).num_states == 88


def test_dfa_round_trip_through_json():
    d = twtlkit.dfa("[H^1 P]^[1,2] * [H^0 D]^[0,2]")
    assert d.kind == "normal" and d.propositions == ["D", "P"]
    text = d.to_json()
    doc = json.loads(text)
    assert set(doc) == {"formula", "kind", "propositions", "num_states", "initial", "accepting", "transitions"}
    back = twtlkit.Dfa.from_json(text)
    assert back == d
    assert back.transitions == d.transitions == doc["transitions"]
    assert back.accepting == d.accepting == doc["accepting"]
    assert d.states == list(range(doc["num_states"])) and d.initial == doc["initial"]
    r = twtlkit.dfa("[H^1 P]^[1,2] * [H^0 D]^[0,2]", relaxed=True)
    assert twtlkit.Dfa.from_json(r.to_json()) == r and r.kind == "relaxed"
    assert d.to_dot().startswith("digraph")
    assert d.to_hoa().startswith("HOA: v1")
    with pytest.raises(twtlkit.SpecError):
        twtlkit.Dfa.from_json('{"kind": "normal"}')


def test_dfa_agrees_with_monitor_on_random_words():
    # The monitor is the oracle of every automaton test: accepts(w) ⇔ w has a satisfying prefix.
    f = twtlkit.parse("[H^1 P]^[1,2] * [H^0 D]^[0,2]")
    d = twtlkit.dfa(f)
    m = d.minimize()
    rng = random.Random(13)
    for _ in range(300):
        word = [{p for p in f.propositions if rng.random() < 0.5} for _ in range(rng.randint(0, 8))]
        sat = twtlkit.monitor(f, word)["verdict"] == "satisfied"
        assert d.accepts(word) == sat == m.accepts(word)
    assert m.equivalent(d)


def test_monitor_readme_example():
    # README: printf 'P\nP\nP\nD\n' | twtlkit monitor -e "[H^1 P]^[1,2] * [H^0 D]^[0,2]" --trace -
    r = twtlkit.monitor("[H^1 P]^[1,2] * [H^0 D]^[0,2]", [{"P"}, {"P"}, {"P"}, {"D"}])
    assert r["verdict"] == "satisfied" and r["step"] == 3 and r["tau"] == 0
    assert [w["lateness"] for w in r["per_window"]] == [0, -2]
    assert twtlkit.monitor("[H^1 P]^[1,2] * [H^0 D]^[0,2]", "P\nP\nP\nD\n") == r
    v = twtlkit.monitor("[H^1 P]^[1,2]", [set(), set(), set()])
    assert v["verdict"] == "violated"
    u = twtlkit.monitor("[H^1 P]^[1,2]", [set()])
    assert u["verdict"] == "undecided" and u["step"] is None
    with pytest.raises(ValueError, match="unknown proposition 'Q'"):
        twtlkit.monitor("H^0 P", [{"Q"}])
    assert twtlkit.monitor("H^0 P", [{"Q", "P"}], ignore_unknown=True)["verdict"] == "satisfied"
    with pytest.raises(twtlkit.SpecError):
        twtlkit.monitor("H^0 P", "Q\n")


def test_dfa_from_a_thread():
    # DFA construction releases the GIL; it must work from a thread while the main thread waits.
    results = {}
    t = threading.Thread(target=lambda: results.update(n=twtlkit.dfa("[H^2 a]^[0,30] * [H^1 b]^[0,20]").num_states))
    t.start()
    t.join(120)
    assert results["n"] == twtlkit.dfa("[H^2 a]^[0,30] * [H^1 b]^[0,20]").num_states > 0
