<?xml version="1.0" encoding="UTF-8"?>
<!-- acc-attack synthesize objective="tet" (issue 31): the gap-shrinking offset of
     study_synthesize_ttc_attacks.xml on experiment_safety.xml (TTC threshold 3 s), the time v2
     spends below 3 s of TTC maximised without a collision. A small budget. -->
<study experiment="../../../scenarios/paper/experiment_safety.xml"
       attacks="../../../scenarios/paper/study_synthesize_ttc_attacks.xml">
    <parameter name="c" from="0" to="57" count="2"/>
    <parameter name="ramp" from="1" to="40" count="2"/>
    <synthesize objective="tet" global="GN_ISRES" globalEvals="30" population="10" localEvals="10"
                confirm="sumo" checkSamples="101" checkProfileSamples="2">
        <target id="none" evade=""/>
    </synthesize>
</study>
