#! python 3
# r: numpy
# r: tomli
"""TH Hydrostatics: the body's upright hydrostatics at drafts, and its waterlines.

    Args:
        body: A body from TH Body.
        drafts: Drafts (document units), heights of the waterplane above z = 0.
        rho: Water density (t/m3), default 1.025 (sea water).
    Returns:
        displacement: Displacement at each draft (t).
        lcb: Longitudinal centre of buoyancy (document units).
        vcb: Vertical centre of buoyancy, KB (document units).
        lcf: Longitudinal centre of flotation (document units).
        awp: Waterplane area (document units squared).
        kmt: Transverse metacentre above z = 0 (document units).
        kml: Longitudinal metacentre above z = 0 (document units).
        waterlines: The waterline loops of every draft, closed polylines.
        table: The table as text (and each hull's own coefficients when several are in
            the water, with the Cb the criteria use).
"""
import System.Collections.Generic
import Grasshopper


def _warn(text):
    # On ghenv.Component, the script component itself (not on self, the script instance).
    ghenv.Component.AddRuntimeMessage(  # noqa: F821 -- ghenv: a global of the script
        Grasshopper.Kernel.GH_RuntimeMessageLevel.Warning, text)


class THHydrostatics(Grasshopper.Kernel.GH_ScriptInstance):
    def RunScript(self, body, drafts: System.Collections.Generic.List[float], rho: float):
        from trihydro.rhino import convert as rc
        return rc.guarded(_warn, self._run, 9, body, drafts, rho)

    def _run(self, body, drafts, rho):
        import Rhino
        from trihydro.rhino import convert as rc
        from trihydro.service import transport
        from trihydro.errors import TrihydroError
        from trihydro.constants import RHO_SEA
        if not isinstance(body, rc.RhinoBody):
            raise TrihydroError("connect a body from TH Body")
        u = body.units
        ds = rc.as_list(drafts)
        if not ds:
            raise TrihydroError("give one or more drafts (%s)" % u.unit)
        req = {"command": "hydrostatics", "rho": RHO_SEA if rho is None else rho,
               "drafts": [float(d) * u.metres_per_unit for d in ds]}
        res = transport.InProcessTransport().run(req, body=body.body)
        rows, eu = res["rows"], res["units"]

        def col(key):
            return [u.value(r[key], eu[key]) for r in rows]

        lines = [c for r in rows for c in rc.loops_to_rhino(r["loops"], Rhino.Geometry,
                                                            1.0 / u.metres_per_unit)]
        head = ("draft", "displacement", "lcb", "vcb", "lcf", "waterplane_area", "kmt", "kml")
        table = ["\t".join("%s [%s]" % (k, u.label(eu[k])) for k in head)]
        table += ["\t".join("%.6g" % u.value(r[k], eu[k]) for k in head) for r in rows]
        # Several hulls in the water: each hull's own coefficients, and the Cb the criteria use.
        multi = [r for r in rows if len(r.get("hulls") or ()) > 1]
        if multi:
            table += ["", "per hull: draft [%s]\thull\tcb\tcm\tcp\tcwp\t(criteria use)" % u.unit]
            table += ["\t".join(["%.6g" % u.length(r["draft"]), h["name"]] +
                                ["-" if h[k] is None else "%.4f" % h[k]
                                 for k in ("cb", "cm", "cp", "cwp")] + [r["cb_criteria_from"]])
                      for r in multi for h in r["hulls"]]
            table += ["note: %s" % n for n in multi[0]["coefficient_notes"]]
        return (col("displacement"), col("lcb"), col("vcb"), col("lcf"),
                col("waterplane_area"), col("kmt"), col("kml"), lines, "\n".join(table))
