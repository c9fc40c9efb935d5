<?xml version="1.0" encoding="UTF-8"?>
<!-- What the mitigation recovers on the freeway (experiment_mitigate.xml: every ACC vehicle switches
     when its cross-check alarms): attack-free, an attack in C (attacks/stealthy.xml) and one
     outside C (attacks/outside_c.xml), each on half of the ACC fleet during [300, 600) s, without
     mitigation and with each of the four actions, noise seed 1: 15 embedded-SUMO runs of 600 s.
       acc-attack sweep scenarios/freeway/study_mitigate_attacks.xml (option) out out/freeway_mitigate (option) jobs 2 -->
<study experiment="experiment_mitigate.xml">
    <attackFiles values="attacks/baseline.xml attacks/stealthy.xml attacks/outside_c.xml"/>
    <mitigationActions values="none takeover conservative fusion brake"/>
    <engine name="sumo"/>
</study>
