"""Physical constants of the engine (SI with masses in tonnes: t, m, s).

Imports nothing (the plugin reads them without numpy).
"""

#: Standard gravity (m/s²), the CGPM value. (The IS Code's weather criterion writes its
#: own g = 9.81: see :data:`trihydro.stability.criteria.weather.G_WEATHER`.)
G = 9.80665

#: Sea water density (t/m³), the default of every command and request.
RHO_SEA = 1.025

#: Fresh water density (t/m³).
RHO_FRESH = 1.000

#: The densest fluid or water (t/m³) a density may give: above it a value is taken as
#: kg/m³ (:func:`trihydro.hydro.tanks.check_density_unit`).
MAX_DENSITY = 25.0

#: Default heels of a GZ curve (deg): START, STOP (included), STEP. One grid for the
#: ``gz``/``criteria``/``limiting-kg``/``report`` commands, ``draw --gz``, the service's
#: ``gz`` request without ``heels`` and the plugin, so that one condition gets one
#: criteria table wherever it is computed.
DEFAULT_HEEL_RANGE = (0, 90, 1)

#: :data:`DEFAULT_HEEL_RANGE` as the text of a ``--heel`` option.
DEFAULT_HEEL_TEXT = "%d:%d:%d" % DEFAULT_HEEL_RANGE

#: :data:`DEFAULT_HEEL_RANGE` as the heels themselves (deg).
DEFAULT_HEELS = tuple(float(h) for h in range(DEFAULT_HEEL_RANGE[0],
                                              DEFAULT_HEEL_RANGE[1] + 1,
                                              DEFAULT_HEEL_RANGE[2]))
