<?xml version="1.0" encoding="UTF-8"?>
<!-- The price of the mitigation on the freeway at a sensitive trigger (experiment_mitigate_sensitive.xml:
     cross-check threshold 3): attack-free runs without
     mitigation and with each of its four actions, over 20 noise seeds: 100 embedded-SUMO runs of
     600 s. results.csv: mitigation.false_switches, mitigation.time_in_fallback_s, network.throughput_vph,
     network.fuel_total_l, per mitigation_action and noise_seed (docs/mitigation.md).
       acc-attack sweep scenarios/freeway/study_mitigate_price_sensitive.xml (option) out out/freeway_price_sensitive (option) jobs 2 -->
<study experiment="experiment_mitigate_sensitive.xml">
    <attackFiles values="attacks/baseline.xml"/>
    <mitigationActions values="none takeover conservative fusion brake"/>
    <noiseSeeds from="1" count="20"/>
    <engine name="sumo"/>
</study>
