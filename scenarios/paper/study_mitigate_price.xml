<?xml version="1.0" encoding="UTF-8"?>
<!-- The price of the mitigation on the paper string (experiment_mitigate.xml): the attack-free
     baseline without mitigation and with each of its four actions, over 20 noise seeds: 100
     embedded-SUMO runs. results.csv: mitigation.false_switches, mitigation.time_in_fallback_s,
     asv_mps, fuel_mean_l, network.throughput_vph per mitigation_action and noise_seed
     (docs/mitigation.md).
       acc-attack sweep scenarios/paper/study_mitigate_price.xml (option) out out/paper_price (option) jobs 2 -->
<study experiment="experiment_mitigate.xml">
    <attackFiles values="attacks/baseline.xml"/>
    <mitigationActions values="none takeover conservative fusion brake"/>
    <noiseSeeds from="1" count="20"/>
    <engine name="sumo"/>
</study>
