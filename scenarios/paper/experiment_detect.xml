<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper experiment (experiment.xml) with radar noise and four detectors on the ACC vehicle v2.
     Noise: 3GPP TR 22.837 (Table "typical automotive radar KPIs", long-range radar) gives a range
     accuracy of +-0.1 to +-0.4 m and a velocity accuracy of +-0.03 to +-0.12 m/s; taken here as one
     standard deviation, sigma_s = 0.2 m and sigma_dv = 0.1 m/s.
     Thresholds: chosen so that the attack-free baseline raises no alarm over noise seeds 1-20
     (study_detect_baseline.xml; the largest statistic of each detector over those 20 runs is in
     docs/detection.md, each threshold is well above it).
       acc-attack run scenarios/paper/experiment_detect.xml (option) attacks scenarios/paper/attacks/case5.xml -->
<experiment>
    <sumo config="paper.sumocfg" step-length="0.1" end="200"/>
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="1000"/>
    <acc vehicles="v2" controller="ovrv"/>
    <profile vehicles="v1" speed="21"/>
    <attacks file="attacks/baseline.xml"/>
    <metrics asvVehicles="v2 v3 v4 v5 v6 v7 v8 v9 v10" asvBegin="50" asvEnd="200" referenceSpeed="21"/>
    <noise spacing="0.2" relativeSpeed="0.1" seed="1"/>
    <detector id="consistency" type="consistency" window="1" sigma="0.3" drift="0.5" threshold="8"/>
    <detector id="kalman" type="kalman" sigmaSpacing="0.2" sigmaRelativeSpeed="0.1" accelNoise="0.5"
              window="1" falseAlarm="1e-9"/>
    <detector id="rdc" type="rdc" window="1" threshold="0.5"/>
    <detector id="crosscheck" type="crosscheck" rate="10" latency="0.1" beaconNoise="0.1" sigma="0.15"
              drift="1" threshold="10"/>
</experiment>
