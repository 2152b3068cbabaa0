"""optim: design relay chains of small solar-recharging drones.

The package is organised one module per domain:

- :mod:`optim.catalog`    drone and solar-cell catalogs (schema-checked at load)
- :mod:`optim.chain`      the datasheet chain model of [1] (range, hops, charge time, TJT, cost)
- :mod:`optim.propulsion` rotary-wing power models of [2] (Zeng's model) and datasheet calibration
- :mod:`optim.energy`     battery energy and the energy left for communication E_A2G of [2]
- :mod:`optim.link`       path loss and achievable rate
- :mod:`optim.battery`    solvers for the battery mass that maximises E_A2G
- :mod:`optim.search`     the joint discrete/continuous design search
- :mod:`optim.pareto`     non-dominated sets
- :mod:`optim.sweep`      chunked, resumable design-space sweeps

References
----------
.. [1] W. Woźniak, M. Jessa, "Selection of Solar Powered Unmanned Aerial Vehicles for a Long
   Range Data Acquisition Chain", Sensors 21 (2021) 2772.
.. [2] H. Yan, S.-H. Yang, Y. Chen, S. A. Fahmy, "Optimum Battery Weight for Maximizing
   Available Energy in UAV-Enabled Wireless Communications", IEEE Wireless Commun. Lett.
"""

__version__ = "0.1.0"
