"""The envelope's protocol number is checked on both sides of a transport."""
import json
import os
import sys

import pytest

from trihydro import Body, Component
from trihydro.cli.main import main
from trihydro.errors import TrihydroError
from trihydro.geometry import shapes
from trihydro.service import transport
from trihydro.service.protocol import PROTOCOL, handle, stamp, unwrap
from trihydro.service.transport import InProcessTransport, SubprocessTransport

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ENV = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "engine"))


@pytest.fixture(scope="module")
def payload():
    v, f = shapes.box(40.0, 10.0, 6.0, origin=(0.0, 0.0, 0.0))
    return Body([Component("box", "hull", v, f)]).to_payload()


def test_the_engine_refuses_a_request_of_another_protocol(payload):
    env = handle({"command": "hydrostatics", "drafts": [3.0], "protocol": PROTOCOL + 1},
                 payload=payload)
    assert env["ok"] is False and env["protocol"] == PROTOCOL
    assert env["error"].startswith("protocol mismatch: the request speaks engine protocol %d, "
                                   "this side (trihydro " % (PROTOCOL + 1))
    assert "install the same trihydro version" in env["error"]
    for bad in ("1", None, True, 1.5):
        env = handle({"command": "ping", "protocol": bad})
        assert env["ok"] is False and "protocol mismatch" in env["error"], bad
    # The current number, or none (a request typed by hand), is served.
    assert handle({"command": "ping", "protocol": PROTOCOL})["ok"] is True
    ok = handle({"command": "hydrostatics", "drafts": [3.0]}, payload=payload)
    assert ok["ok"] and ok["protocol"] == PROTOCOL
    assert ok["result"]["rows"][0]["volume"] == pytest.approx(1200.0, rel=1e-14)


def test_the_caller_refuses_a_reply_of_another_protocol():
    good = {"ok": True, "protocol": PROTOCOL, "result": {"x": 1}}
    assert unwrap(good) == {"x": 1}
    with pytest.raises(TrihydroError, match=r"protocol mismatch: the engine's reply \(engine, "
                                            r"trihydro 9\.9\.9\) speaks engine protocol 2"):
        unwrap(dict(good, protocol=2, engine="9.9.9"))
    with pytest.raises(TrihydroError, match=r"reply \(subprocess\) speaks engine protocol "
                                            r"\(none\)"):
        unwrap({"ok": True, "result": {}}, "subprocess")
    # Checked before the error text: a failed reply of another protocol is still a mismatch.
    with pytest.raises(TrihydroError, match="protocol mismatch"):
        unwrap({"ok": False, "protocol": 0, "error": "something"})


def test_both_transports_stamp_their_requests(payload, monkeypatch):
    seen = []
    real = transport.handle

    def spy(request, payload=None, body=None):
        seen.append(dict(request))
        return real(request, payload=payload, body=body)
    monkeypatch.setattr(transport, "handle", spy)
    req = {"command": "ping"}
    InProcessTransport().run(req)
    assert seen == [{"command": "ping", "protocol": PROTOCOL}]
    assert req == {"command": "ping"}                  # the caller's dict is not changed
    assert stamp({"command": "ping", "protocol": 7})["protocol"] == 7   # never overwritten


def test_a_subprocess_engine_of_another_protocol_is_refused(tmp_path, payload):
    """A stand-in engine that answers protocol 2: the plugin side says so, in one line."""
    fake = tmp_path / "old_engine.py"
    fake.write_text("import json, sys\n"
                    "print(json.dumps({'ok': True, 'protocol': 2, 'engine': '0.0.1', "
                    "'result': {'version': '0.0.1'}}))\n")
    tr = SubprocessTransport(command=[sys.executable, str(fake)], env=ENV)
    with pytest.raises(TrihydroError) as e:
        tr.run({"command": "ping"})
    msg = str(e.value)
    assert msg.startswith("protocol mismatch: the engine's reply (subprocess, trihydro 0.0.1) "
                          "speaks engine protocol 2, this side (trihydro ")
    # The real engine in another process takes the stamp the transport sent; a request
    # stamped with another number does not leave this side.
    tr = SubprocessTransport(python=sys.executable, env=ENV)
    assert tr.run({"command": "ping"})["version"]
    with pytest.raises(TrihydroError, match="the request speaks engine protocol %d"
                       % (PROTOCOL + 5)):
        tr.envelope({"command": "ping", "protocol": PROTOCOL + 5})


