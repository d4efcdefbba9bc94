"""The leg under both schools of compliance (``python -m legsim.tools.leg_schools``).

Runs the leg at each foot stiffness of `runs.STIFFNESSES_N_PER_M` under the
paper's stiffness and impedance modes and the force school's force-based
impedance with little and with enough damping, plus the hybrid switch
(``leg-switch``) against the paper's impedance on the same task, and writes
``docs/leg_schools.md`` and its data ``docs/leg_schools.json`` (read by the
README's "which school where" table, `legsim.tools.readme`). Every number is
generated.
"""
