<?xml version="1.0" encoding="UTF-8"?>
<!-- objective="brakeCollision" (issue 31) on experiment_brake.xml (v1 brakes at 8 m/s^2 from
     150 s to 10 m/s; the attack-free string survives it): the gap-shrinking offset evading the
     three radar-side detectors up to the brake on training seeds 1-2, held-out seed 3. A small
     budget. -->
<study experiment="../../../scenarios/paper/experiment_brake.xml"
       attacks="../../../scenarios/paper/study_synthesize_ttc_attacks.xml">
    <parameter name="c" from="0" to="57" count="2"/>
    <parameter name="ramp" from="1" to="100" count="2"/>
    <synthesize objective="brakeCollision" global="GN_ISRES" globalEvals="12" population="6"
                localEvals="4" confirm="sumo" checkSamples="101" checkProfileSamples="2">
        <trainingSeeds values="1 2"/>
        <heldOutSeeds values="3"/>
        <target id="radar" evade="consistency kalman rdc"/>
    </synthesize>
</study>
