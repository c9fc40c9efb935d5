<?xml version="1.0" encoding="UTF-8"?>
<!-- The message-attack catalogue's experiment (docs/platoon.md): experiment_cacc.xml with the
     sensor noise and the five detectors of scenarios/platoon/experiment_detect.xml (same noise,
     same thresholds) on every CACC vehicle; reproduce runs it under every messages/*.xml.
     Plexe's sinusoidal-leader platoon (docs/platoon.md): 8 vehicles, p0 at 100 km/h, from 10 s
     100 km/h +- 10 km/h at 0.2 Hz (27.78 +- 2.78 m/s, peak acceleration 3.49 m/s^2), sending
     beacons; p1-p7 run SUMO 1.15's CACC (tau 0.6 s; docs/laws.md "CACC") without actuatorLag
     (SUMO's CACC model has no engine lag), departing at its equilibrium spacing (cacc.rou.xml). -->
<experiment>
    <sumo config="sine.sumocfg" additional="cacc.rou.xml" step-length="0.1" end="80"/>
    <controller id="cacc" model="CACC" tau="0.6" minGap="2.5" length="5" tauCACCToACC="1.0"
                accelMax="5" decelMax="9" speedMax="36" sensorRange="250"
                beaconRate="10" beaconLatency="0" beaconLoss="0"/>
    <acc vehicles="p1 p2 p3 p4 p5 p6 p7" controller="cacc"/>
    <profile vehicles="p0" beacons="true"
             speed="100/3.6 + (10/3.6)*sin(2*_pi*0.2*max(t - 10, 0))"/>
    <metrics asvVehicles="p1 p2 p3 p4 p5 p6 p7" asvBegin="40" asvEnd="80" referenceSpeed="27.7778"/>
    <safety ssm="false"/>
    <noise spacing="0.2" relativeSpeed="0.1" seed="1"/>
    <detector id="consistency" type="consistency" window="1" sigma="0.3" drift="0.5" threshold="8"/>
    <detector id="kalman" type="kalman" sigmaSpacing="0.2" sigmaRelativeSpeed="0.1" accelNoise="0.5"
              window="1" falseAlarm="1e-9"/>
    <detector id="rdc" type="rdc" window="1" threshold="0.5"/>
    <detector id="crosscheck" type="crosscheck" sigma="0.15" drift="1" threshold="10"/>
    <detector id="plausibility" type="plausibility" window="1" threshold="0"/>
</experiment>
