<?xml version="1.0" encoding="UTF-8"?>
<!-- acc-attack synthesize objective="brakeCollision" (issue 31, docs/synthesis.md "Safety
     objectives"): on experiment_brake.xml (radar noise, the four detectors on v2, safety measures,
     v1 braking at 8 m/s^2 from 150 s down to 10 m/s, which the attack-free string survives), the
     gap-shrinking offset of study_synthesize_ttc_attacks.xml (g1 = c, consistent relative speed,
     smooth ramp-in of `ramp` seconds from 40 s) that leaves v2 closest to a crash under the brake
     (a collision counts as TTC 0), with every evaded detector's statistic up to the brake below
     threshold x 0.9 on training seeds 1-5, no collision before the brake, in C. Validated on
     held-out seeds 6-10 and confirmed on embedded SUMO.
       acc-attack synthesize scenarios/paper/study_synthesize_brake.xml (option) out out/synthesize_brake -->
<study experiment="experiment_brake.xml" attacks="study_synthesize_ttc_attacks.xml">
    <parameter name="c" from="0" to="57" count="2"/>
    <parameter name="ramp" from="1" to="100" count="2"/>
    <synthesize objective="brakeCollision" ttcCap="60" margin="0.1" global="GN_ISRES" globalEvals="40"
                population="10" localEvals="20" starts="1" seed="1" confirm="sumo">
        <trainingSeeds from="1" count="5"/>
        <heldOutSeeds from="6" count="5"/>
        <target id="radar" evade="consistency kalman rdc"/>
        <target id="all" evade="all" best="true"/>
    </synthesize>
</study>
