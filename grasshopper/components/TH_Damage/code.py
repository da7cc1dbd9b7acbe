#! python 3
# r: numpy
# r: tomli
"""TH Damage: damage stability of the body, one case or a cases file.

The final stage by lost buoyancy (constant displacement) on the exact mesh, sinkage,
heel and trim free; residual criteria if asked for. Compartments and tanks come with the
body (role compartment or tank in TH Body).

    Args:
        body: A body from TH Body.
        compartments: The compartments (and tanks) that one case floods, by name.
        cases: A damage cases file (.toml/.json) instead of compartments.
        loading: A loading condition file (.toml/.json); default mass and cog.
        mass: Mass (t); default the document's light ship.
        cog: Centre of gravity (point, document units); default the document's light ship.
        criteria: Residual criteria: marpol, ibc, igc, icll, solas90 or a file; default none.
        rho: Water density (t/m3), default 1.025.
    Returns:
        name: Each case's name.
        passed: Each case's verdict (None without criteria).
        draft: Each case's damaged draft (document units).
        heel: Each case's heel (deg).
        trim: Each case's trim (deg).
        gm: Each case's damaged GM (document units).
        waterline: The damaged waterlines of every case.
        flooded: The flooded spaces' floodwater surfaces and edges under water.
        summary: One line per case.
        result: The whole result.
"""
import System.Collections.Generic
import Rhino
import Grasshopper


def _warn(text):
    # On ghenv.Component, the script component itself (not on self, the script instance).
    ghenv.Component.AddRuntimeMessage(  # noqa: F821 -- ghenv: a global of the script
        Grasshopper.Kernel.GH_RuntimeMessageLevel.Warning, text)


class THDamage(Grasshopper.Kernel.GH_ScriptInstance):
    def RunScript(
        self,
        body,
        compartments: System.Collections.Generic.List[str],
        cases: str,
        loading: str,
        mass: float,
        cog: Rhino.Geometry.Point3d,
        criteria: str,
        rho: float,
    ):
        from trihydro.rhino import convert as rc
        return rc.guarded(_warn, self._run, 10, body, compartments, cases, loading, mass, cog,
                          criteria, rho)

    def _run(self, body, compartments, cases, loading, mass, cog, criteria, rho):
        from trihydro.rhino import draw
        from trihydro.rhino import convert as rc
        from trihydro.service import transport
        from trihydro.errors import TrihydroError
        from trihydro.constants import RHO_SEA
        if not isinstance(body, rc.RhinoBody):
            raise TrihydroError("connect a body from TH Body")
        u = body.units
        names = [str(n) for n in rc.as_list(compartments)]
        req: dict                   # a JSON request: values of any kind
        if cases:
            req = {"command": "damage", "cases_file": str(cases)}
        elif names:
            req = {"command": "damage", "cases": [{"name": "+".join(names),
                                                    "compartments": names}]}
        else:
            raise TrihydroError("give the compartments of a case, or a cases file")
        if loading:
            req["loading_file"] = str(loading)
        else:
            req.update(rc.load_request(u, mass, cog))
        if criteria:
            req["criteria"] = str(criteria)
        req["rho"] = RHO_SEA if rho is None else rho
        res = transport.InProcessTransport().run(req, body=body.body)
        rec = draw.RecordingDocument(u)
        draw.draw_damage(rec, res)
        G = Rhino.Geometry
        wl, fl = [], []
        for o in rec.objects:
            if o["kind"] != "polyline":
                continue
            k = o["user_text"].get("trihydro.kind")
            if k == "damage_waterline":
                wl.append(rc.polyline_to_rhino(o["points"], G))
            elif k in ("floodwater_surface", "flooded_edge"):
                fl.append(rc.polyline_to_rhino(o["points"], G))
        out = res["cases"]

        def eq(c, key, length=False):
            e = c.get("equilibrium") or {}
            v = e.get(key)
            return u.length(v) if (length and v is not None) else v

        summary = []
        for c in out:
            e = c.get("equilibrium") or {}
            verdict = {True: "pass", False: "FAIL"}.get(c.get("passed"), "-")
            if e:
                summary.append("%s: %s, T = %.4g %s, heel %.3f deg, trim %.3f deg, GM %.4g %s, %s"
                               % (c["name"], c["status"], u.length(e["draft"]), u.unit,
                                  e["heel"], e["trim"], u.length(c["gm"]), u.unit, verdict))
            else:
                summary.append("%s: %s" % (c["name"], c["status"]))
        return ([c["name"] for c in out], [c.get("passed") for c in out],
                [eq(c, "draft", True) for c in out], [eq(c, "heel") for c in out],
                [eq(c, "trim") for c in out],
                [u.length(c["gm"]) if c.get("gm") is not None else None for c in out],
                wl, fl, summary, rc.EngineResult(res, "damage"))
