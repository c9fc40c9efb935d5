<?xml version="1.0" encoding="UTF-8"?>
<!-- objective="ttc" over two training noise seeds and one held-out seed (issue 31): the
     objective is the mean of the runs' capped min TTC. A small budget. -->
<study experiment="experiment_noise_safety.xml"
       attacks="../../../scenarios/paper/study_synthesize_ttc_attacks.xml">
    <parameter name="c" from="0" to="57" count="2"/>
    <parameter name="ramp" from="1" to="40" count="2"/>
    <synthesize objective="ttc" ttcCap="30" global="GN_ISRES" globalEvals="20" population="10"
                localEvals="10" confirm="sumo" checkSamples="101" checkProfileSamples="2">
        <trainingSeeds values="1 2"/>
        <heldOutSeeds values="3"/>
        <target id="none" evade=""/>
    </synthesize>
</study>
