<?xml version="1.0" encoding="UTF-8"?>
<!-- A labelled dataset on the paper string (experiment_detect.xml: radar noise, four detectors):
     attack-free runs (attacks/baseline.xml), two attacks inside the stealthy set C and one outside
     it, each switched on and off at random, and the paper's Cases 3 (in C) and 5 (outside C),
     with 4 noise seeds: 6 x 4 = 24 embedded-SUMO runs of 200 s.
       acc-attack dataset scenarios/paper/study_dataset.xml (option) out out/dataset (option) jobs 2 -->
<study experiment="experiment_detect.xml">
    <attackFiles values="attacks/baseline.xml dataset/in_c_random.xml dataset/in_c_sine.xml
                         dataset/out_c_random.xml attacks/case3.xml attacks/case5.xml"/>
    <noiseSeeds from="1" count="4"/>
    <engine name="sumo"/>
</study>
