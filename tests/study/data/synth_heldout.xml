<?xml version="1.0" encoding="UTF-8"?>
<!-- A small synthesis against consistency + Kalman with training seeds 1-2 and held-out seeds
     101-102 (the test records every run's noise seed and phase). -->
<study experiment="../../../scenarios/paper/experiment_detect.xml"
       attacks="../../../scenarios/paper/study_synthesize_attacks.xml">
    <parameter name="r1" from="-1" to="0" count="2"/>
    <parameter name="ramp" from="5" to="30" count="2"/>
    <engine name="ode"/>
    <synthesize objective="asv" globalEvals="8" population="4" localEvals="4" confirm="sumo"
                checkSamples="101" checkProfileSamples="3">
        <trainingSeeds values="1 2"/>
        <heldOutSeeds values="101 102"/>
        <target id="ck" evade="consistency kalman"/>
    </synthesize>
</study>
