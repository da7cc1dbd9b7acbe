"""Damage draft marks: the perpendiculars of the intact commands (--ap/--fp, the document
text trihydro.ap/trihydro.fp, else the ends of the design waterline, noted)."""
import json

import numpy as np

from trihydro import Body, Component
from trihydro import damage
from trihydro.geometry.plane import Plane
from trihydro.geometry.shapes import box

RHO = 1.025
MASS = RHO * 60 * 10 * 2.0


def comp(name, role, x0, x1, y0, y1, z0=0.0, z1=6.0, **kw):
    v, f = box(x1 - x0, y1 - y0, z1 - z0, origin=(x0, 0.5 * (y0 + y1), z0))
    return Component(name, role, v, f, **kw)


def body_with_overhang(meta=None):
    """A 60 m box barge (x 0..60, depth 6) with a deckhouse hull (z 6..8) overhanging aft
    to x = -5: the hulls' ends (-5, 60) are not the design waterline's (0, 60)."""
    return Body([comp("hull", "hull", 0, 60, -5, 5), comp("house", "hull", -5, 10, -3, 3, 6, 8),
                 comp("FWD", "compartment", 45, 55, -5, 5, permeability=1.0)], meta=meta)


CASE = {"name": "fwd", "compartments": ["FWD"]}
G = (30.0, 0.0, 3.0)


def _marks_at(eq, ap, fp):
    pl = Plane(eq["waterplane"]["point"], eq["waterplane"]["normal"])
    return pl.draft_at(ap), pl.draft_at(fp)


def test_document_perpendiculars_give_the_marks():
    body = body_with_overhang({"trihydro.ap": 2.0, "trihydro.fp": 58.0})
    r = damage.solve(body, (MASS, G), CASE, heels=[0, 10])
    eq = r["equilibrium"]
    assert eq["trim"] > 0.1                                    # bow down
    a, f = _marks_at(eq, 2.0, 58.0)
    assert eq["draft_ap"] == a and eq["draft_fp"] == f
    assert abs(eq["trim_by_stern_m"] - (a - f)) <= 1e-12
    assert abs(eq["draft_mid"] - _marks_at(eq, 30.0, 30.0)[0]) <= 1e-12
    assert r["perpendiculars"] == {"ap": 2.0, "fp": 58.0, "lpp": 56.0,
                                   "source": "AP document, FP document"}
    assert not any("AP and FP" in n for n in r["notes"])
    # The intact condition's marks use the same perpendiculars.
    ia, ifp = _marks_at(r["intact"], 2.0, 58.0)
    assert r["intact"]["draft_ap"] == ia and r["intact"]["draft_fp"] == ifp


def test_given_perpendiculars_override_the_document():
    body = body_with_overhang({"trihydro.ap": 2.0, "trihydro.fp": 58.0})
    r = damage.solve(body, (MASS, G), CASE, heels=[0, 10], x_ap=1.0, x_fp=59.0)
    a, f = _marks_at(r["equilibrium"], 1.0, 59.0)
    assert r["equilibrium"]["draft_ap"] == a and r["equilibrium"]["draft_fp"] == f
    assert r["perpendiculars"]["source"] == "AP given, FP given"


def test_design_waterline_ends_with_a_note():
    body = body_with_overhang()
    r = damage.solve(body, (MASS, G), CASE, heels=[0, 10])
    # The waterline at mid-depth (z = 4) runs from x = 0 to 60, not from the hulls' -5.
    assert r["perpendiculars"]["ap"] == 0.0 and r["perpendiculars"]["fp"] == 60.0
    a, f = _marks_at(r["equilibrium"], 0.0, 60.0)
    assert r["equilibrium"]["draft_ap"] == a and r["equilibrium"]["draft_fp"] == f
    assert sum("AP and FP not given" in n for n in r["notes"]) == 1


def test_stages_use_the_same_marks():
    body = body_with_overhang({"trihydro.ap": 2.0, "trihydro.fp": 58.0})
    r = damage.solve(body, (MASS, G), CASE, heels=[0, 10], method="added-weight", stages=2)
    for s in r["stages"]:
        a, f = _marks_at(s["equilibrium"], 2.0, 58.0)
        assert s["equilibrium"]["draft_ap"] == a and s["equilibrium"]["draft_fp"] == f


def test_cli_ap_fp_and_the_note_once(capsys, tmp_path):
    from trihydro.cli.main import main
    body = body_with_overhang()
    model = tmp_path / "barge.json"
    model.write_text(json.dumps(body.to_payload()))
    cases = tmp_path / "cases.toml"
    cases.write_text('[[case]]\nname = "fwd"\ncompartments = ["FWD"]\n'
                     '[[case]]\nname = "fwd2"\ncompartments = ["FWD"]\n')
    args = ["damage", str(model), "--cases", str(cases), "--mass", repr(MASS), "--cog",
            "30,0,3", "--heel", "0,10", "--format", "json"]
    assert main(args + ["--ap", "3", "--fp", "57"]) == 0
    cap = capsys.readouterr()
    d = json.loads(cap.out)
    assert d["perpendiculars"]["ap"] == 3.0 and d["perpendiculars"]["fp"] == 57.0
    for c in d["cases"]:
        a, f = _marks_at(c["equilibrium"], 3.0, 57.0)
        assert c["equilibrium"]["draft_ap"] == a and c["equilibrium"]["draft_fp"] == f
    a, f = _marks_at(d["intact"], 3.0, 57.0)
    assert d["intact"]["draft_ap"] == a and np.isclose(d["intact"]["draft_fp"], f, rtol=0,
                                                       atol=1e-12)
    assert "AP and FP not given" not in cap.err
    assert main(args) == 0
    cap = capsys.readouterr()
    assert cap.err.count("AP and FP not given") == 1           # once, for all cases
    assert json.loads(cap.out)["perpendiculars"]["ap"] == 0.0
