"""Real hulls that nobody in this project drew, against their published particulars.

The meshes live in ../shared/reference-hulls (test data, not part of the project); each
test skips when its file is absent. The published figures are of the smooth hulls, so the
only difference allowed is the meshes' faceting, which the bands below state.
"""

import pytest

from conftest import make_body, reference_hull, reference_mesh
from trihydro import hydrostatics, load


def test_dtc_model_against_its_particulars():
    # DTC 14 000 TEU container ship, model scale 1:59.407 (el Moctar, Shigunov & Zorn,
    # Ship Technology Research 59(3), 2012): full-scale displacement volume 173 467 m³
    # and wetted surface 22 032 m² (without rudder) at T = 14.5 m; C_B = 0.661 on
    # L_pp = 355 m and B = 51 m.
    body = make_body(reference_mesh("DTC-scaled.stl.gz"), name="DTC")
    s = 59.407
    h = hydrostatics(body, draft=14.5 / s)
    assert h.volume == pytest.approx(173467.0 / s ** 3, rel=2e-3)
    assert h.wetted_area == pytest.approx(22032.0 / s ** 2, rel=2e-3)
    assert h.volume / (355.0 / s * 51.0 / s * 14.5 / s) == pytest.approx(0.661, abs=0.002)
    assert h.bwl == pytest.approx(51.0 / s, rel=2e-3)
    assert abs(h.tcb) < 1e-4 * h.bwl                       # a symmetric hull


def test_dtmb5415_against_its_particulars():
    # DTMB 5415 (the US Navy combatant of the Tokyo 2015 workshop), full scale: at
    # T = 6.15 m the displacement volume is 8424.4 m³ and the wetted surface 2972.6 m²
    # (L_pp 142 m, B 19.06 m, C_B 0.507). This mesh is coarse (3 436 triangles), so
    # faceting costs about half a per cent.
    body = load(reference_hull("dtmb5415.stl"))
    h = hydrostatics(body, draft=6.15)
    assert h.volume == pytest.approx(8424.4, rel=1e-2)
    assert h.wetted_area == pytest.approx(2972.6, rel=1e-2)
    assert h.bwl == pytest.approx(19.06, rel=2e-3)
    assert h.volume / (142.0 * 19.06 * 6.15) == pytest.approx(0.507, abs=0.006)
    # C_B takes T from the baseline: the sonar dome below it does not count.
    assert h.cb == pytest.approx(h.volume / (h.lwl * h.bwl * 6.15), rel=1e-12)


def test_rm3_float_is_closed_and_floats_at_its_waterline():
    # WEC-Sim's RM3 float: body frame at its centre of gravity, waterline at z = +0.72.
    body = load(reference_hull("rm3_float.stl"))
    assert all(c.is_closed for c in body.hulls)
    h = hydrostatics(body, draft=0.72, x_ref=0.0)
    assert h.volume > 0 and abs(h.lcb) < 1e-6 and abs(h.tcb) < 1e-6
    # Axisymmetric: I_T = I_L to round-off of the faceting's symmetry.
    assert h.it == pytest.approx(h.il, rel=1e-6)
