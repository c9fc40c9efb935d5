<?xml version="1.0" encoding="UTF-8"?>
<!-- acc-attack synthesize with the safety objective ttc (issue 31, docs/synthesis.md "Safety
     objectives"): on the paper string with safety measures (experiment_safety.xml: no noise, no
     detector), the attack of study_synthesize_ttc_attacks.xml (a gap-shrinking offset g1 = c with
     the consistent relative speed, a smooth ramp-in of `ramp` seconds from 40 s) that brings v2
     closest to v1 (smallest
     true min TTC, capped at 60 s) while staying in C and without a collision. Searched on ODE
     euler, confirmed on embedded SUMO.
       acc-attack synthesize scenarios/paper/study_synthesize_ttc.xml (option) out out/synthesize_ttc -->
<study experiment="experiment_safety.xml" attacks="study_synthesize_ttc_attacks.xml">
    <parameter name="c" from="0" to="57" count="2"/>
    <parameter name="ramp" from="1" to="40" count="2"/>
    <synthesize objective="ttc" ttcCap="60" global="GN_ISRES" globalEvals="40" population="10"
                localEvals="20" starts="1" seed="1" confirm="sumo">
        <target id="none" evade=""/>
    </synthesize>
</study>
