#! python 3
# r: numpy
# r: tomli
# r: shapely
"""TH GZ: the righting-lever curve of the body for a mass and centre of gravity.

Free trim at every heel; the curve is drawn as a chart in a plane (default: beside the
model, where the TriHydroGZ command draws it).

    Args:
        body: A body from TH Body.
        mass: Mass (t); default the document's light ship.
        cog: Centre of gravity (point, document units); default the document's light ship.
        heels: Heel angles (deg); default 0 to 90.
        plane: Where to draw the chart (its origin is the chart's lower left corner).
        rho: Water density (t/m3), default 1.025.
        loading: A loading condition file (.toml/.json) with tanks, in place of mass/cog.
        weather: The weather criterion's input file, or "none"; default the model's own
            windage (hull above water and the windage components) and the condition.
    Returns:
        heel: Heel of each point (deg).
        gz: Righting lever GZ (document units).
        curve: The GZ curve, a polyline in the chart plane.
        chart: The chart's frame, axes, ticks and marks (GZmax, theta_f, 30 and 40 deg).
        summary: GM0, GZmax and its angle, the vanishing angle, areas.
        result: The whole result, for TH Criteria.
"""
import System.Collections.Generic
import Rhino
import Grasshopper


def _warn(text):
    # On ghenv.Component, the script component itself (not on self, the script instance).
    ghenv.Component.AddRuntimeMessage(  # noqa: F821 -- ghenv: a global of the script
        Grasshopper.Kernel.GH_RuntimeMessageLevel.Warning, text)


class THGZ(Grasshopper.Kernel.GH_ScriptInstance):
    def RunScript(
        self,
        body,
        mass: float,
        cog: Rhino.Geometry.Point3d,
        heels: System.Collections.Generic.List[float],
        plane: Rhino.Geometry.Plane,
        rho: float,
        loading: str,
        weather: str,
    ):
        from trihydro.rhino import convert as rc
        return rc.guarded(_warn, self._run, 6, body, mass, cog, heels, plane, rho, loading,
                          weather)

    def _run(self, body, mass, cog, heels, plane, rho, loading=None, weather=None):
        from trihydro.rhino import canvas, charts
        from trihydro.rhino import convert as rc
        from trihydro.service import transport
        from trihydro.errors import TrihydroError
        from trihydro.constants import RHO_SEA
        if not isinstance(body, rc.RhinoBody):
            raise TrihydroError("connect a body from TH Body")
        u = body.units
        # Unconnected is sea water; 0 is refused by the engine, as a negative density is.
        rho = RHO_SEA if rho is None else rho
        if loading:
            req = dict(command="gz", rho=rho, loading_file=str(loading))
        else:
            req = dict(rc.load_request(u, mass, cog), command="gz", rho=rho)
        if weather:
            req["weather"] = str(weather)
        hs = rc.as_list(heels)
        if hs:
            req["heels"] = [float(h) for h in hs]
        res = transport.InProcessTransport().run(req, body=body.body)
        frame = charts.Frame(*rc.plane_from_rhino(plane)) if plane is not None else None
        rec = canvas.RecordingDocument(u)
        charts.gz_chart(rec, res, frame)
        G = Rhino.Geometry
        curve, chart = [], []
        for o in rec.objects:
            if o["kind"] != "polyline":
                continue
            c = rc.polyline_to_rhino(o["points"], G)
            (curve if o["user_text"].get("trihydro.kind") == "gz_curve" else chart).append(c)
        s = res["summary"]

        def f(v, unit=""):
            return "-" if v is None else "%.4g%s" % (v, unit)

        summary = ("GM0 = %s %s, GZmax = %s %s at %s deg, vanishing at %s deg, area 0-30 = %s, "
                   "0-40 = %s m.rad" % (f(u.length(s["gm0"])), u.unit, f(u.length(s["gz_max"])),
                                        u.unit, f(s["theta_max"]), f(s["theta_v"]),
                                        f(s["area_30"]), f(s["area_40"])))
        return ([float(h) for h in res["curve"]["heel"]],
                [u.length(g) for g in res["curve"]["gz"]], curve[0] if curve else None,
                chart, summary, rc.EngineResult(res, "gz"))
