"""Property-based testing of a floating-point classifier with csgen as the oracle.

`float_cf` is the kind of code people write: one link against a polygon,
touching decided with a tolerance. The property every such classifier
should have (issue 14): wherever every predicate it evaluates is farther
than BAND = 1e-9 from zero, it agrees with csgen's exact classification;
where some predicate is within BAND it says "uncertain".

The planted bug is the classic one: the touching tolerance (TOUCH, 1e-6)
is larger than the band in which the code admits it cannot decide. A chain
end 1e-7 from a corner of A is then "in contact" for the float code and
not for the exact one. Hypothesis finds such a configuration near a vertex
of A and shrinks it; `test_the_correct_classifier_has_the_property` shows
the same code with TOUCH = BAND passing.

Run: PYTHONPATH=build/python python3 -m pytest examples/python
"""

import math
import os

from hypothesis import HealthCheck, find, given, settings, strategies as st

import csgen

SOURCE = os.environ.get("CSGEN_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCENE = csgen.load_scene(os.path.join(SOURCE, "scenes", "segment_triangle.json"))
POLYGON = [(0.0, 0.0), (6.0, 0.0), (2.0, 3.0)]  # the scene's triangle A, counter-clockwise
LINK = 2.5
BAND = 1e-9

UNCERTAIN = "uncertain"


def float_cf(v0, v1, touch):
    """The float classifier: the set of PCs ("A-element-B-element", as csgen
    names them), "uncertain", or "penetrates"."""
    m = len(POLYGON)
    pcs = set()
    near_zero = False

    def dist_point_segment(p, a, b):
        ax, ay = a
        bx, by = b
        dx, dy = bx - ax, by - ay
        t = ((p[0] - ax) * dx + (p[1] - ay) * dy) / (dx * dx + dy * dy)
        t = min(1.0, max(0.0, t))
        return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy), t

    for j, p in enumerate((v0, v1)):
        for i, a in enumerate(POLYGON):
            d = math.hypot(p[0] - a[0], p[1] - a[1])
            near_zero |= d < BAND
            if d < touch:
                pcs.add(f"v{i}-v{j}")
        for i in range(m):
            d, t = dist_point_segment(p, POLYGON[i], POLYGON[(i + 1) % m])
            near_zero |= d < BAND
            if d < touch and 0 < t < 1:
                pcs.add(f"e{i}-v{j}")
    for i, a in enumerate(POLYGON):
        d, t = dist_point_segment(a, v0, v1)
        near_zero |= d < BAND
        if d < touch and 0 < t < 1:
            pcs.add(f"v{i}-e0")
    if near_zero:
        return UNCERTAIN
    # Penetration: a chain vertex strictly inside A (both ends are checked;
    # a link of length 2.5 cannot cross this triangle's corner without an end
    # inside when the end is within 1e-5 of the corner, as generated below).
    for p in (v0, v1):
        inside = all((POLYGON[(i + 1) % m][0] - POLYGON[i][0]) * (p[1] - POLYGON[i][1])
                     - (POLYGON[(i + 1) % m][1] - POLYGON[i][1]) * (p[0] - POLYGON[i][0]) > 0 for i in range(m))
        if inside:
            return "penetrates"
    return frozenset(pcs)


def exact_cf(v0, v1):
    # The points as drawn (their link length is a float, not exactly 2.5).
    c = csgen.classify(SCENE, [v0, v1], check_lengths=False)
    return frozenset(c["cf"]) if c["free"] else "penetrates"


# The chain's end near a corner of A, the link pointing away from A along
# the corner's outer bisector (turned by up to 30 degrees).
@st.composite
def near_a_corner(draw):
    i = draw(st.integers(0, 2))
    a = POLYGON[i]
    prev, nxt = POLYGON[i - 1], POLYGON[(i + 1) % 3]
    out = (2 * a[0] - prev[0] - nxt[0], 2 * a[1] - prev[1] - nxt[1])
    angle = math.atan2(out[1], out[0]) + draw(st.floats(-0.5, 0.5))
    dx = draw(st.floats(-1e-5, 1e-5))
    dy = draw(st.floats(-1e-5, 1e-5))
    v0 = (a[0] + dx, a[1] + dy)
    v1 = (v0[0] + LINK * math.cos(angle), v0[1] + LINK * math.sin(angle))
    return v0, v1


def disagrees(config, touch):
    got = float_cf(*config, touch)
    return got != UNCERTAIN and got != exact_cf(*config)


def test_hypothesis_finds_the_planted_bug_near_a_vertex_and_shrinks_it():
    example = find(near_a_corner(), lambda c: disagrees(c, touch=1e-6),
                   settings=settings(database=None, derandomize=True, max_examples=2000))
    v0, _ = example
    corner = min(math.hypot(v0[0] - a[0], v0[1] - a[1]) for a in POLYGON)
    # The disagreement: the end is outside the band but inside the touching
    # tolerance of a corner; the float code says v-v contact, csgen says no
    # contact (or that the end is inside A).
    assert BAND <= corner < 1e-6
    assert any(pc.endswith("-v0") for pc in float_cf(*example, 1e-6))
    assert exact_cf(*example) != float_cf(*example, 1e-6)
    print(f"shrunk counterexample: v0 = {v0!r}, {corner:.3g} from a corner of A")


@settings(derandomize=True, max_examples=300, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(near_a_corner())
def test_the_correct_classifier_has_the_property(config):
    got = float_cf(*config, touch=BAND)
    if got != UNCERTAIN:
        assert got == exact_cf(*config)