def test_trihydro_run_answers_a_mismatch_in_the_envelope(tmp_path, capsys):
    req = tmp_path / "r.json"
    req.write_text(json.dumps({"command": "ping", "protocol": 99}))
    main(["run", "--request", "@" + str(req)])
    env = json.loads(capsys.readouterr().out)
    assert env == {"ok": False, "protocol": PROTOCOL, "error": env["error"]}
    assert "protocol mismatch: the request speaks engine protocol 99" in env["error"]


# -- the centre of gravity's plausibility, as for --cog (issue 10) ----------------------

def test_a_request_cog_far_outside_the_model_is_an_error_unless_allowed(payload):
    # The box is x 0..40, y -5..5, z 0..6 m (size 40 m). A COG typed in mm:
    env = handle({"command": "gz", "mass": 1400, "cog": [20000, 0, 3000], "heels": [0, 10],
                  "criteria": "none"}, payload=payload)
    assert env["ok"] is False
    assert env["error"].startswith("request 'gz': cog (20000, 0, 3000) m lies 1.996e+04 m "
                                   "outside the model's bounding box")
    assert "is it in mm? (in metres it would be (20, 0, 3))" in env["error"]
    assert env["error"].endswith('set "allow_outside_cog": true in the request if it is meant')
    # 44 m above the box's top: more than its size, an error; allowed, a note.
    req = {"command": "gz", "mass": 1400, "cog": [20, 0, 50], "heels": [0, 10],
           "criteria": "none"}
    env = handle(req, payload=payload)
    assert env["ok"] is False and "lies 44 m outside" in env["error"]
    env = handle(dict(req, allow_outside_cog=True), payload=payload)
    assert env["ok"] is True
    assert [n for n in env["notes"] if "request 'gz': cog (20, 0, 50) m lies 44 m outside" in n]
    assert "_notes" not in env["result"] and "_notes" not in req
    # Within the box grown by its size: no word.
    env = handle(dict(req, cog=[20, 0, 45]), payload=payload)
    assert env["ok"] is True and not [n for n in env["notes"] if "outside" in n]
    env = handle({"command": "equilibrium", "mass": 1400, "cog": [20, 0, 3000]},
                 payload=payload)
    assert env["ok"] is False and env["error"].startswith("request 'equilibrium': cog")


def test_a_request_loading_item_is_held_to_the_same_rule(payload):
    # The total of 1400 t at (20, 0, 3) and 0.5 t in mm lies within the grown box.
    loading = {"lightship": {"mass": 1400, "cog": [20, 0, 3]},
               "items": {"crane": {"mass": 0.5, "cog": [20000, 0, 9000]}}}
    env = handle({"command": "equilibrium", "loading": loading}, payload=payload)
    assert env["ok"] is False
    assert env["error"].startswith("request: [items.crane] the centre of gravity (20000, 0, "
                                   "9000) m lies ")
    assert env["error"].endswith('set "allow_outside_cog": true in the request if it is meant')
    env = handle({"command": "equilibrium", "loading": loading, "allow_outside_cog": True},
                 payload=payload)
    assert env["ok"] is True
    assert [n for n in env["notes"] if n.startswith("request: [items.crane] the centre")]


def test_the_light_ship_of_the_document_is_held_to_the_same_rule(payload):
    pay = dict(payload, meta={"trihydro.lightship.mass": 1400,
                              "trihydro.lightship.cog": "20000,0,3000"})
    for cmd in ({"command": "equilibrium"}, {"command": "gz", "heels": [0, 10],
                                             "criteria": "none"}):
        env = handle(cmd, payload=pay)
        assert env["ok"] is False
        assert "the light ship's centre of gravity (document user text " \
            "trihydro.lightship.cog) (20000, 0, 3000) m lies 1.996e+04 m outside" in env["error"]
    env = InProcessTransport().envelope({"command": "equilibrium"},
                                        payload=dict(payload, meta={
                                            "trihydro.lightship.mass": 1400,
                                            "trihydro.lightship.cog": "20,0,3"}))
    assert env["ok"] is True


