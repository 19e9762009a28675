"""Steady spins of an aircraft (docs/spin.md): one module per analysis.

* :mod:`.equilibrium`: wings-level equilibria of the rotary-balance condition;
* :mod:`.sideslip`: the rolling moment balanced by sideslip;
* :mod:`.helical`: the full steady spin on a helix;
* :mod:`.stability`: the linearised 6-DOF model about a steady spin;
* :mod:`.entry`: a spin entry and recovery flown in the 6-DOF engine;
* :mod:`.survey`: all of them for one tail, as ``flightdyn spin-modes`` runs them;
* :mod:`.controls`, :mod:`.mass`: the control settings and the mass data they share.
"""
