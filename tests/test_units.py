"""The one unit table (trihydro.units) and the constants (trihydro.constants)."""
import functools
import io
import math
import os
import tokenize

import pytest

from conftest import ROOT
from trihydro import constants, units
from trihydro.errors import TrihydroError

ENGINE = os.path.join(ROOT, "engine", "trihydro")


def numbers_in(path):
    """The numeric literals of a Python file (code only: not strings or comments)."""
    with open(path, "rb") as fh:
        toks = tokenize.tokenize(io.BytesIO(fh.read()).readline)
        return [(t.start[0], t.string) for t in toks if t.type == tokenize.NUMBER]


def engine_files():
    for base, _, files in os.walk(ENGINE):
        for f in files:
            if f.endswith(".py"):
                yield os.path.join(base, f)


@functools.lru_cache(maxsize=None)
def engine_numbers():
    """``{literal: ["file:line", ...]}`` of every numeric literal of the engine (one pass
    of the tokenizer over it for every literal asked about)."""
    where = {}
    for p in engine_files():
        for line, s in numbers_in(p):
            where.setdefault(s, []).append("%s:%d" % (os.path.relpath(p, ENGINE), line))
    return where


@pytest.mark.parametrize("literal, home", [
    ("1.025", "constants.py"), ("9.80665", "constants.py"),
    ("0.3048", "units.py"), ("0.0254", "units.py"), ("0.9144", "units.py"),
    ("1609.344", "units.py"),
])
def test_each_factor_is_written_once(literal, home):
    """Sea water, g and the unit factors are written in one module; the rest import them."""
    where = engine_numbers().get(literal, [])
    assert where == [w for w in where if w.startswith(home + ":")] and where, where


def test_the_tables_agree():
    from trihydro.rhino import canvas, file3dm
    assert set(units.RHINO_METRES) == set(units.RHINO_UNIT_SYSTEMS)
    for name, short in units.RHINO_UNIT_SYSTEMS.items():
        assert file3dm.UNIT_METRES[name] == units.METRES[short]
        assert canvas.UNIT_SYSTEMS[name] == (short, units.METRES[short])
    assert units.RHINO_METRES["Feet"] == 0.3048 and units.RHINO_METRES["NauticalMiles"] == 1852
    assert units.METRES["ft"] == pytest.approx(12 * units.METRES["in"], rel=1e-15)
    assert units.METRES["yd"] == pytest.approx(3 * units.METRES["ft"], rel=1e-15)
    for typed, m in units.TO_METRES.items():
        assert units.to_metres(typed.upper()) == m
    assert units.to_metres("Metres") == 1.0 and units.to_metres("feet") == 0.3048
    with pytest.raises(TrihydroError, match="hull.stl: unknown length unit 'furlong'"):
        units.to_metres("furlong", "hull.stl")


def test_lengths_with_units():
    assert units.parse_length("2mm") == pytest.approx(0.002, rel=1e-15)
    assert units.parse_length(" 1.5 cm ") == pytest.approx(0.015, rel=1e-15)
    assert units.parse_length("0.1ft") == pytest.approx(0.03048, rel=1e-15)
    assert units.parse_length("0.002") == 0.002 and units.parse_length(3) == 3.0
    with pytest.raises(TrihydroError, match=r"resolution: unknown length unit 'yd' in '2yd' "
                                            r"\(use cm, dm, ft, in, km, m, mm\)"):
        units.parse_length("2yd")
    with pytest.raises(TrihydroError, match="resolution: cannot read the length 'two'"):
        units.parse_length("two")
    with pytest.raises(TrihydroError, match="resolution: cannot read the length '1.2.3mm'"):
        units.parse_length("1.2.3mm")
    from trihydro.nurbs.sampler import parse_length
    assert parse_length is units.parse_length


def test_constants():
    assert constants.G == 9.80665 and constants.RHO_SEA == 1.025
    assert constants.RHO_FRESH == 1.0
    from trihydro.hydro import kernel, tanks
    assert kernel.RHO_SEA is constants.RHO_SEA or kernel.RHO_SEA == constants.RHO_SEA
    assert tanks.fluid_density("sea water") == constants.RHO_SEA
    assert tanks.fluid_density("fresh water") == constants.RHO_FRESH
    assert math.isclose(kernel.G, constants.G)
