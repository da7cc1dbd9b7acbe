#! python 3
# r: numpy
# r: tomli
# r: shapely
"""TH Criteria: the intact-stability criteria of a condition, as a table.

    Args:
        gz: The result output of TH GZ (its curve, its condition and the model's
            windage); optional with a loading and a body.
        rules: A criteria file (.toml or .json, see docs/criteria.md); default the 2008
            IS Code, Part A, 2.2 and 2.3.
        body: Optional: the body output of TH Body, for a loading condition and for the
            stability booklet.
        loadings: Optional: loading-condition files (.toml/.json), one per condition, for
            the booklet.
        booklet: Optional: the booklet file to write (.html, .pdf or .xlsx), with body
            and loadings (trihydro report: every condition against the same rules).
        loading: Optional: the loading-condition file (.toml/.json, with tanks) to judge,
            with the body: its GZ curve (at the heels of gz, if given) and its weather
            inputs are computed from the condition.
        weather: The weather criterion's input: "model" (the default: the condition's
            own Δ, d, KG, B, C_B and the model's windage A and Z), a weather file
            (.toml/.json, its values override, each listed), or "none".
    Returns:
        table: One line per criterion: verdict, id, actual, required, unit.
        passed: True if every criterion passed, False if one failed, None if some could
            not be evaluated.
        ids: Criterion ids.
        actual: Actual values (SI units: m, m.rad, deg).
        required: Required values.
        margin: Actual minus required (positive passes).
        written: The booklet file written, or None.
"""
import Grasshopper
import System.Collections.Generic


def _warn(text):
    # On ghenv.Component, the script component itself (not on self, the script instance).
    ghenv.Component.AddRuntimeMessage(  # noqa: F821 -- ghenv: a global of the script
        Grasshopper.Kernel.GH_RuntimeMessageLevel.Warning, text)


class THCriteria(Grasshopper.Kernel.GH_ScriptInstance):
    def RunScript(self, gz, rules: str, body, loadings: System.Collections.Generic.List[str],
                  booklet: str, loading: str, weather: str):
        from trihydro.rhino import convert as rc
        return rc.guarded(_warn, self._run, 7, gz, rules, body, loadings, booklet, loading,
                          weather)

    def _run(self, gz, rules, body, loadings, booklet, loading=None, weather=None):
        from trihydro.rhino import convert as rc
        from trihydro.errors import TrihydroError
        from trihydro.service.protocol import unwrap
        from trihydro.service.transport import InProcessTransport
        req = rc.criteria_request(rc.result_data(gz, "gz"), rules or None, loading or None,
                                  weather or None, isinstance(body, rc.RhinoBody))
        env = InProcessTransport().envelope(req, body=body.body if "loading_file" in req
                                            else None)
        res = unwrap(env)
        for n in env.get("notes") or []:
            if "weather criterion not evaluated" in n:
                _warn(n)
        rows = res["criteria"]

        def f(v):
            return "-" if v is None else "%.4g" % v

        verdict = {True: "PASS", False: "FAIL", None: "n/a"}
        table = ["%s  %s: %s %s %s %s" % (verdict[r["passed"]], r["id"], f(r["actual"]),
                                         r["compare"], f(r["required"]), r["unit"] or "")
                 for r in rows]
        written = None
        if booklet:
            files = [str(x) for x in rc.as_list(loadings) if x]
            if not isinstance(body, rc.RhinoBody) or not files:
                raise TrihydroError("a booklet needs the body of TH Body and the loading "
                                    "files of its conditions")
            from trihydro.report.booklet import BookletOptions, build_booklet
            from trihydro.report.render import needs_figures, write_booklet
            bk = build_booklet(body.body, files, BookletOptions(
                criteria=rules or None, figures=needs_figures(booklet)))
            write_booklet(bk, booklet)
            written = booklet
        return (table, res["passed"], [r["id"] for r in rows], [r["actual"] for r in rows],
                [r["required"] for r in rows], [r["margin"] for r in rows], written)
