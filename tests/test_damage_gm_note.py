"""The note that GM is not the slope of the residual GZ curve: said once per case, only
where it is so, with the curve's slope (a closed form on a box barge)."""
import logging

import pytest

from trihydro import Body, Component
from trihydro import damage
from trihydro.geometry.shapes import box

RHO = 1.025
MASS = RHO * 60 * 10 * 2.0
KG = 3.0


def comp(name, role, x0, x1, y0, y1, z0=0.0, z1=6.0, **kw):
    v, f = box(x1 - x0, y1 - y0, z1 - z0, origin=(x0, 0.5 * (y0 + y1), z0))
    return Component(name, role, v, f, **kw)


def body(top):
    """The 60 x 10 x 6 m barge with a full-breadth compartment x 25-35, z 0..top, μ = 1:
    damaged, it floats at T = 2.4 m whatever the top above 2.4 m."""
    return Body([comp("hull", "hull", 0, 60, -5, 5),
                 comp("C", "compartment", 25, 35, -5, 5, 0.0, top, permeability=1.0)])


CASE = {"name": "mid", "compartments": ["C"]}


def test_said_once_where_the_waterplane_lies_in_the_compartment_top(caplog):
    caplog.set_level(logging.WARNING, logger="trihydro")
    r = damage.solve(body(2.4), (MASS, (30.0, 0.0, KG)), CASE, method="added-weight",
                     stages=3, stage_gz=True, heels=[0, 5, 10, 20])
    assert abs(r["equilibrium_lost_buoyancy"]["draft"] - 2.4) <= 1e-12
    mine = [n for n in r["notes"] if "is not the slope of its GZ curve" in n]
    assert len(mine) == 1 and not any("kink" in n for n in r["notes"])
    logged = [m for m in caplog.messages if "slope" in m or "kink" in m]
    # Once on the log too, not per stage, naming its case (the result's own notes are
    # the case's already).
    assert logged == ['damage case "%s": %s' % (CASE["name"], m) for m in mine]
    # Hydrostatic GM counts the whole top of C out of the waterplane:
    # KB + (I_hull − I_C)/V − KG = 1.2 + (5000 − 833.3)/1200 − 3.
    gm = 1.2 + (60 * 10 ** 3 / 12 - 10 * 10 ** 3 / 12) / 1200 - KG
    assert r["gm_lost_buoyancy"] == pytest.approx(gm, abs=1e-9)
    # Heeled, the water rises over C's top on the low side (intact space above it) and
    # falls into C on the high side: the waterplane is the hull's less C's high half, its
    # centroid off the centreline by y_f, I about it I_0 − A y_f².
    A = 600.0 - 50.0
    yf = -(50.0 * 2.5) / A
    i_eff = 60 * 10 ** 3 / 12 - 10 * 5 ** 3 / 3 - A * yf ** 2
    slope = 1.2 + i_eff / 1200 - KG
    # The curve's slope: a central difference over h = ±0.01 deg (1.75e-4 rad) of the
    # exact curve, whose one-sided second-order term leaves an error of order h.
    assert r["gz"]["gm_slope"] == pytest.approx(slope, rel=1e-4)
    assert "%.4g m/rad" % r["gz"]["gm_slope"] in mine[0]


@pytest.mark.parametrize("top", [3.0, 6.0])
def test_not_said_where_gm_is_the_slope(top):
    r = damage.solve(body(top), (MASS, (30.0, 0.0, KG)), CASE, method="added-weight",
                     stages=2, stage_gz=True, heels=[0, 5, 10])
    assert not any("slope" in n or "kink" in n for n in r["notes"])
    assert r["gz"]["gm_slope"] == pytest.approx(r["gm_lost_buoyancy"], rel=1e-6)
