<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's cases with the rdc detector as the mitigation's trigger (experiment_mitigate_rdc.xml),
     without mitigation and with each of the four actions, noise seed 1: 35 embedded-SUMO runs.
     results.csv: asv_mps, fuel_mean_l, collisions, first_collision_s, mitigation.first_switch_s per
     attacks and mitigation_action (docs/mitigation.md).
       acc-attack sweep scenarios/paper/study_mitigate_rdc.xml (option) out out/mitigate_rdc (option) jobs 2 -->
<study experiment="experiment_mitigate_rdc.xml">
    <attackFiles values="attacks/baseline.xml attacks/case1.xml attacks/case2.xml attacks/case3.xml
                         attacks/case4.xml attacks/case5.xml attacks/case6.xml"/>
    <mitigationActions values="none takeover conservative fusion brake"/>
    <engine name="sumo"/>
</study>
