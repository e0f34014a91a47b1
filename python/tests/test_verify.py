# Interval models, robust reachability, scenarios and static bounds from Python, checked against
# hand-computed values (the same as tests/cli/cli_verify.cmake and tests/verify/interchange_test.cpp)
# and against the CLI.
import json
import os
import subprocess
import threading
import time
from fractions import Fraction

import numpy as np
import pytest

import twtlkit

# specs/tiny.idtmc.json, min quantifier (nature puts the least mass on the goal):
# V1(s0) = 1/2; V1(s1) = 1/5; V2(s0) = 1/2 + 1/2·1/5 = 3/5; V2(s1) = 1/5 + 4/5·1/5 = 9/25;
# V3(s0) = 1/2 + 1/2·9/25 = 17/25.
TINY_EXACT = [Fraction(0), Fraction(1, 2), Fraction(3, 5), Fraction(17, 25)]
TINY_ROWS = [("s0", "goal", "1/2", "0.7"), ("s0", "s1", 0.3, Fraction(1, 2)), ("s1", "goal", "0.2", "0.4"),
             ("s1", "s1", "0.6", "0.8"), ("goal", "goal", 1, 1)]


def check_tiny(r):
    assert r["exact"] == TINY_EXACT
    for lb, e in zip(r["lower_bound"], TINY_EXACT):
        assert Fraction(lb) <= e and float(e) - lb < 1e-15  # sound and tight
    # printed rounded down: 0.6 and 0.68 are not doubles
    assert r["lower_bound_text"][:2] == ["0", "0.5"]
    assert r["lower_bound_text"][2].startswith("0.5999") and r["lower_bound_text"][3].startswith("0.6799")
    assert r["guarantee"] == "sound lower bound" and r["quantifier"] == "min"


def test_tiny_model_file(specs):
    m = twtlkit.load_model(specs / "tiny.idtmc.json")
    assert (m.type, m.num_states, m.initial, m.goal) == ("idtmc", 3, "s0", ["goal"])
    check_tiny(twtlkit.robust_reachability(m, [0, 1, 2, 3], exact=True))
    lows = {(t["from"], t["to"]): t["lower"] for t in m.transitions}
    assert lows[("s0", "s1")] == Fraction(3, 10)  # the JSON number 0.3 is read as 3/10, not its double


def test_tiny_model_from_python_and_numpy():
    m = twtlkit.model_from_data("idtmc", ["s0", "s1", "goal"], "s0", ["goal"], TINY_ROWS)
    check_tiny(twtlkit.robust_reachability(m, [0, 1, 2, 3], exact=True))
    lo = np.array([[0, 0.3, 0.5], [0, 0.6, 0.2], [0, 0, 1]])
    hi = np.array([[0, 0.5, 0.7], [0, 0.8, 0.4], [0, 0, 1]])
    a = twtlkit.model_from_arrays(lo, hi, goal=[2], initial=0, states=["s0", "s1", "goal"])
    check_tiny(twtlkit.robust_reachability(a, [0, 1, 2, 3], exact=True))
    # all states: V2(s1) = 9/25
    r = twtlkit.robust_reachability(a, [2], exact=True, all_states=True)
    assert r["states"] == ["s0", "s1", "goal"] and r["state_exact"][0] == [Fraction(3, 5), Fraction(9, 25), 1]


