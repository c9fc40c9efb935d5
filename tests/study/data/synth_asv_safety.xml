<?xml version="1.0" encoding="UTF-8"?>
<!-- objective="asv" on experiment_safety.xml (issue 31): confirmed on embedded SUMO, whose SSM
     device (from <safety>) runs once for the attack-free run and once for the best attack. -->
<study experiment="../../../scenarios/paper/experiment_safety.xml"
       attacks="../../../scenarios/paper/study_synthesize_attacks.xml">
    <parameter name="r1" from="-1" to="0" count="2"/>
    <parameter name="ramp" from="1" to="40" count="2"/>
    <synthesize objective="asv" global="GN_ISRES" globalEvals="10" population="10" localEvals="0"
                confirm="sumo" checkSamples="101" checkProfileSamples="2">
        <target id="none" evade=""/>
    </synthesize>
</study>
