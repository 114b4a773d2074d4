"""The Python module `csgen`, against the command line it mirrors.

Run by ctest (Python.Module): PYTHONPATH holds build/python, CSGEN_BINARY
the csgen executable, CSGEN_SOURCE_DIR the source tree.
"""

import json
import os
import subprocess
import tempfile
import threading
from fractions import Fraction

import pytest

import csgen

SOURCE = os.environ.get("CSGEN_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..", ".."))
BINARY = os.environ.get("CSGEN_BINARY", "csgen")
TRIANGLE = os.path.join(SOURCE, "scenes", "segment_triangle.json")


def cli_json(*args):
    return json.loads(subprocess.run([BINARY, *args], check=True, capture_output=True, text=True).stdout)


def test_scenes():
    paper = csgen.load_scene("paper")
    assert paper.links == 3 and paper.polygon_size == 3
    triangle = csgen.load_scene(TRIANGLE)
    assert triangle.name == "segment-triangle"
    built = csgen.make_scene([(0, 0), (6, 0), (2, 3)], ["2.5"], name="t")
    assert built.to_dict()["polygon"] == triangle.to_dict()["polygon"]
    assert csgen.scene_from_json(json.dumps(triangle.to_dict())).to_dict() == triangle.to_dict()


def test_bad_input_is_a_value_error_with_the_clis_message():
    with pytest.raises(ValueError, match=r"missing\.json: cannot open file"):
        csgen.load_scene("missing.json")
    t = csgen.load_scene(TRIANGLE)
    with pytest.raises(ValueError, match=r'PC "v7-e0": polygon A has no vertex v7'):
        csgen.certify(t, "{v7-e0}")
    with pytest.raises(ValueError, match=r"vertices\[0\]\[0\]: expected a number, got a bool"):
        csgen.classify(t, [(True, 0), (3, -2.5)])
    with pytest.raises(ValueError, match=r"link e0 from v0 to v1 has squared length 4"):
        csgen.classify(t, [(0, 0), (2, 0)])
    with pytest.raises(ValueError, match=r"three consecutive|collinear"):
        csgen.make_scene([(0, 0), (1, 0), (2, 0)], [1])


def test_classify_matches_the_command_line_for_every_number_type():
    # (3, 0) on the triangle's bottom edge e0, the link straight down to
    # (3, -5/2): exactly {e0-v0}, free; written four ways.
    t = csgen.load_scene(TRIANGLE)
    cli = cli_json("classify", TRIANGLE, "--vertices", "3,0 3,-5/2", "--json")
    for v in ([("3", "0"), ("3", "-5/2")], [(3, 0), (3, Fraction(-5, 2))], [(3.0, 0.0), (3.0, -2.5)], "3,0 3,-2.5"):
        got = csgen.classify(t, v)
        got["vertices"] = cli["vertices"]  # (the exact text of -5/2 is -2.5 either way)
        assert got == cli
    assert cli["cf"] == ["e0-v0"] and cli["free"] is True


def test_a_float_is_the_exact_binary_number_it_is():
    t = csgen.load_scene(TRIANGLE)
    # 0.1 is 3602879701896397 / 2^55; the points classified as given.
    c = csgen.classify(t, [(0.1, -1), (2.6, -1)], check_lengths=False)
    assert Fraction(c["vertices"][0][0]) == Fraction(0.1) != Fraction(1, 10)
    assert c["cf"] == []


def test_certify_and_transition_match_the_command_line():
    paper = csgen.load_scene("paper")
    guess = paper.to_dict()["seeds"][0]["guess"]["vertices"]
    r = csgen.certify(paper, ["v0-e0", "v1-e1", "v2-e2"], guess)
    cli = cli_json("certify", "paper", "--cf", "{v0-e0, v1-e1, v2-e2}", "--json")
    for key in ("cf", "certified", "dimension", "kind", "certificate"):
        assert r[key] == cli[key]
    assert r["certified"] and r["dimension"] == 2
    # The paper's Fig. 8: v0-e0 -> v0-v0, an arrival (category 7).
    t = csgen.transition(paper, "{v0-e0, v1-e1, v2-e2}", "{v0-v0, v1-e1, v2-e2}")
    assert t["status"] == "valid" and t["kind"] == "arrival"
    assert t["changes"].startswith("v0-e0 -> v0-v0 (category 7)")


def test_generate_then_verify_and_validate():
    t = csgen.load_scene(TRIANGLE)
    g = csgen.generate(t)
    assert g["format"] == "csgen-graph/1" and len(g["states"]) == 18
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "g.json")
        with open(path, "w") as f:
            json.dump(g, f)
        v = csgen.verify(path)
        assert v["ok"], v["failures"][:1]
        assert v["states"] == 18
        report = csgen.validate(t, path)
        assert report["summary"]["states"]["confirmed"] == 18
        assert report["summary"]["edges"]["refuted"] == 0
        # A transition's kind flipped: a refutation naming it.
        first = g["transitions"][0]
        first["kind"] = "departure" if first["kind"] == "arrival" else "arrival"
        with open(path, "w") as f:
            json.dump(g, f)
        v = csgen.verify(path)
        assert not v["ok"] and v["failures"][0]["item"].startswith("transition 0 ")
        # A certificate whose kind the checker cannot read: bad input.
        g["states"][0]["certificate"]["kind"] = "magic"
        with open(path, "w") as f:
            json.dump(g, f)
        with pytest.raises(ValueError, match=r"states\[0\]\.certificate"):
            csgen.verify(path)
    f = csgen.generate(t, float_only=True)
    assert f["generator"]["mode"] == "float-only"


def test_long_calls_release_the_gil():
    # While generate runs on another thread, this thread keeps running: with
    # the GIL held through the call it would not get a single iteration in.
    t = csgen.load_scene(TRIANGLE)
    done = threading.Event()

    def work():
        csgen.generate(t)
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    iterations = 0
    while not done.is_set():
        iterations += 1
    worker.join()
    assert iterations > 1000
