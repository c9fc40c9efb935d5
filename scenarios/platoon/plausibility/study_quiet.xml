<?xml version="1.0" encoding="UTF-8"?>
<!-- The attack-free platoon of ../experiment_detect.xml (radar noise, the five detectors) over
     noise seeds 1-20: the plausibility detector's false alarms (docs/detection.md). -->
<study experiment="../experiment_detect.xml">
    <noiseSeeds from="1" count="20"/>
</study>
