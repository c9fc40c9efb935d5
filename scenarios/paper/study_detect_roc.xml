<?xml version="1.0" encoding="UTF-8"?>
<!-- Detectors on the paper string (experiment_detect.xml): the baseline and Cases 1-6, each with
     20 noise seeds, 140 embedded-SUMO runs. The baseline's runs are the attack-free ones of the ROC
     curves, and they show the thresholds of experiment_detect.xml raise no alarm over 20 seeds.
       acc-attack sweep scenarios/paper/study_detect_roc.xml (option) out out/detect_roc (option) jobs 2
       acc-attack roc out/detect_roc -->
<study experiment="experiment_detect.xml">
    <attackFiles values="attacks/baseline.xml attacks/case1.xml attacks/case2.xml attacks/case3.xml
                         attacks/case4.xml attacks/case5.xml attacks/case6.xml"/>
    <noiseSeeds from="1" count="20"/>
    <engine name="sumo"/>
</study>