def test_imdp_from_arrays_maxmin():
    # Two actions in s0: a0 reaches the goal with [1/4, 1/2], a1 with exactly 1/3; maxmin picks a1 (1/3 > 1/4).
    lo = np.zeros((3, 2, 3))
    hi = np.zeros((3, 2, 3))
    lo[0, 0] = [0, 0.5, 0.25]
    hi[0, 0] = [0, 0.75, 0.5]
    lo[0, 1] = [0, 2 / 3, 1 / 3]
    hi[0, 1] = [0, 2 / 3, 1 / 3]
    lo[1, 0, 1] = hi[1, 0, 1] = 1
    lo[2, 0, 2] = hi[2, 0, 2] = 1
    m = twtlkit.model_from_data("imdp", ["s0", "sink", "goal"], "s0", ["goal"],
                                [("s0", "a0", "sink", "1/2", "3/4"), ("s0", "a0", "goal", "1/4", "1/2"),
                                 ("s0", "a1", "sink", "2/3", "2/3"), ("s0", "a1", "goal", "1/3", "1/3"),
                                 ("sink", "stay", "sink", 1, 1), ("goal", "stay", "goal", 1, 1)])
    r = twtlkit.robust_reachability(m, [1], exact=True)
    assert r["quantifier"] == "maxmin" and r["exact"] == [Fraction(1, 3)]
    assert twtlkit.robust_reachability(m, [1], exact=True, quantifier="minmin")["exact"] == [Fraction(1, 4)]
    assert twtlkit.robust_reachability(m, [1], exact=True, quantifier="maxmax")["exact"] == [Fraction(1, 2)]


def test_bad_models_raise_spec_error(specs, tmp_path):
    with pytest.raises(twtlkit.SpecError, match="exceeds 1"):
        twtlkit.model_from_data("idtmc", ["a", "g"], "a", ["g"], [("a", "g", "0.7", "0.8"), ("a", "a", "0.5", "0.6"),
                                                                  ("g", "g", 1, 1)])
    bad = tmp_path / "bad.json"
    bad.write_text('{"model_type": "idtmc",\n "states": ["a"],\n "initial": "b", "goal": [], "transitions": []}')
    with pytest.raises(twtlkit.SpecError) as info:
        twtlkit.load_model(bad)
    assert info.value.line == 3 and info.value.column > 0
    with pytest.raises(FileNotFoundError):
        twtlkit.load_model(tmp_path / "missing.json")


def test_tiny_probability_keeps_its_digits():
    # A lower bound below 1e-12 (issue 13 §5): 1e-13 · 1e-2 over two steps, printed in scientific
    # notation with 17 significant digits, never above the exact value.
    m = twtlkit.model_from_data("idtmc", ["a", "b", "g", "sink"], "a", ["g"],
                                [("a", "b", "1e-6", "1e-6"), ("a", "sink", "0.999999", "0.999999"),
                                 ("b", "g", "1e-7", "1e-7"), ("b", "sink", "0.9999999", "0.9999999"),
                                 ("g", "g", 1, 1), ("sink", "sink", 1, 1)])
    r = twtlkit.robust_reachability(m, [2], exact=True)
    assert r["exact"] == [Fraction(1, 10**13)]
    text = r["lower_bound_text"][0]
    assert "e-" in text and Fraction(text) <= Fraction(1, 10**13)
    mantissa = text.split("e")[0].replace(".", "").lstrip("0")
    assert len(mantissa) >= 15 or Fraction(text) == Fraction(1, 10**13)


def test_drn_matches_json(specs, tmp_path):
    cli = os.environ.get("TWTLKIT_CLI")
    if not cli:
        pytest.skip("TWTLKIT_CLI not set (ctest sets it)")
    drn = tmp_path / "tiny.drn"
    subprocess.run([cli, "export", "drn", str(specs / "tiny.idtmc.json"), "-o", str(drn)], check=True)
    check_tiny(twtlkit.robust_reachability(twtlkit.load_model(drn), [0, 1, 2, 3], exact=True))


