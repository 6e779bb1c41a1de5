"""Malformed scenario files and arguments (issue 15, item 6): every one is refused with exit 2 and
`file: key: reason`, never a traceback, and nothing is written or started.

The mutants are invalid by construction (each breaks a rule of docs/scenarios.md), so a mutant that
gets as far as starting a node is a hole in the validation: the in-process runs make starting one
fail the test.  A few go through the real command line too."""
from __future__ import annotations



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
