<?xml version="1.0" encoding="UTF-8"?>
<!-- acc-attack synthesize with no detector (experiment.xml has none, no noise: one deterministic
     run per evaluation): linear attacks g1 = r1 s, g2 = r2 dv over r1, r2 in [-1.5, 0]; C is
     [-1, 0]^2 (seed eq. 3.19), the maximum lies on its corner r1 = r2 = -1 (ASV 7.295). -->
<study experiment="../../../scenarios/paper/experiment.xml"
       attacks="../../../scenarios/paper/study_linear_attacks.xml">
    <parameter name="r1" from="-1.5" to="0" count="2"/>
    <parameter name="r2" from="-1.5" to="0" count="2"/>
    <engine name="ode"/>
    <synthesize objective="asv" global="GN_ISRES" globalEvals="100" population="20" localEvals="80"
                confirm="sumo" checkSamples="101" checkProfileSamples="2">
        <target id="none" evade=""/>
    </synthesize>
</study>