def test_scenario_and_static_bounds_match_the_cli(specs):
    sc = twtlkit.load_scenario(specs / "paper-case1.yaml")
    assert len(sc.robots) == 8 and [t["name"] for t in sc.tasks] == ["phi1", "phi2", "phi3", "phi4"]
    b = twtlkit.static_bounds(sc, robots=["r1", "r5"], numpy=True)
    assert b["horizon"] == sc.episode_length and "never above" in b["guarantee"]
    assert b["pi_eps_array"].shape == (2, 4) and b["robust_optimal_array"].shape == (2, 4)
    # the robust-optimal value is the best any policy can certify: ≥ π^ε's bound
    assert (b["robust_optimal_array"] >= b["pi_eps_array"]).all()
    assert ((b["pi_eps_array"] > 0) & (b["pi_eps_array"] <= 1)).all()
    cli = os.environ.get("TWTLKIT_CLI")
    if cli:
        out = subprocess.run([cli, "bound", str(specs / "paper-case1.yaml"), "--robot", "r1", "r5", "--format", "json"],
                             check=True, capture_output=True, text=True).stdout
        for row in json.loads(out)["bounds"]:
            i, k = b["robots"].index(row["robot"]), b["tasks"].index(row["task"])
            # the CLI prints 17 significant digits rounded down: within one part in 1e16 below
            for key in ("pi_eps", "robust_optimal"):
                v = b[key + "_array"][i, k]
                assert row["cells"][0][key] <= v and v - row["cells"][0][key] <= 1e-16 * max(v, 1e-300) * 10


def test_static_bounds_all_cells_grid_and_certificate(specs, tmp_path):
    sc = twtlkit.load_scenario(specs / "paper-case1.yaml")
    b = twtlkit.static_bounds(sc, robots=["r1"], tasks=["phi1"], start="all", policy="pi-eps",
                              certificate=True, numpy=True)
    a = b["pi_eps_array"]
    assert a.shape == (1, 1, sc.rows, sc.cols) and "robust_optimal_array" not in b
    r, c = sc.robots[0]["start"]
    assert a[0, 0, r, c] == twtlkit.static_bounds(sc, robots=["r1"], tasks=["phi1"], policy="pi-eps")["bounds"][0]["pi_eps"][0]
    assert np.isnan(a).any() and not np.isnan(a).all()  # restricted cells have no bound
    cert = tmp_path / "bounds.json"
    cert.write_text(b["certificate"])
    report = twtlkit.audit(str(cert), sources=[specs / "paper-case1.yaml"])
    assert report["verdict"] == "VALID" and report["model_rederived"]
    assert all(c["holds"] and c["claimed"] <= c["exact"] for c in report["claims"])
    assert len(report["claims"]) == int((~np.isnan(a)).sum())


def test_bad_scenario_is_located(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\ngrid:\n  - \"..\"\nrobots: 3\n")
    with pytest.raises(twtlkit.SpecError) as info:
        twtlkit.load_scenario(bad)
    assert info.value.file == str(bad) and info.value.line > 0


def big_model(n=20000):
    # A lazy random walk on a cycle of n states with interval slips; the goal is state 0.
    rows = [("s0", "s0", 1, 1)]
    for i in range(1, n):
        rows += [(f"s{i}", f"s{(i + 1) % n}", "0.3", "0.5"), (f"s{i}", f"s{i - 1}", "0.3", "0.5"),
                 (f"s{i}", f"s{i}", "0.1", "0.3")]
    return twtlkit.model_from_data("idtmc", [f"s{i}" for i in range(n)], "s1", ["s0"], rows)


def test_gil_is_released_during_reachability():
    # While a thread is inside the C++ backward induction, the main thread runs Python. The progress
    # callback is a builtin (dict.__setitem__), so no Python bytecode runs in the worker during the
    # call: had the call kept the GIL, the main thread could read `calls` only after it returned
    # (all H entries present). Seeing 0 < len(calls) < H proves it ran meanwhile — no timing is
    # asserted; the attempts only give a busy machine more chances to schedule the main thread.
    m = big_model()
    horizon = 400
    for attempt in range(5):
        calls = {}
        result = {}
        t = threading.Thread(target=lambda: result.update(r=twtlkit.robust_reachability(
            m, [horizon], progress=calls.__setitem__)))
        t.start()
        seen = False
        while t.is_alive() and not seen:
            seen = 0 < len(calls) < horizon
            time.sleep(0.0005)
        t.join(300)
        assert len(calls) == horizon and calls[horizon] == horizon and 0 < result["r"]["lower_bound"][0] < 1
        if seen:
            return
    pytest.fail("the main thread never ran while robust_reachability was computing")
