"""The damage-case generator's swept extent box reaches a compartment only where it cuts the
compartment's closed solid (exact on the mesh), not where it cuts its bounding box."""
import numpy as np

from trihydro import Body, Component
from trihydro.damage.cases import generate, reaches
from trihydro.geometry.shapes import box


def comp(name, role, x0, x1, y0, y1, z0=0.0, z1=6.0, **kw):
    v, f = box(x1 - x0, y1 - y0, z1 - z0, origin=(x0, 0.5 * (y0 + y1), z0))
    return Component(name, role, v, f, **kw)


def prism(name, x0, x1, tri_yz):
    """A closed prism along x over the (y, z) triangle ``tri_yz`` (counter-clockwise seen
    from +x), outward faces."""
    (a, b, c) = tri_yz
    v = np.array([[x0, *a], [x0, *b], [x0, *c], [x1, *a], [x1, *b], [x1, *c]], float)
    f = np.array([[0, 2, 1], [3, 4, 5],                    # ends: -x and +x
                  [0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4], [2, 0, 3], [2, 3, 5]])
    return Component(name, "compartment", v, f, permeability=0.95)


# A 60 x 10 x 6 m barge. "WEDGE" lies over the port half above the diagonal z = 1.2 y
# (its bounding box y 0..5, z 0..6, x 20..30); "LOW" is a full-breadth box low down aft.
BODY = Body([comp("hull", "hull", 0, 60, -5, 5),
             prism("WEDGE", 20.0, 30.0, ((0.0, 0.0), (5.0, 6.0), (0.0, 6.0))),
             comp("LOW", "compartment", 40, 50, -5, 5, 0, 2)])


def test_bounding_box_overlaps_but_the_solid_does_not():
    w = [c for c in BODY.components if c.name == "WEDGE"][0]
    t = w.vertices[w.faces]
    # The box y 3..5, z 0..2 from the port side: inside WEDGE's bounding box, below the
    # diagonal (z < 1.2 y there), so not in the solid.
    lo, hi = np.array([18.0, 3.0, 0.0]), np.array([32.0, 5.0, 2.0])
    assert np.all(np.minimum(w.vertices.max(0), hi) - np.maximum(w.vertices.min(0), lo) > 0)
    assert not reaches(t, lo, hi, 1e-9)
    # Higher up, z 0..4, the box cuts the wedge's corner (z > 1.2 y at y = 3, z = 4).
    assert reaches(t, lo, np.array([32.0, 5.0, 4.0]), 1e-9)
    # A box wholly inside the solid (no surface in it) reaches it too.
    assert reaches(t, np.array([24.0, 0.5, 4.0]), np.array([26.0, 1.0, 5.0]), 1e-9)
    # Touching the slanted face along a line only, or a coplanar end face, does not.
    assert not reaches(t, np.array([30.0, 0.0, 0.0]), np.array([35.0, 5.0, 6.0]), 1e-9)


def test_extent_sweep_is_exact_on_the_mesh():
    cases = generate(BODY, extent=(10.0, 2.0, 2.0), side="port")
    assert [c.compartments for c in cases] == [["LOW"]]
    # A taller damage reaches the wedge (its top corner at y 3..5 is above z = 3.6).
    cases = generate(BODY, extent=(10.0, 2.0, 4.5), side="port")
    assert [c.compartments for c in cases] == [["WEDGE"], ["LOW"]]
    # From starboard the wedge (port side, y >= 0) is never reached by 2 m of penetration.
    cases = generate(BODY, extent=(10.0, 2.0, 6.0), side="starboard")
    assert [c.compartments for c in cases] == [["LOW"]]
    # A long box spans both.
    cases = generate(BODY, extent=(25.0, 2.0, 4.5), side="port")
    assert ["WEDGE", "LOW"] in [c.compartments for c in cases]
