<?xml version="1.0" encoding="UTF-8"?>
<!-- Remark 3.4 of the seed: linear attacks g1 = r1 s, g2 = r2 dv on the paper's string
     (experiment.xml), r1 and r2 over [-1, 0] (the stealth set C, eq. 3.19), on the ODE engine
     (euler: SUMO's own update, so SUMO confirms the numbers). 11 x 11 = 121 runs.
       acc-attack sweep scenarios/paper/study_linear.xml (option) out out/study_linear (option) jobs 2
       acc-attack optimize scenarios/paper/study_linear.xml (option) maximize asv_mps (option) out out/worst -->
<study experiment="experiment.xml" attacks="study_linear_attacks.xml">
    <parameter name="r1" from="-1" to="0" count="11"/>
    <parameter name="r2" from="-1" to="0" count="11"/>
    <engine name="ode"/>
</study>
