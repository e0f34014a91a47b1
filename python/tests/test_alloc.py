# Allocation in every mode and the exact audits from Python, checked against the C++ audit (the
# same library `twtlkit audit` runs) and against the hand-checkable facts of the instances.
import json
import threading
from fractions import Fraction

import pytest

import twtlkit


@pytest.mark.parametrize("mode", ["stochastic", "deterministic", "global"])
def test_allocation_in_each_mode_audits_valid(specs, tmp_path, mode):
    inst = specs / "case2-x1.instance.json"
    r = twtlkit.allocate(str(inst), mode=mode, certificate=True, time_limit=30)
    assert r["status"] in ("optimal", "feasible") and r["mode"] == mode and r["exactly_verified"]
    assert len(r["allocation"]) == 8 and all(len(row) == 5 for row in r["allocation"])
    # (3c) exactly: each row of exact (dyadic) entries sums to 1
    assert all(sum(row) == 1 for row in r["allocation_exact"])
    assert all(Fraction(x) == e for row, erow in zip(r["allocation"], r["allocation_exact"]) for x, e in zip(row, erow))
    # (4): the guaranteed margins are ≥ 0 and the task probabilities reach the thresholds
    assert all(m >= 0 for m in r["task_margin_lower"])
    assert all(p >= float(t) for p, t in zip(r["task_probability"], r["thresholds"]))
    if mode == "deterministic":
        assert all(x in (0, 1) for row in r["allocation"] for x in row)
    cert = tmp_path / "alloc.json"
    cert.write_text(r["certificate"])
    a = twtlkit.audit(str(cert))
    assert a["kind"] == "allocation-certificate" and a["verdict"] == "VALID" and a["valid"]
    assert [t["name"] for t in a["tasks"]] == r["tasks"] and all(t["holds"] for t in a["tasks"])
    assert [t["threshold"] for t in a["tasks"]] == r["thresholds"]
    # a tampered row is caught: robot 0's entries halved no longer sum to 1 (3c)
    doc = json.loads(r["certificate"])
    doc["allocation"][0] = [str(Fraction(x) / 2) for x in doc["allocation"][0]]
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    assert twtlkit.audit(str(bad))["verdict"] == "INVALID"


def test_modes_are_ordered(specs):
    # Every 0–1 allocation is a stochastic one: the global optimum ≥ the deterministic optimum, and
    # `allocate`'s stochastic answer is never below the deterministic one (README, issue 12).
    inst = specs / "case2-x1.instance.json"
    det = twtlkit.allocate(inst, mode="deterministic")["objective"]
    glob = twtlkit.allocate(inst, mode="global", time_limit=30)
    sto = twtlkit.allocate(inst, mode="stochastic")["objective"]
    assert glob["objective"] >= det - 1e-9 and sto >= det - 1e-9
    assert glob["upper_bound"] >= glob["objective"] - 1e-9


def test_instance_as_a_dict_and_threshold_expectations(tmp_path):
    # One robot, one task: V = (1, 0) puts it on the task; 1 − (1 − 1·L) = L = 1/4 ≥ threshold 1/5.
    inst = {"name": "one", "tasks": [{"name": "t", "threshold": Fraction(1, 5)}], "robots": ["r"],
            "value": [[1, 0]], "lower_bound": [["0.25"]]}
    r = twtlkit.allocate(inst, mode="deterministic", certificate=True)
    assert r["allocation_exact"] == [[1, 0]] and r["thresholds"] == [Fraction(1, 5)]
    a = twtlkit.audit(r["certificate"])
    assert a["verdict"] in ("VALID", "VALID-UNBOUND") and a["tasks"][0]["margin"] == pytest.approx(0.05)
    assert a["tasks"][0]["margin_exact"] == Fraction(1, 4) - Fraction(1, 5)  # exactly
    # the auditor's own threshold above the certificate's: INVALID
    assert twtlkit.audit(r["certificate"], expect_thresholds={"t": "0.3"})["verdict"] == "INVALID"
    assert twtlkit.audit(r["certificate"], expect_thresholds={"t": Fraction(1, 5)})["verdict"] != "INVALID"
    # infeasible: L = 1/4 < threshold 1/2
    inst["tasks"][0]["threshold"] = 0.5
    bad = twtlkit.allocate(inst, mode="deterministic")
    assert bad["status"] == "infeasible" and bad["infeasibility"]["unreachable"] == ["t"] and bad["certificate"] is None


def test_bad_instance_and_certificate_raise_spec_error(tmp_path):
    with pytest.raises(twtlkit.SpecError, match=r"lower_bound\[0\]\[0\]"):
        twtlkit.allocate({"name": "x", "tasks": [{"name": "t", "threshold": 0.5}], "robots": ["r"],
                          "value": [[1, 0]], "lower_bound": [[1.5]]})
    with pytest.raises(twtlkit.SpecError, match="not a certificate"):
        twtlkit.audit('{"hello": 1}')


@pytest.mark.parametrize("mode", ["deterministic", "stochastic", "global"])
def test_allocation_from_threads(specs, mode):
    # The solve releases the GIL, so threads solve at once: the results must be those of a call on
    # the main thread (Cbc's driver is not reentrant and Ipopt's MUMPS not thread-safe: the library
    # serializes both). Repeated, since a race shows only now and then.
    inst = str(specs / "case2-x1.instance.json")
    want = twtlkit.allocate(inst, mode=mode, time_limit=30)
    for _ in range(4):
        results = [None] * 3

        def work(i):
            r = twtlkit.allocate(inst, mode=mode, time_limit=30)
            results[i] = (r["status"], r["allocation"], r["objective"], r["exactly_verified"])

        threads = [threading.Thread(target=work, args=(i,)) for i in range(len(results))]
        for t in threads:
            t.start()
        for t in threads:
            t.join(300)
        for got in results:
            assert got is not None and got[0] == want["status"] and got[3]
            # Deterministic: Cbc proves the optimum, so every thread has the same answer. (The other
            # modes have wall-time budgets — the 0–1 start's 0.25 s, the gap search — so their
            # incumbents may differ under load.)
            if mode == "deterministic":
                assert got[1] == want["allocation"] and got[2] == want["objective"]
