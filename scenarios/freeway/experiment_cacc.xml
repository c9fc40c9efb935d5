<?xml version="1.0" encoding="UTF-8"?>
<!-- The freeway scenario (experiment.xml) with the seeded 20 % of departures driven by SUMO
     1.15's CACC law (docs/laws.md) instead of OVRV: a 0.8 s time gap behind another CACC
     vehicle (V2V beacons every 0.1 s, SUMO's defaults), the ACC fallback with a 1.0 s gap behind
     a human driver. Actuator limits, radar range and supervisor (SUMO's safe speed) as for OVRV in experiment.xml.
     The attack files of attacks/ apply unchanged (radar attacks; a V2V attack needs
     leaderSpeed/leaderAccel, docs/laws.md). -->
<experiment>
    <sumo config="freeway.sumocfg" step-length="0.1" end="900" seed="1"/>
    <controller id="cacc" model="CACC" tau="0.8" tauCACCToACC="1.0"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="200"
                supervisor="sumo"/>
    <acc share="0.2" seed="7" setType="acc" controller="cacc"/>
    <attacks file="attacks/baseline.xml"/>
    <output trajectories="none"/>
</experiment>
