"""Hovering relays: the power a relay pays to hold its height, and for how long it can.

A relay that hovers at a height H instead of landing sees the air-to-ground link of
:func:`optim.model.propagation.air_to_ground_link_path_loss_dB` (a longer hop than two antennas a few
decimetres above the ground), but it draws the hover power P(0) from its battery and cannot
recharge from its panel while airborne. Its endurance after a full charge is

.. math:: t_{hover} = \\frac{E_0}{P(0) + P_t}

with the transmit power P_t added to P(0) as in Eq. 5 of [1] (in watts). P(0) comes from the
rotor model of [2] (:func:`optim.model.propulsion.hover_power`) for rotorcraft entries; for datasheet
drones, which publish no rotor data, the calibrated flight power E_0 / t_f (the battery emptied
in the published flight time) stands in for it: a proxy, since a multirotor's hover power and
its power in forward flight differ.

References
----------
.. [1] Yan, Yang, Chen, Fahmy, the battery-weight paper, Eq. 5 (full entry in
   :mod:`optim.model.link`).
.. [2] Zeng, Xu, Zhang, Energy minimization for wireless communication with rotary-wing UAV,
   2019, :doi:`10.1109/TWC.2019.2902559` (the rotor model of :mod:`optim.model.propulsion`).
"""

from __future__ import annotations

import numpy as np

#: Default height of a hovering relay [m] (below the 120 m ceiling of the EU open category).
DEFAULT_HOVER_HEIGHT = 100.0
#: Default antenna height of a landed relay [m].
DEFAULT_ANTENNA_HEIGHT = 0.3
#: Default half-duplex relay factor of the end-to-end throughput [-].
DEFAULT_RELAY_FACTOR = 0.5


def datasheet_hover_power(battery_energy, flight_time):
    """Calibrated power of a datasheet drone, E_0 / t_f, the proxy for its hover power P(0).

    Parameters
    ----------
    battery_energy, flight_time : array_like
        Battery energy E_0 = C_b U_b [J] and published flight time t_f [s].

    Returns
    -------
    numpy.ndarray
        E_0 / t_f [W].
    """
    return np.asarray(battery_energy, dtype=float) / np.asarray(flight_time, dtype=float)


def rotor_hover_power(mass, rotor=None):
    """Hover power P(0) of a rotorcraft entry ([2], Eq. 64 at V = 0; [1], Eq. 2).

    Parameters
    ----------
    mass : array_like
        Total mass [kg].
    rotor : optim.model.propulsion.Rotor, optional
        Rotor parameters; the rotor of [2], Table I by default [-].

    Returns
    -------
    numpy.ndarray
        P(0) [W].
    """
    from optim.model.propulsion import hover_power

    return hover_power(mass, rotor)


def hover_endurance(battery_energy, hover_power, transmit_power_dBm=None):
    """How long a fully charged relay hovers, E_0 / (P(0) + P_t) ([1], tau of Eq. 5).

    Parameters
    ----------
    battery_energy : array_like
        Battery energy E_0 [J].
    hover_power : array_like
        Hover power P(0) [W].
    transmit_power_dBm : array_like, optional
        Transmit power P_t added to P(0) in watts as in [1], Eq. 5; None for none [dBm].

    Returns
    -------
    numpy.ndarray
        Hover endurance [s].
    """
    power = np.asarray(hover_power, dtype=float)
    if transmit_power_dBm is not None:
        from optim.model.link import transmit_power_term

        power = power + transmit_power_term(transmit_power_dBm, "si")
    return np.asarray(battery_energy, dtype=float) / power


def chain_throughput(hop_distance, hops, radio=None, relay="ground", antenna_height=DEFAULT_ANTENNA_HEIGHT,
                     hover_height=DEFAULT_HOVER_HEIGHT, relay_factor=DEFAULT_RELAY_FACTOR, *, model=None,
                     environment=None):
    """End-to-end throughput of the chain: the slowest hop's Shannon rate times a relay factor.

    Parameters
    ----------
    hop_distance : array_like
        Longest hop of the chain, min(hop length, D) [m].
    hops : array_like
        Number of links n; the relay factor applies where n >= 2 (a node forwards) [-].
    radio : RadioParameters or str, optional
        Radio [-].
    relay : {"ground", "hover"}
        Relay placement, see :func:`optim.model.radio.relay_geometry` [-].
    antenna_height, hover_height : array_like
        Antenna height of landed nodes, height of hovering relays [m].
    relay_factor : float
        Share of the hop rate left end to end; 1/2 for half-duplex relays that receive and
        send in turn [-].
    model : str, optional
        Path-loss model overriding the placement's [-].
    environment : optim.model.link.LinkParameters, optional
        Environment of the air-to-ground model [-].

    Returns
    -------
    numpy.ndarray
        Throughput, NaN where the hop distance is NaN [bit/s].
    """
    from optim.model import radio as radiolink
    from optim.errors import check_positive

    check_positive("relay_factor", relay_factor)
    if relay_factor > 1:
        from optim.errors import InputError

        raise InputError(f"relay_factor: got {relay_factor:g}, allowed: a number in (0, 1]")
    default_model, ht, hr = radiolink.relay_geometry(relay, antenna_height, hover_height)
    rate = radiolink.shannon_rate(hop_distance, radio, model or default_model, ht, hr, environment)
    return np.where(np.asarray(hops, dtype=float) >= 2, relay_factor * rate, rate)
