<?xml version="1.0" encoding="UTF-8"?>
<!-- acc-attack synthesize on the paper string with radar noise and four detectors
     (experiment_detect.xml; issue 21, docs/synthesis.md): the attack template
     study_synthesize_attacks.xml (Case 3's form g1 = r1 s, the consistent relative speed, a
     smooth ramp-in of `ramp` seconds from 40 s). For each detector set (a target) the largest ASV
     such that every evaded detector's statistic from the attack's start on stays below its
     threshold x 0.9 on training noise seeds 1-20, no collision, in C at every time since onset.
     Searched on ODE euler (in memory), validated on held-out seeds 21-40 (never run by the
     search) and confirmed on embedded SUMO.
       acc-attack synthesize scenarios/paper/study_synthesize.xml (option) out out/synthesize (option) jobs 2 -->
<study experiment="experiment_detect.xml" attacks="study_synthesize_attacks.xml">
    <parameter name="r1" from="-1" to="0" count="2"/>
    <parameter name="ramp" from="1" to="40" count="2"/>
    <synthesize objective="asv" margin="0.1" global="GN_ISRES" globalEvals="60" population="12"
                localEvals="30" starts="1" seed="1" confirm="sumo">
        <trainingSeeds from="1" count="20"/>
        <heldOutSeeds from="21" count="20"/>
        <target id="none" evade=""/>
        <target id="consistency" evade="consistency"/>
        <target id="kalman" evade="kalman"/>
        <target id="rdc" evade="rdc"/>
        <target id="crosscheck" evade="crosscheck"/>
        <target id="consistency_kalman" evade="consistency kalman"/>
        <target id="all" evade="all" best="true"/>
    </synthesize>
</study>