def test_a_request_loading_is_held_to_the_same_rule(payload):
    far = {"lightship": {"mass": 1400, "cog": [20, 0, 3000]}}
    env = handle({"command": "equilibrium", "loading": far}, payload=payload)
    assert env["ok"] is False
    assert env["error"].startswith("request 'equilibrium': the centre of gravity of the "
                                   "condition")
    assert "(20, 0, 3000) m lies 2994 m outside" in env["error"]
    near = {"lightship": {"mass": 1400, "cog": [20, 0, 3]}}
    assert handle({"command": "equilibrium", "loading": near}, payload=payload)["ok"] is True


# -- duplicate keys in the JSON that crosses the transport ------------------------------

def test_a_reply_with_a_key_twice_is_refused_naming_the_request(tmp_path):
    # Before: json.loads kept the last "protocol" silently and the reply was taken.
    fake = tmp_path / "dup_engine.py"
    fake.write_text("print('{\"ok\": true, \"protocol\": %d, "
                    "\"result\": {\"x\": 1, \"x\": 2}}')\n" % PROTOCOL)
    tr = SubprocessTransport(command=[sys.executable, str(fake)], env=ENV)
    with pytest.raises(TrihydroError) as e:
        tr.run({"command": "ping"})
    assert str(e.value) == ('subprocess: the reply to the request "ping": JSON: duplicate key '
                            '"x" in one object (keys "x"); each key may appear once')


def test_in_process_replies_are_held_to_the_same_rule(monkeypatch):
    # A dict with keys 1 and "1" dumps as one JSON object holding "1" twice.
    monkeypatch.setattr(transport, "handle", lambda request, payload=None, body=None: {
        "ok": True, "protocol": PROTOCOL, "result": {1: "a", "1": "b"}})
    env = InProcessTransport().envelope({"command": "ping"})
    assert env == {"ok": False, "protocol": PROTOCOL, "error": (
        'in-process: the reply to the request "ping": JSON: duplicate key "1" in one object '
        '(keys "1"); each key may appear once')}


def test_parse_request_refuses_a_key_twice():
    from trihydro.service.protocol import parse_request
    assert parse_request('{"command": "ping"}') == {"command": "ping"}
    with pytest.raises(TrihydroError) as e:
        parse_request('{"command": "gz", "heels": [0], "heels": [10]}', "run --request")
    assert str(e.value).startswith("run --request: the request '{\"command\": \"gz\", ")
    assert str(e.value).endswith(': JSON: duplicate key "heels" in one object (keys '
                                 '"command", "heels"); each key may appear once')
    with pytest.raises(TrihydroError, match="run: the request '{': not JSON"):
        parse_request("{")


def test_run_refuses_a_key_given_twice_in_the_request_or_the_payload(tmp_path, payload):
    from conftest import run_cli
    r = run_cli("run", "--request", '{"command": "ping", "command": "gz"}')
    env = json.loads(r.stdout)
    assert env["ok"] is False and 'duplicate key "command"' in env["error"]
    assert env["error"].startswith("run: the request")
    p = tmp_path / "p.json"
    text = json.dumps(payload)
    p.write_text(text[:-1] + ', "units": "m"}')          # "units" a second time
    r = run_cli("run", "--payload", p, "--request", '{"command": "hydrostatics", '
                '"drafts": [3.0]}')
    env = json.loads(r.stdout)
    assert env["ok"] is False and 'duplicate key "units"' in env["error"]
    assert "run: the payload" in env["error"]


def test_a_criteria_curve_out_of_order_is_refused_not_sorted(payload):
    """heel must be strictly increasing (docs/criteria.md): 0, 40, 30 was sorted into
    another curve (F20); a repeat and a step back say the same."""
    for heel, msg in (([0, 40, 30, 90], "40 then 30 at entries 2 and 3"),
                      ([0, 10, 10, 90], "10 then 10 at entries 2 and 3"),
                      ([0, 10, 5, 90], "10 then 5 at entries 2 and 3")):
        env = handle({"command": "criteria", "curve": {"heel": heel, "gz": [0, 1, 0.5, 0],
                                                       "gm0": 1}}, payload=payload)
        assert env["ok"] is False
        assert env["error"] == ("request 'criteria': \"curve\" heel must be strictly "
                                "increasing (deg, body axes): " + msg)
    # A port-listed curve (side -1) is read on its side, increasing in body axes.
    env = handle({"command": "criteria",
                  "curve": {"heel": [-90, -30, -10, 0], "gz": [0, -0.5, -1, 0], "gm0": 1,
                            "side": -1}}, payload=payload)
    assert "strictly increasing" not in env.get("error", "")


