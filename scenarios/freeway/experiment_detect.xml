<?xml version="1.0" encoding="UTF-8"?>
<!-- The freeway (experiment.xml) for 600 s with radar noise and the four detectors of
     scenarios/paper/experiment_detect.xml (same noise figures: 3GPP TR 22.837, long-range radar,
     sigma_s = 0.2 m, sigma_dv = 0.1 m/s) on every ACC vehicle. Lane changes give an ACC vehicle a
     new leader: the detectors restart their track there. Thresholds: as on the paper string, except
     the Kalman filter's leader-acceleration noise: 3 m/s^2 instead of 0.5 (the paper's leader drives
     at a constant speed; here leaders brake and merge). With 0.5 the attack-free run raised 256
     false alarms on 91 of 147 ACC vehicles (model mismatch); with 3 none (largest windowed NIS 47.6
     against the threshold 83.5). Measured in docs/detection.md.
       acc-attack run scenarios/freeway/experiment_detect.xml (option) attacks scenarios/freeway/attacks/stealthy.xml -->
<experiment>
    <sumo config="freeway.sumocfg" step-length="0.1" end="600" seed="1"/>
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="200" supervisor="sumo"/>
    <acc share="0.2" seed="7" setType="acc" controller="ovrv"/>
    <attacks file="attacks/baseline.xml"/>
    <output trajectories="acc" period="1"/>
    <noise spacing="0.2" relativeSpeed="0.1" seed="1"/>
    <detector id="consistency" type="consistency" window="1" sigma="0.3" drift="0.5" threshold="8"/>
    <detector id="kalman" type="kalman" sigmaSpacing="0.2" sigmaRelativeSpeed="0.1" accelNoise="3"
              window="1" falseAlarm="1e-9"/>
    <detector id="rdc" type="rdc" window="1" threshold="0.5"/>
    <detector id="crosscheck" type="crosscheck" rate="10" latency="0.1" beaconNoise="0.1" sigma="0.15"
              drift="1" threshold="10"/>
</experiment>
