"""Malformed scenario files and arguments (issue 15, item 6): every one is refused with exit 2 and
`file: key: reason`, never a traceback, and nothing is written or started.

The mutants are invalid by construction (each breaks a rule of docs/scenarios.md), so a mutant that
gets as far as starting a node is a hole in the validation: the in-process runs make starting one
fail the test.  A few go through the real command line too."""
from __future__ import annotations

import pytest
import yaml

from harness import REPO
from mutants import MUTANTS


def test_there_are_enough_mutants():
    assert len(MUTANTS) >= 300, len(MUTANTS)


def test_every_mutant_is_refused_before_anything_starts(tmp_path, monkeypatch, capsys):
    from lc_run import highway as launch

    def no_start(*a, **k):
        raise AssertionError("a malformed scenario got as far as starting a node")
    monkeypatch.setattr(launch.Graph, "start", no_start)
    monkeypatch.setattr(launch, "claim_domain", no_start)
    failures = []
    for i, (label, data) in enumerate(MUTANTS):
        f = tmp_path / f"m{i:04d}.yaml"
        f.write_bytes(data)
        out = tmp_path / f"out{i:04d}"
        code = launch.main(["--scenario", str(f), "--out", str(out), "--quiet"])
        err = capsys.readouterr().err
        if code != 2 or str(f) not in err or "Traceback" in err or out.exists():
            failures.append(f"{label}: exit {code}, {err.strip()[:300]!r}")
    assert not failures, f"{len(failures)} of {len(MUTANTS)}:\n" + "\n".join(failures[:20])


@pytest.mark.parametrize("name", ["thesis_event3", "follow_short", "cut_in"])
def test_a_complex_key_and_an_impossible_final_lane_are_bad_input(name, tmp_path, monkeypatch, capsys):
    """Issue 27: ``? [a, b]`` appended to a catalogue file ended in a Python traceback (exit 1); ``expect:
    {final_lane: 2}`` on a 2-lane road ran the whole scenario, wrote the run and ended exit 1.  Both are bad input:
    exit 2, the file and the key named, nothing written, nothing started."""
    from lc_run import highway

    def no_start(*a, **k):
        raise AssertionError("a malformed scenario got as far as starting a node")
    monkeypatch.setattr(highway.Graph, "start", no_start)
    monkeypatch.setattr(highway, "claim_domain", no_start)
    text = (REPO / "bringup" / "scenarios" / f"{name}.yaml").read_text()
    doc = yaml.safe_load(text)
    cases = {"complex": (text + "\n? [a, b]\n: 1\n", "<yaml>: not valid YAML: a mapping key must be a plain scalar"),
             "lane": (yaml.safe_dump({**doc, "expect": {"final_lane": doc["road"]["lanes"]}}),
                      f"expect.final_lane: {doc['road']['lanes']}: the road has {doc['road']['lanes']} lanes")}
    for label, (body, says) in cases.items():
        f = tmp_path / f"{label}.yaml"
        f.write_text(body)
        out = tmp_path / f"out-{label}"
        code = highway.main(["--scenario", str(f), "--out", str(out), "--quiet"])
        err = capsys.readouterr().err
        assert code == 2 and f"{f}: {says}" in err and "Traceback" not in err and not out.exists(), (label, err)