def test_engine_requests_check_x_ref(payload):
    """The engine's x_ref by the rule of the command line's --x-ref: on the hulls."""
    for cmd in ({"command": "hydrostatics", "drafts": [3.0]},
                {"command": "gz", "mass": 1200, "cog": [20, 0, 2], "heels": [0, 10]}):
        env = handle(dict(cmd, x_ref=1e308), payload=payload)
        assert env == {"ok": False, "protocol": PROTOCOL, "error": (
            "request %r: x_ref 1e+308: outside the hulls' length (x 0..40 m); it is the "
            "station of the drafts 'amidships' and of the midship section" % cmd["command"])}
        assert handle(dict(cmd, x_ref=2.5), payload=payload)["ok"] is True


# -- request fields are typed and known (findings G3, G4, G5, G6) ------------------------

_GZ = {"command": "gz", "mass": 1400, "cog": [20, 0, 3], "heels": [0, 10],
       "criteria": "none"}
_CURVE = {"heel": [0, 10, 20], "gz": [0, 0.2, 0.4]}


@pytest.mark.parametrize("request_, expect", [
    # A string is no list: never read character by character.
    ({"command": "hydrostatics", "drafts": "12"},
     "request 'hydrostatics': drafts must be a list of numbers (got the string \"12\")"),
    ({"command": "equilibrium", "mass": 1400, "cog": "501"},
     "request 'equilibrium': cog must be [x, y, z] (3 numbers) (got the string \"501\")"),
    (dict(_GZ, downflooding=[{"name": "v", "point": "123"}]),
     "request 'gz': downflooding[0].point must be [x, y, z] (3 numbers) (got the string "
     "\"123\")"),
    # true is no number, nor a string of digits.
    ({"command": "equilibrium", "mass": True, "cog": [20, 0, 3]},
     "request 'equilibrium': mass must be a positive number (got true)"),
    ({"command": "equilibrium", "mass": "1400", "cog": [20, 0, 3]},
     "request 'equilibrium': mass must be a positive number (got the string \"1400\")"),
    ({"command": "hydrostatics", "drafts": [1, True]},
     "request 'hydrostatics': drafts[1] must be a number (got true)"),
    ({"command": "hydrostatics", "drafts": [2], "heel": True},
     "request 'hydrostatics': heel must be a number (got true)"),
    ({"command": "hydrostatics", "drafts": [2], "loops": "false"},
     "request 'hydrostatics': loops must be true or false (got the string \"false\")"),
    ({"command": "tank", "fill": True}, "request 'tank': fill must be a number (got true)"),
    # A boolean is a JSON boolean: the string "false" is not "not progressive".
    ({"command": "damage", "mass": 1400, "cog": [20, 0, 3],
      "cases": [{"name": "a", "compartments": ["x"]}],
      "openings": [{"point": [1, 2, 3], "progressive": "false"}]},
     "request 'damage': openings[0].progressive must be true or false (got the string "
     "\"false\")"),
    ({"command": "equilibrium", "mass": 1400, "cog": [20, 0, 3],
      "allow_outside_cog": "yes"},
     "request 'equilibrium': allow_outside_cog must be true or false (got the string "
     "\"yes\")"),
    # What raised ValueError / TypeError out of handle() (G5).
    (dict(_GZ, downflooding=[{"name": "v", "point": [1, 2]}]),
     "request 'gz': downflooding[0].point must be [x, y, z] (3 numbers; got 2: [1, 2])"),
    (dict(_GZ, downflooding=[{"name": "v", "point": [1, 2, 3, 4]}]),
     "request 'gz': downflooding[0].point must be [x, y, z] (3 numbers; got 4: "),
    (dict(_GZ, downflooding=[[1, 2, 3]]),
     "request 'gz': downflooding[0] must be an object (got [1, 2, 3])"),
    (dict(_GZ, criteria=123), "request 'gz': criteria must be a string or an object "
                              "(got 123)"),
    ({"command": "criteria", "curve": dict(_CURVE, gm0="abc")},
     "request 'criteria': curve.gm0 must be a number (got the string \"abc\")"),
    ({"command": "criteria", "curve": dict(_CURVE, theta_f="x")},
     "request 'criteria': curve.theta_f must be a number (got the string \"x\")"),
    ({"command": "criteria", "curve": dict(_CURVE, side="-1")},
     "request 'criteria': curve.side must be 1 or -1 (the side of the list; got \"-1\")"),
    ({"command": "criteria", "curve": _CURVE, "weather": "model",
      "weather_defaults": {"displacement": "x"}},
     "request 'criteria': weather_defaults.displacement must be a number (got the string "
     "\"x\")"),
    # An unknown key is refused, with the near one (G6); an empty list is not the default.
    ({"command": "hydrostatics", "draft": [1.5]},
     "request 'hydrostatics': unknown key \"draft\" (did you mean \"drafts\"?) (known: "
     "command, protocol, drafts, rho, x_ref, heel, trim, loops, max_points)"),
    (dict(_GZ, downflodding=[]), "request 'gz': unknown key \"downflodding\" (did you mean "
                                 "\"downflooding\"?)"),
    (dict(_GZ, fixedtrim=5), "request 'gz': unknown key \"fixedtrim\" (did you mean "
                             "\"fixed_trim\"?)"),
    ({"command": "criteria", "curve": dict(_CURVE, gmo=1.0)},
     "request 'criteria': curve: unknown key \"gmo\" (did you mean \"gm0\"?)"),
    (dict(_GZ, downflooding=[{"nmae": "v", "point": [1, 2, 3]}]),
     "request 'gz': downflooding[0]: unknown key \"nmae\" (did you mean \"name\"?)"),
    ({"command": "ping", "verbose": True},
     "request 'ping': unknown key \"verbose\" (known: command, protocol)"),
    (dict(_GZ, heels=[]), "request 'gz': heels is an empty list: give at least one value, "
                          "or leave the key out for the default"),
])
def test_request_fields_are_typed_and_known(payload, request_, expect):
    env = handle(request_, payload=payload)
    assert env["ok"] is False
    assert env["error"].startswith(expect), env["error"]
    assert "\n" not in env["error"]


