"""optim: design relay chains of small solar-recharging drones.

The package reads bottom-up, one layer importing only the layers below it:

- :mod:`optim.model`   pure physics in SI units: the chain model of [1], propulsion and energy of [2],
  links and radios, the sun, the chain-building schedule
- :mod:`optim.design`  design questions over the catalogs: ranking, selection, battery solvers, the
  joint search, Pareto fronts
- :mod:`optim.sweep`   chunked, resumable design-space sweeps
- :mod:`optim.cli`     the command line (the only place that speaks in flags and tables)

References
----------
.. [1] W. Woźniak, M. Jessa, "Selection of Solar Powered Unmanned Aerial Vehicles for a Long
   Range Data Acquisition Chain", Sensors 21 (2021) 2772.
.. [2] H. Yan, S.-H. Yang, Y. Chen, S. A. Fahmy, "Optimum Battery Weight for Maximizing
   Available Energy in UAV-Enabled Wireless Communications", IEEE Wireless Commun. Lett.
"""

__version__ = "0.1.0"
