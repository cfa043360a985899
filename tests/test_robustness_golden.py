"""The robustness study's numbers held fixed: a tiny design (three inputs varied, N = 2: 10 input
sets, 33 runs of the paper's 3 s with its analysis) gives the report recorded in
golden/robustness_tiny.json, and every run's figures bit for bit (as the store writes them,
``repr`` of each float).  The record was made before the study was made faster; a change of
the physics or of the analysis that is meant to move the numbers regenerates it:

    PYTHONPATH=. python tests/test_robustness_golden.py
"""
import csv
import json
import sys
from pathlib import Path

from harness import robustness as rob

GOLDEN = Path(__file__).parent / "golden" / "robustness_tiny.json"
#: held at the paper's values: the three inputs that move the figures least
FIXED = ("rotor_mass", "radial_load", "speed_rpm")


def tiny_study(out: Path) -> dict:
    """The study's runs (the stored rows, sorted) and its report's numbers."""
    doc = rob.run_robustness(out, samples=2, workers=1, inputs=rob.fixed_inputs(FIXED), progress=False,
                             figure=False)
    with open(out / "samples" / "sweep.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], sorted(rows[1:], key=lambda r: (int(r[0]), int(r[1])))
    return {"header": header, "runs": body, "cases": doc["cases"], "claims": doc["claims"]}


def test_a_tiny_study_gives_the_recorded_report_bit_for_bit(tmp_path):
    expected = json.loads(GOLDEN.read_text())
    got = json.loads(json.dumps(tiny_study(tmp_path)))        # as the record holds it
    assert got["header"] == expected["header"]
    assert len(got["runs"]) == len(expected["runs"]) == 3 + 3 * 10
    for ours, recorded in zip(got["runs"], expected["runs"]):
        assert ours == recorded, (ours[:2], [(h, a, b) for h, a, b in zip(got["header"], ours, recorded) if a != b])
    for n in ("9", "10", "11"):
        assert got["cases"][n] == expected["cases"][n], n
    assert got["claims"] == expected["claims"]


if __name__ == "__main__":
    import tempfile
    with tempfile.TemporaryDirectory() as out:
        GOLDEN.write_text(json.dumps(tiny_study(Path(out)), indent=1) + "\n")
    print(f"wrote {GOLDEN}", file=sys.stderr)
