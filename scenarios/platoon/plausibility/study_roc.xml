<?xml version="1.0" encoding="UTF-8"?>
<!-- ROC curves and a labelled dataset of the platoon: attack-free and replay.xml runs over noise
     seeds 1-4 (docs/detection.md, "Beacon plausibility"). -->
<study experiment="../experiment_detect.xml">
    <attackFiles values="../attacks/baseline.xml replay.xml"/>
    <noiseSeeds from="1" count="4"/>
</study>
