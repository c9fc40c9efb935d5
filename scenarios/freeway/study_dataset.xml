<?xml version="1.0" encoding="UTF-8"?>
<!-- A labelled dataset on the freeway (experiment_detect.xml: 600 s, radar noise, four detectors on
     every ACC vehicle): attack-free, an attack in C (attacks/stealthy.xml) and one outside C
     (attacks/outside_c.xml) on half of the ACC fleet during [300, 600) s, 2 noise seeds: 6 runs.
     Rows are sampled every second (the experiment's <output period="1">).
       acc-attack dataset scenarios/freeway/study_dataset.xml (option) out out/dataset_freeway (option) jobs 2 -->
<study experiment="experiment_detect.xml">
    <attackFiles values="attacks/baseline.xml attacks/stealthy.xml attacks/outside_c.xml"/>
    <noiseSeeds values="1 2"/>
    <engine name="sumo"/>
</study>