def test_trihydro_run_answers_a_bad_field_or_a_file_that_is_not_text(tmp_path, capsys,
                                                                     payload):
    pay = tmp_path / "p.json"
    pay.write_text(json.dumps(payload))
    req = tmp_path / "r.json"
    req.write_text(json.dumps(dict(_GZ, downflooding=[{"name": "v", "point": [1, 2]}])))
    main(["run", "--payload", str(pay), "--request", "@" + str(req)])
    env = json.loads(capsys.readouterr().out)
    assert env["ok"] is False and env["error"].startswith(
        "request 'gz': downflooding[0].point must be [x, y, z]")
    # A .3dm (binary) given for the payload or the request: the envelope says so.
    binary = tmp_path / "m.3dm"
    binary.write_bytes(b"3D Geometry File Format \xdf\xff\x00")
    main(["run", "--payload", str(binary), "--request", '{"command": "hydrostatics"}'])
    env = json.loads(capsys.readouterr().out)
    assert env["ok"] is False and env["error"].startswith(
        "run: the payload %s is not UTF-8 text (" % binary)
    main(["run", "--request", "@" + str(binary)])
    env = json.loads(capsys.readouterr().out)
    assert env["ok"] is False and env["error"].startswith(
        "run: the request @%s is not UTF-8 text (" % binary)


def test_an_unexpected_exception_is_an_error_that_says_it_is_internal(payload,
                                                                      monkeypatch):
    from trihydro.service import protocol

    def broken(body, req):
        raise ZeroDivisionError("float division by zero")

    monkeypatch.setattr(protocol, "_equilibrium", broken)
    env = handle({"command": "equilibrium", "mass": 1400, "cog": [20, 0, 3]},
                 payload=payload)
    assert env["ok"] is False and env["internal"] is True
    assert env["error"].startswith("internal error (ZeroDivisionError: float division by "
                                   "zero at tests/test_protocol.py:")
    assert env["error"].endswith("a bug in trihydro, not in the request; please report "
                                 "it with the request and the model")


def test_good_requests_still_run(payload):
    env = handle(dict(_GZ, downflooding=[{"name": "v", "point": [20, -5, 5.5]}],
                      heels=list(range(0, 61, 5)), allow_outside_cog=False,
                      fixed_trim=None), payload=payload)
    assert env["ok"] is True and env["result"]["summary"]["theta_f_point"] == "v"
    env = handle({"command": "damage", "mass": 1400, "cog": [20, 0, 3],
                  "cases": [{"name": "a", "compartments": ["x"]}],
                  "openings": [{"point": [1, 2, 3], "progressive": False}]},
                 payload=payload)
    # The opening is read; the case then fails on the model (no compartment "x").
    assert env["ok"] is False and 'unknown compartment(s) "x"' in env["error"]


