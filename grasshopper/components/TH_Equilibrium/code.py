#! python 3
# r: numpy
# r: tomli
"""TH Equilibrium: where the body floats for a mass and centre of gravity.

Sinkage, heel and trim together; the floating waterplane, its waterline loops, and the
centres B (buoyancy), G (gravity) and M (transverse metacentre).

    Args:
        body: A body from TH Body.
        mass: Mass (t); default the document's light ship (trihydro.lightship.mass).
        cog: Centre of gravity (point, document units); default the document's light ship.
        rho: Water density (t/m3), default 1.025.
    Returns:
        draft: Draft at the middle of the length (document units).
        heel: Heel (deg), starboard down positive.
        trim: Trim (deg), bow down positive.
        gmt: Transverse metacentric height GM_T (document units).
        waterplane: The floating waterplane.
        loops: Its waterline loops on the hull, closed polylines.
        B: Centre of buoyancy.
        G: Centre of gravity.
        M: Transverse metacentre.
        summary: The attitude as text.
"""
import Rhino
import Grasshopper


def _warn(text):
    # On ghenv.Component, the script component itself (not on self, the script instance).
    ghenv.Component.AddRuntimeMessage(  # noqa: F821 -- ghenv: a global of the script
        Grasshopper.Kernel.GH_RuntimeMessageLevel.Warning, text)


class THEquilibrium(Grasshopper.Kernel.GH_ScriptInstance):
    def RunScript(self, body, mass: float, cog: Rhino.Geometry.Point3d, rho: float):
        from trihydro.rhino import convert as rc
        return rc.guarded(_warn, self._run, 10, body, mass, cog, rho)

    def _run(self, body, mass, cog, rho):
        from trihydro.rhino import convert as rc
        from trihydro.service import transport
        from trihydro.errors import TrihydroError
        from trihydro.constants import RHO_SEA
        if not isinstance(body, rc.RhinoBody):
            raise TrihydroError("connect a body from TH Body")
        u = body.units
        # Unconnected is sea water; 0 is refused by the engine, as a negative density is.
        req = dict(rc.load_request(u, mass, cog), command="equilibrium",
                   rho=RHO_SEA if rho is None else rho)
        res = transport.InProcessTransport().run(req, body=body.body)
        G = Rhino.Geometry
        k = 1.0 / u.metres_per_unit
        summary = ("T = %.5g %s, heel %.3f deg, trim %.3f deg, displacement %.6g t, "
                   "GM_T = %.4g %s%s" % (u.length(res["draft"]), u.unit, res["heel"],
                                         res["trim"], res["displacement"], u.length(res["gmt"]),
                                         u.unit, "" if res["stable"] else " (unstable)"))
        return (u.length(res["draft"]), res["heel"], res["trim"], u.length(res["gmt"]),
                rc.plane_to_rhino(res["waterplane"], G, k),
                rc.loops_to_rhino(res["loops"], G, k), rc.point_to_rhino(res["cob"], G, k),
                rc.point_to_rhino(res["cog"], G, k), rc.point_to_rhino(res["metacentre"], G, k),
                summary)
