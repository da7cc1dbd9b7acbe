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