# -- the solves budget of the CLI (finding G13) -----------------------------------------

def test_requests_are_held_to_the_solves_budget(payload):
    heels = [i * 0.0009 for i in range(99990)]
    env = handle(dict(_GZ, heels=heels), payload=payload)
    assert env["ok"] is False
    assert env["error"] == ("request 'gz': 99990 heels (one equilibrium solve each): 99990 "
                            "solves on a model of 12 triangles, more than the limit of "
                            "50000 (raise it with \"max_solves\": N)")
    env = handle(dict(_GZ, heels=heels[:30000], criteria=None), payload=payload)
    assert env["ok"] is False and env["error"].startswith(
        "request 'gz': 30000 heels (one equilibrium solve each, twice for the weather "
        "criterion): 60000 solves")
    env = handle(dict(_GZ, heels=[0.0] * 200000), payload=payload)
    assert env["ok"] is False and env["error"] == (
        "request 'gz': heels: 200000 values, more than the limit of 100000 (raise it with "
        "\"max_points\": N)")
    env = handle(dict(_GZ, heels=[0, 10, 20], max_solves=2), payload=payload)
    assert env["ok"] is False and "3 solves on a model of 12 triangles, more than the " \
        "limit of 2" in env["error"]
    assert handle(dict(_GZ, heels=[0, 10, 20], max_solves=3), payload=payload)["ok"]
    assert handle(dict(_GZ, max_solves=0), payload=payload)["error"] == (
        "request 'gz': max_solves must be a whole number of 1 or more (got 0)")
    cases = [{"name": "c%d" % i, "compartments": ["x"]} for i in range(5000)]
    env = handle({"command": "damage", "mass": 1400, "cog": [20, 0, 3], "cases": cases},
                 payload=payload)
    assert env["ok"] is False and env["error"] == (
        "request 'damage': 5000 cases × 26 solves (the heels of the residual curve, the "
        "equilibrium): 130000 solves on a model of 12 triangles, more than the limit of "
        "50000 (raise it with \"max_solves\": N)")
    env = handle({"command": "damage", "mass": 1400, "cog": [20, 0, 3], "cases": cases[:2],
                  "method": "added-weight", "stages": 10, "heels": [0, 5], "max_solves": 20},
                 payload=payload)
    assert env["ok"] is False and env["error"].startswith(
        "request 'damage': 2 cases × 13 solves (the heels of the residual curve, the "
        "equilibrium, the stages): 26 solves")


def test_an_open_boat_s_curve_is_judged_alike_by_th_gz_and_th_criteria():
    # TH Criteria judges TH GZ's curve (rhino.convert.criteria_request): an open boat's
    # curve ends at its rim, so its checks at 30 deg fail in both; TH Criteria had no way
    # to say so (floods_at_end was refused as a curve key) and asked for more heels.
    import numpy as np
    from trihydro.rhino.convert import criteria_request
    v, f = shapes.box(10.0, 4.0, 2.0)
    f = f[~np.all(v[f][:, :, 2] == 2.0, axis=1)]
    body = Body([Component("boat", "hull", v, f)])
    gz = unwrap(handle({"command": "gz", "mass": 40.0, "cog": [5.0, 0.0, 0.8],
                        "heels": [float(h) for h in range(0, 91)], "weather": "none"},
                       body=body))
    assert gz["summary"]["floods_at_end"] is True and gz["passed"] is False
    req = criteria_request(gz, None, None, "none")
    assert req["curve"]["floods_at_end"] is True
    cr = unwrap(handle(req, body=body))
    rows = {r["id"]: (r["actual"], r["passed"]) for r in cr["criteria"]}
    assert rows == {r["id"]: (r["actual"], r["passed"]) for r in gz["criteria"]}
    assert rows["area_0_30"] == (None, False) and rows["gz_30"] == (None, False)
    bad = dict(req, curve=dict(req["curve"], floods_at_end="yes"))
    with pytest.raises(TrihydroError, match="floods_at_end must be true or false"):
        unwrap(handle(bad, body=body))
