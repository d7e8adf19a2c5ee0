# The Panda with its published joint friction, for identification (`robotune identify`,
# `robotune excite`): the problem of ../panda_redundant.yaml (its path, limits, Franka's
# acceleration limits, the 2 kg payload) whose plant and nominal model also carry the
# friction of Gaz et al. 2019 (Table I; transcribed in the project spec, spec/robots.md):
#   tau_f = phi1 / (1 + e^(-phi2 (qd + phi3))) - phi1 / (1 + e^(-phi2 phi3)).
# Written in the chain's form F_c+ s+(qd) + F_c- s-(qd), s+- = (t +- t^2)/2, t = tanh(qd/w):
#   F_c+ = phi1 (1 - s0), F_c- = phi1 s0 (the sigmoid's limits for qd -> +-inf, where
#   s0 = 1 / (1 + e^(-phi2 phi3))), w = 2 / phi2 (its slope at the centre), no viscous term.
# Both are 0 at rest. Over qd = 1.5 sin(wt) rad/s this form is within 0.0018 N m RMS of the
# published sigmoid on every joint (0.0075 N m at most, on joint 3, from the shift phi3);
# with the default sharp sign (w = 1e-3 rad/s) it would be 0.02 to 0.16 N m off.
# `identify` on this problem fits F_v, F_c+ and F_c- per joint with these widths
# (identification.friction: model), and `nominal_validation_rms_torque` is the published
# model's prediction, its friction included.
extends: ../panda_redundant.yaml

robot:
  file: ../../robots/panda.yaml        # Gaz et al. 2019 (see the file)
  drives:                           # coulomb: [F_c+, F_c-] [N m]; coulomb_width: w [rad/s]
    joint1:    {coulomb: [0.24554, 0.30061], coulomb_width: 0.39077}
    joint2:    {coulomb: [0.38519, 0.48705], coulomb_width: 0.22061}
    joint3:    {coulomb: [0.39380, 0.24688], coulomb_width: 0.19732}
    joint4:    {coulomb: [0.57520, 0.70420], coulomb_width: 0.35776}
    joint5:    {coulomb: [0.37378, 0.46526], coulomb_width: 0.23961}
    joint6:    {coulomb: [0.17853, 0.12448], coulomb_width: 0.11673}
    joint7:    {coulomb: [0.27726, 0.28763], coulomb_width: 0.19350}

identification:
  friction: model
  noise_tau: 0.05                   # torque noise sigma [N m]
  noise_q: 1.0e-5                   # encoder noise [rad]: q-dot and q-double-dot from the filter
